#include "spheremorph/io/float32_range.h"

#include <cmath>

#include "core/numeric.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/scale_frame.h"

namespace spheremorph {

void check_float32_range(const Eigen::MatrixX3d& V, const std::string& what,
                         const std::string& what_to_do, double largest) {
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = V(v, k);
      if (std::isfinite(x) && std::fabs(x) > largest) {
        throw Error(ErrorCode::OutOfRange, what + ": vertex " + std::to_string(v) +
                                               " has coordinate " + detail::six_digits(x) +
                                               ", beyond the " + detail::six_digits(largest) +
                                               " that a float32 output holds; " + what_to_do);
      }
    }
  }
  const double half = half_extent(V);
  if (half > 0 && half < kFloat32SmallestExtent) {
    throw Error(ErrorCode::OutOfRange,
                what + ": the mesh is only " + detail::six_digits(2 * half) +
                    " across, below the " + detail::six_digits(2 * kFloat32SmallestExtent) +
                    " that a float32 output holds without losing its shape; " + what_to_do);
  }
}

}  // namespace spheremorph
