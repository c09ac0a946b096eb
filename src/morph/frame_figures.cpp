// frame_figures.cpp: see frame_figures.h.
#include "spheremorph/morph/frame_figures.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/laplacian.h"

namespace spheremorph {

double enclosed_volume(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P) {
  // About the centroid, so that far-off shapes lose no digits.
  const Eigen::RowVector3d c = P.colwise().mean();
  double v = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = P.row(F(f, 0)) - c, b = P.row(F(f, 1)) - c, d = P.row(F(f, 2)) - c;
    v += a.dot(b.cross(d));
  }
  return v / 6;
}

FrameFigures frame_figures(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& PA,
                           const Eigen::MatrixX3d& PB, const Eigen::MatrixX3d& P, double t) {
  double deviation = 0, length = 0, deviation_g = 0, length_g = 0;
  for (const auto& [i, j] : detail::unique_edges(F)) {
    const double la = (PA.row(i) - PA.row(j)).norm(), lb = (PB.row(i) - PB.row(j)).norm();
    const double lp = (P.row(i) - P.row(j)).norm();
    const double lt = (1 - t) * la + t * lb;
    if (lt > 0) {
      deviation += std::abs(lp - lt);
      length += lt;
    }
    if (la > 0 && lb > 0) {
      const double lg = std::pow(la, 1 - t) * std::pow(lb, t);
      deviation_g += std::abs(lp - lg);
      length_g += lg;
    }
  }
  FrameFigures out;
  out.edge_deviation = length > 0 ? deviation / length : 0;
  out.edge_deviation_geometric = length_g > 0 ? deviation_g / length_g : 0;
  const double va = enclosed_volume(F, PA), vb = enclosed_volume(F, PB);
  out.volume_ratio = va * vb > 0 ? enclosed_volume(F, P) / std::sqrt(va * vb) : 0;
  return out;
}

}  // namespace spheremorph
