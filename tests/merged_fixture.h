// Merged meshes built by hand for the interpolation and export tests (no overlay): the merged
// mesh of a mesh with a copy of itself whose positions on B are given, every merged vertex a
// vertex of both.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "spheremorph/core/mesh.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph::test {

/// The merged mesh of A with B = A's faces on positions PB: F and PA from A, S the directions of
/// A's vertices, each vertex VertexAB at corner 0..2 of its first face (barycentric 1 there).
inline MergedMesh merged_of(const Mesh& a, const Eigen::MatrixX3d& pb) {
  MergedMesh m;
  m.F = a.F;
  m.PA = a.V;
  m.PB = pb;
  m.S = a.V.rowwise().normalized();
  const Eigen::Index n = a.V.rows();
  m.origin.assign(static_cast<std::size_t>(n), MergedOrigin::VertexAB);
  m.source.resize(n, 4);
  m.face_a.assign(static_cast<std::size_t>(n), -1);
  m.bary_a = Eigen::MatrixX3d::Zero(n, 3);
  for (Eigen::Index v = 0; v < n; ++v) m.source.row(v) << std::int32_t(v), -1, std::int32_t(v), -1;
  for (Eigen::Index f = a.F.rows() - 1; f >= 0; --f) {  // backwards: the first face wins
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(a.F(f, k));
      m.face_a[v] = static_cast<std::int32_t>(f);
      m.bary_a.row(static_cast<Eigen::Index>(v)) = Eigen::RowVector3d::Unit(k);
    }
  }
  m.face_b = m.face_a;
  m.bary_b = m.bary_a;
  m.cell_face_a.resize(static_cast<std::size_t>(a.F.rows()));
  for (std::size_t f = 0; f < m.cell_face_a.size(); ++f)
    m.cell_face_a[f] = static_cast<std::int32_t>(f);
  m.cell_face_b = m.cell_face_a;
  return m;
}

/// P stretched by (2, 0.5, 1.3), rotated by 0.7 rad about (1, 2, 3) and moved by (0.1, -0.2,
/// 0.3): an orientation-preserving map, so a closed outward mesh stays outward.
inline Eigen::MatrixX3d stretched_rotated(const Eigen::MatrixX3d& P) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d M = R * Eigen::Vector3d(2, 0.5, 1.3).asDiagonal();
  Eigen::MatrixX3d out = P * M.transpose();
  out.rowwise() += Eigen::RowVector3d(0.1, -0.2, 0.3);
  return out;
}

}  // namespace spheremorph::test
