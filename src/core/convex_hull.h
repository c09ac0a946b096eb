// convex_hull.h: the convex hull of a point set in 3D, from Qhull (reentrant C API), as planes
// (for distances to the hull: features/concavity.cpp) and optionally as triangles (for points on
// the unit sphere those are their spherical Delaunay triangulation: features/sphere_pose.cpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace spheremorph::detail {

struct ConvexHull {
  /// Each facet's plane: n·x + offset ≤ 0 inside, |n| = 1.
  std::vector<std::array<double, 4>> planes;
  /// The input points that are vertices of the hull, ascending.
  std::vector<std::int32_t> vertices;
  /// With `triangulate`: each facet as a triangle of input points, counter-clockwise seen from
  /// outside (a facet of more than three coplanar points is split into triangles).
  std::vector<std::array<std::int32_t, 3>> triangles;
};

/// The hull of the rows of V. Qhull's messages are captured, never printed.
/// \throw Error(Internal) with Qhull's message when it fails (fewer than 4 points, all coplanar).
ConvexHull convex_hull(const Eigen::MatrixX3d& V, bool triangulate = false);

}  // namespace spheremorph::detail
