#include "spheremorph/core/scale_frame.h"

#include <algorithm>

namespace spheremorph {
namespace {

/// The half-extents are formed as hi/2 - lo/2, which cannot overflow.
struct Extent {
  double lo[3], hi[3];
  bool any[3] = {false, false, false};

  void add(double x, int k) {
    if (!std::isfinite(x)) return;
    if (!any[k] || x < lo[k]) lo[k] = x;
    if (!any[k] || x > hi[k]) hi[k] = x;
    any[k] = true;
  }
  double half() const {
    double h = 0;
    for (int k = 0; k < 3; ++k) {
      if (any[k]) h = std::max(h, hi[k] * 0.5 - lo[k] * 0.5);
    }
    return h;
  }
};

}  // namespace

ScaleFrame scale_frame_for(double half_extent) {
  if (!(half_extent > 0) || !std::isfinite(half_extent)) return {};
  if (half_extent >= 0x1p-20 && half_extent <= 0x1p20) return {};
  return {std::ilogb(half_extent)};
}

double half_extent(const std::vector<std::array<double, 3>>& positions) {
  Extent e;
  for (const auto& p : positions) {
    for (int k = 0; k < 3; ++k) e.add(p[k], k);
  }
  return e.half();
}

double half_extent(const Eigen::MatrixX3d& V) {
  Extent e;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) e.add(V(i, k), k);
  }
  return e.half();
}

ScaleFrame scale_frame_of(const std::vector<std::array<double, 3>>& positions) {
  return scale_frame_for(half_extent(positions));
}

ScaleFrame scale_frame_of(const Eigen::MatrixX3d& V) { return scale_frame_for(half_extent(V)); }

ScaleFrame common_frame(ScaleFrame a, ScaleFrame b) {
  // The larger exponent: a mesh of size 2^-300 morphed into one of size 1 is computed at size 1
  // (its own stages, such as its sphere map, still run in its own frame).
  return {std::max(a.exponent, b.exponent)};
}

void scale_into(std::vector<std::array<double, 3>>& positions, ScaleFrame frame) {
  if (frame.identity()) return;
  for (auto& p : positions) {
    for (double& x : p) x = std::ldexp(x, -frame.exponent);
  }
}

void scale_back(std::vector<std::array<double, 3>>& positions, ScaleFrame frame) {
  scale_into(positions, ScaleFrame{-frame.exponent});
}

void scale_into(Eigen::MatrixX3d& V, ScaleFrame frame) {
  if (frame.identity()) return;
  V = V.unaryExpr([e = -frame.exponent](double x) { return std::ldexp(x, e); });
}

void scale_back(Eigen::MatrixX3d& V, ScaleFrame frame) {
  if (frame.identity()) return;
  V = V.unaryExpr([e = frame.exponent](double x) { return std::ldexp(x, e); });
}

Mesh scaled_into(const Mesh& mesh, ScaleFrame frame) {
  Mesh m = mesh;
  scale_into(m.V, frame);
  return m;
}

}  // namespace spheremorph
