// predicates.h: exact geometric predicates on double coordinates.
//
// Each predicate evaluates its determinant in floating point with a proven error bound (Shewchuk's
// semi-static filters) and falls back to exact rational arithmetic (GMP) only when the sign is not
// certain, so the result is always the sign of the exact determinant of the given doubles.
// The `_exact` variants skip the filter; they exist for tests and for predicates built on top of
// these (symbolic perturbation needs the exact signs of sub-determinants).
//
// Every predicate below has the same contract:
// \pre every coordinate is finite.
// \throw Error(InvalidArgument) when a NaN or infinite coordinate reaches the exact stage (a
// filter never certifies a sign for such input); otherwise it never throws.
#pragma once

#include <array>
#include <cstdint>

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

/// Sign of det[a, b, c] = a · (b × c): +1 when a, b, c, points of (or near) the unit sphere, turn
/// counter-clockwise seen from outside (the centre lies below their plane), 0 when a, b, c and the
/// centre are coplanar. This is the orientation of a spherical triangle (paper eq. 4:
/// (V1 × V2) · V0 > 0), and = orient3d(a, b, c, 0).
int orient_sphere(const Point3& a, const Point3& b, const Point3& c);

/// orient_sphere evaluated in exact rational arithmetic only (no filter).
int orient_sphere_exact(const Point3& a, const Point3& b, const Point3& c);

/// True when p and q are the same ray from the origin: q = λ·p exactly for some λ > 0 (every
/// 2 × 2 minor of [p; q] exactly 0 and the signs agree). False when either is the zero vector. Two
/// vertices of two sphere maps coincide exactly when their points are the same ray.
bool same_ray(const Point3& p, const Point3& q);

/// orient_sphere under Simulation of Simplicity (Edelsbrunner and Mücke): every point is moved by
/// an infinitesimal perturbation determined by its id alone, the same in every call, so the result
/// is never 0 for three distinct ids and the signs of all calls are those of one real (perturbed)
/// configuration: decisions built on it cannot contradict each other. Equal to orient_sphere
/// whenever that is not 0. Points with equal ids must be equal points; then the result is 0.
int orient_sphere_sos(const Point3& a, std::int64_t ia, const Point3& b, std::int64_t ib,
                      const Point3& c, std::int64_t ic);

}  // namespace spheremorph
