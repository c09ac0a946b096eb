// spherical.h: the spherical triangle area of Van Oosterom and Strackee (IEEE Trans. Biomed. Eng.
// 30(2), 1983), written once: for unit vectors a, b, c,
//   E = 2 atan2(det[a, b, c], 1 + a·b + b·c + c·a),
// signed (positive when a, b, c turn counter-clockwise seen from outside), in (-2π, 2π); atan2
// keeps E right for triangles larger than a hemisphere (negative denominator).
//
// The determinant is the caller's: the certificate evaluates it as a · ((b - a) × (c - a)) and
// takes its sign from the exact predicate (accurate for tiny faces), the area optimisation as
// a · (b × c) (whose gradient it differentiates). The two are different roundings of the same
// number, and each caller's results depend on its own, so only the parts that are the same
// operations in both are shared here.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace spheremorph::detail {

/// 1 + a·b + b·c + c·a, the denominator of the Van Oosterom-Strackee formula, summed in this
/// order.
inline double spherical_denominator(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  return 1 + a.dot(b) + b.dot(c) + c.dot(a);
}

/// The signed spherical area 2 atan2(det, denominator) of a triangle with the given
/// det[a, b, c] and spherical_denominator(a, b, c).
inline double spherical_area(double det, double denominator) {
  return 2 * std::atan2(det, denominator);
}

}  // namespace spheremorph::detail
