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

/// The farthest pair of rows of V (see diameter.cpp for the method and its bound).
Diameter mesh_diameter(const Eigen::MatrixX3d& V);

}  // namespace spheremorph::detail
