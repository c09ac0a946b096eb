// radial.h: the radial projection, the optimum of the paper objective where it does not fold.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace spheremorph::detail {

/// V / |V| row by row; a vertex exactly at the centre gets +z and is listed in `at_centre`.
Eigen::MatrixX3d radial_projection(const Eigen::MatrixX3d& V, std::vector<int>& at_centre);

/// True when S covers the sphere exactly once: no folded face (exact) and total area 4π.
bool is_bijective(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S);

}  // namespace spheremorph::detail
