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

/// spherical_area for the optimisers' energies, where nearly every face is small: for a positive
/// denominator and |det| ≤ denominator / 16 (a triangle of about a fiftieth of the sphere or
/// less), 2 atan(det / denominator) by its odd series to the 13th power (the first term left out is
/// below 1e-18 of the result), otherwise spherical_area. Not the same bits as spherical_area: only
/// for energies that are compared with themselves (a line search, a stopping rule), never for the
/// certificate or a reported area.
inline double spherical_area_fast(double det, double denominator) {
  if (denominator > 0 && 16 * std::abs(det) <= denominator) {
    const double r = det / denominator, r2 = r * r;
    const double series =
        1 - r2 * (1.0 / 3 -
                  r2 * (1.0 / 5 - r2 * (1.0 / 7 - r2 * (1.0 / 9 - r2 * (1.0 / 11 - r2 / 13)))));
    return 2 * r * series;
  }
  return spherical_area(det, denominator);
}

}  // namespace spheremorph::detail
