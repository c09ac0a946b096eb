// rotation_fit.h: the proper rotation that best carries one set of vectors onto another (Kabsch),
// which the feature stage's remap, its sphere pose and the coarse-to-fine map with targets share.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace spheremorph::detail {

/// The proper rotation R maximising trace(R^T H) for H = Σ w q p^T: the R minimising
/// Σ w |R p − q|² (Kabsch; a reflection is turned into the nearest rotation).
inline Eigen::Matrix3d rotation_from_correlation(const Eigen::Matrix3d& H) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace spheremorph::detail
