// geometry.h: small geometric helpers the feature stage's alignment and refinement share.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/nearest.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/features/correspondence.h"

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

/// The similarity (with scale) that takes the columns of src closest to those of dst
/// (Umeyama); scale 0 when there is none (degenerate points).
inline Similarity similarity_of(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  const Eigen::Matrix4d M = Eigen::umeyama(src, dst, true);
  const Eigen::Matrix3d sR = M.topLeftCorner<3, 3>();
  Similarity s;
  s.scale = std::cbrt(sR.determinant());
  if (!(s.scale > 0) || !std::isfinite(s.scale)) {
    s.scale = 0;
    return s;
  }
  s.rotation = sR / s.scale;
  s.translation = M.topRightCorner<3, 1>();
  return s;
}

/// The area moments of a mesh: centroid, principal axes (columns, by decreasing variance,
/// a proper rotation) and area.
struct Moments {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  double area = 0;
};

inline Moments moments(const Mesh& m) {
  Moments out;
  std::vector<double> w(static_cast<std::size_t>(m.F.rows()));
  std::vector<Eigen::Vector3d> g(w.size());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const std::size_t i = static_cast<std::size_t>(f);
    w[i] = 0.5 * (b - a).cross(c - a).norm();
    g[i] = (a + b + c) / 3;
    out.centre += w[i] * g[i];
    out.area += w[i];
  }
  out.centre /= std::max(out.area, 1e-300);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d d = g[i] - out.centre;
    C += w[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  out.axes = eig.eigenvectors().rowwise().reverse();
  if (out.axes.determinant() < 0) out.axes.col(2) *= -1;
  return out;
}

}  // namespace spheremorph::detail
