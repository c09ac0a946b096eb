// predicates.h: exact geometric predicates on double coordinates.
//
// Each predicate evaluates its determinant in floating point with a proven error bound (Shewchuk's
// semi-static filters) and falls back to exact rational arithmetic (GMP) only when the sign is not
// certain, so the result is always the sign of the exact determinant of the given doubles.
// The `_exact` variants skip the filter; they exist for tests and for predicates built on top of
// these (symbolic perturbation needs the exact signs of sub-determinants).
//
// Preconditions: coordinates are finite. \throw Error(InvalidArgument) when a NaN or infinite
// coordinate reaches the exact stage (a filter never certifies a sign for such input).
#pragma once

#include <array>

namespace spheremorph {

using Point3 = std::array<double, 3>;

/// Sign (+1, 0, -1) of (b - a) x (c - a) for 2D points: +1 when a, b, c turn counter-clockwise.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// Sign of det[a - d, b - d, c - d]: +1 when d lies below the plane through a, b, c seen with
/// a, b, c counter-clockwise (Shewchuk's convention), 0 when the four points are coplanar.
int orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// True when a, b, c are exactly collinear (including when two or three coincide): the triangle
/// has exactly zero area. Decided exactly, without an epsilon.
bool collinear(const Point3& a, const Point3& b, const Point3& c);

/// orient2d evaluated in exact rational arithmetic only (no filter).
int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);

/// orient3d evaluated in exact rational arithmetic only (no filter).
int orient3d_exact(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

}  // namespace spheremorph
