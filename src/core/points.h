// points.h: the Point3 (predicates.h) of a row of an Eigen matrix or of an Eigen vector, for the
// exact predicates. Private, because the public predicates.h does not depend on Eigen.
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {

/// Row `row` of M as a Point3.
inline Point3 point_of(const Eigen::MatrixX3d& M, Eigen::Index row) {
  return {M(row, 0), M(row, 1), M(row, 2)};
}

/// p as a Point3.
inline Point3 point_of(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace spheremorph::detail
