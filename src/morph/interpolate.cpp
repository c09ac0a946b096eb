// interpolate.cpp: the paper's linear interpolation of a merged mesh and the frame times.
#include "spheremorph/morph/interpolate.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/morph/interpolate_arap.h"

namespace spheremorph {

namespace {

/// The shortest form of t for a message (std::to_string would print 6 digits only).
std::string number_text(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

}  // namespace

LinearInterpolator::LinearInterpolator(const MergedMesh& merged)
    : LinearInterpolator(merged.PA, merged.PB) {}

LinearInterpolator::LinearInterpolator(Eigen::MatrixX3d PA, Eigen::MatrixX3d PB)
    : PA_(std::move(PA)), PB_(std::move(PB)) {
  if (PA_.rows() != PB_.rows()) {
    throw Error(ErrorCode::InvalidArgument,
                "interpolate: the merged mesh has " + std::to_string(PA_.rows()) +
                    " positions on A but " + std::to_string(PB_.rows()) + " on B");
  }
}

void check_frame_time(double t) {
  if (!(t >= 0.0 && t <= 1.0)) {  // also refuses NaN
    throw Error(ErrorCode::InvalidArgument,
                "interpolate: t = " + number_text(t) + " is outside [0, 1]");
  }
}

Eigen::MatrixX3d LinearInterpolator::positions(double t) const {
  check_frame_time(t);
  // The ends are copies, not evaluations of the formula: 1·a + 0·b is not bit-exactly a when
  // a = -0.0 (the sum is +0.0), and a fused multiply-add could round differently.
  if (t == 0.0) return PA_;
  if (t == 1.0) return PB_;
  return (1.0 - t) * PA_ + t * PB_;
}

std::unique_ptr<Interpolator> make_interpolator(InterpolationMode mode, const MergedMesh& merged) {
  if (mode == InterpolationMode::Arap) return std::make_unique<ArapInterpolator>(merged);
  return std::make_unique<LinearInterpolator>(merged);
}

std::vector<double> frame_times(int n) {
  if (n < 1) {
    throw Error(ErrorCode::InvalidArgument,
                "frame times: " + std::to_string(n) + " frames asked for, at least 1 needed");
  }
  if (n == 1) return {0.0};
  std::vector<double> times(static_cast<std::size_t>(n));
  // i / (n - 1) is correctly rounded, so the last time is exactly 1 and the times are symmetric
  // about 1/2 up to rounding.
  for (int i = 0; i < n; ++i) times[static_cast<std::size_t>(i)] = double(i) / double(n - 1);
  return times;
}

}  // namespace spheremorph
