#include "spheremorph/io/float32_range.h"

#include <algorithm>
#include <cmath>

#include "core/numeric.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {

void check_float32_range(const Eigen::MatrixX3d& V, const std::string& what,
                         const std::string& what_to_do, double largest) {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any[3] = {false, false, false};
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = V(v, k);
      if (!std::isfinite(x)) continue;
      if (std::fabs(x) > largest) {
        throw Error(ErrorCode::OutOfRange, what + ": vertex " + std::to_string(v) +
                                               " has coordinate " + detail::six_digits(x) +
                                               ", beyond the " + detail::six_digits(largest) +
                                               " that a float32 output holds; " + what_to_do);
      }
      if (!any[k] || x < lo[k]) lo[k] = x;
      if (!any[k] || x > hi[k]) hi[k] = x;
      any[k] = true;
    }
  }
  double half = 0;
  for (int k = 0; k < 3; ++k) {
    if (any[k]) half = std::max(half, hi[k] * 0.5 - lo[k] * 0.5);
  }
  if (half > 0 && half < kFloat32SmallestExtent) {
    throw Error(ErrorCode::OutOfRange,
                what + ": the mesh is only " + detail::six_digits(2 * half) +
                    " across, below the " + detail::six_digits(2 * kFloat32SmallestExtent) +
                    " that a float32 output holds without losing its shape; " + what_to_do);
  }
}

}  // namespace spheremorph
