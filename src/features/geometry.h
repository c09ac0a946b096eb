// geometry.h: small geometric helpers the feature stage's alignment and refinement share.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "spheremorph/core/mesh.h"

namespace spheremorph::detail {

/// Area-weighted vertex normals, unit.
inline Eigen::MatrixX3d area_weighted_normals(const Mesh& m) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d n =
        (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0))).cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0)));
    for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += n;
  }
  N.rowwise().normalize();
  return N;
}

/// The row of P nearest to p (ties: the lower index).
inline Eigen::Index nearest_row(const Eigen::MatrixX3d& P, const Eigen::RowVector3d& p) {
  Eigen::Index best = 0;
  (P.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

/// `count` of n rows, evenly spread by index.
inline std::vector<Eigen::Index> sample_rows(Eigen::Index n, int count) {
  std::vector<Eigen::Index> rows;
  const Eigen::Index k = std::min<Eigen::Index>(n, count);
  for (Eigen::Index i = 0; i < k; ++i) rows.push_back(i * n / k);
  return rows;
}

}  // namespace spheremorph::detail
