// vertex_normals.cpp: see vertex_normals.h.
#include "core/vertex_normals.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>

namespace spheremorph::detail {
namespace {

/// Scales n to unit length; false (n unchanged) when it is zero or not finite. Dividing by the
/// largest component first keeps tiny and huge vectors from underflowing or overflowing.
bool normalise(Eigen::Vector3d& n) {
  const double m = n.cwiseAbs().maxCoeff();
  if (!(m > 0) || !std::isfinite(m)) return false;
  n /= m;
  n.normalize();
  return true;
}

}  // namespace

std::vector<float> unit_vertex_normals(const Eigen::MatrixX3d& P, const Eigen::MatrixX3i& F) {
  const auto n = static_cast<std::size_t>(P.rows());
  std::vector<Eigen::Vector3d> N(n, Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);  // length = twice the area
    for (int k = 0; k < 3; ++k) N[static_cast<std::size_t>(F(f, k))] += cross;
  }
  std::vector<char> fallback(n, 0);
  bool any_fallback = false;
  for (std::size_t v = 0; v < n; ++v) {
    if (!normalise(N[v])) fallback[v] = 1, any_fallback = true;
  }
  if (any_fallback) {
    std::vector<Eigen::Vector3d> angled(n, Eigen::Vector3d::Zero());
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      if (!fallback[F(f, 0)] && !fallback[F(f, 1)] && !fallback[F(f, 2)]) continue;
      const Eigen::Vector3d a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
      Eigen::Vector3d unit = (b - a).cross(c - a);
      if (!normalise(unit)) continue;  // a zero-area face has no direction to give
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(F(f, k));
        if (!fallback[v]) continue;
        const Eigen::Vector3d p = P.row(F(f, k));
        const Eigen::Vector3d e1 = Eigen::Vector3d(P.row(F(f, (k + 1) % 3))) - p;
        const Eigen::Vector3d e2 = Eigen::Vector3d(P.row(F(f, (k + 2) % 3))) - p;
        angled[v] += std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * unit;
      }
    }
    const Eigen::Vector3d centroid = P.colwise().mean().transpose();
    for (std::size_t v = 0; v < n; ++v) {
      if (!fallback[v]) continue;
      Eigen::Vector3d outward = P.row(static_cast<Eigen::Index>(v)).transpose() - centroid;
      if (normalise(angled[v])) {
        N[v] = angled[v];
      } else if (normalise(outward)) {
        N[v] = outward;
      } else {
        N[v] = Eigen::Vector3d::UnitZ();
      }
    }
  }
  std::vector<float> out(n * 3);
  for (std::size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) out[v * 3 + k] = static_cast<float>(N[v](k));
  }
  return out;
}

}  // namespace spheremorph::detail
