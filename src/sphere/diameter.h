// diameter.h: the farthest pair of vertices of a point set (the thermal map's poles).
#pragma once

#include <Eigen/Core>
#include <array>

namespace spheremorph::detail {

struct Diameter {
  std::array<int, 2> pair{0, 0};  ///< the two vertex ids, pair[0] < pair[1]
  double length = 0;              ///< their distance
  double lower_bound_factor = 1;  ///< the true diameter is at most length / lower_bound_factor
};

/// The farthest pair of rows of V (see diameter.cpp for the method and its bound). Exact
/// (lower_bound_factor = 1) unless the points are nearly round, where pruning cannot work; then
/// lower_bound_factor >= cos(0.239) = 0.971 is proven (0.992 once the budget allows a second
/// pass, as at 1M points). Fewer than two rows: pair {0, 0}, length 0. Deterministic.
/// \throw Error(InvalidArgument) for a non-finite coordinate, Error(TooLarge) past 2^31 - 1 rows.
Diameter mesh_diameter(const Eigen::MatrixX3d& V);

}  // namespace spheremorph::detail
