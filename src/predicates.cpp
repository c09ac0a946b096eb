// predicates.cpp: orient2d, orient3d and collinear, exact on doubles.
//
// Structure of every predicate: a floating-point filter that either certifies the sign of the
// determinant or says "uncertain", then an exact evaluation with GMP rationals for the uncertain
// cases. A double is a dyadic rational, so mpq_class(double) is exact and so is all arithmetic on
// it; the exact stage therefore returns the sign of the determinant of the very doubles given
// (not of their rounded differences).
//
// The filter bounds are the "stage A" bounds of J. R. Shewchuk, "Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", Discrete & Computational
// Geometry 18(3):305-363, 1997, sections 4.2-4.3 (the code here is written from the paper's
// formulas, not copied). With eps = 2^-53 (half an ulp of 1, the unit roundoff of round-to-nearest
// doubles), every +, -, * satisfies fl(x op y) = (x op y)(1 + d), |d| <= eps, as long as nothing
// overflows or underflows. The last operation's rounding never changes a sign (rounding is
// monotone and maps 0 to 0), so only the operations before it count:
//   orient2d:  det = L - R, L = (ax-cx)(by-cy), R = (ay-cy)(bx-cx). Each product carries two
//              rounded differences and its own rounding, (1+d)^3, so before the final
//              subtraction the error is <= (3 eps + 3 eps^2 + eps^3) (|L| + |R|). Expressing it
//              in the computed |L| + |R|, and covering the rounding of the final subtraction and
//              of the bound's own evaluation, costs at most 16 eps^2 more: (3 + 16 eps) eps.
//   orient3d:  det = adz (bdx cdy - cdx bdy) + bdz (..) + cdz (..), with differences from d.
//              Each term has six roundings (three differences, the 2x2 product, the inner
//              subtraction, the product with the dz) and the first of the two outer additions
//              one more: 7 eps to first order relative to the "permanent"
//              P = sum |adz| (|bdx cdy| + |cdx bdy|); the second-order terms, the rounding of P
//              and of the bound give (7 + 56 eps) eps.
// Underflow: Shewchuk's bounds assume none. A product that falls into the subnormal range has an
// absolute error of at most 2^-1075 instead of a relative one (differences and sums of doubles
// that land there are exact). We add that absolute error, propagated with generous slack, as a
// term U to the bound, so tiny coordinates (1e-200) are sent to the exact stage instead of being
// misjudged. Overflow, NaN and infinity make the bound infinite or NaN, so no sign is certified
// and the exact stage sees the input (and rejects non-finite coordinates).
#include "spheremorph/predicates.h"

#include <gmpxx.h>

#include <cmath>
#include <optional>

#include "spheremorph/errors.h"

namespace spheremorph {
namespace {

constexpr double kEps = 0x1p-53;  // unit roundoff of IEEE double, round to nearest
constexpr double kOrient2dBoundA = (3.0 + 16.0 * kEps) * kEps;
constexpr double kOrient3dBoundA = (7.0 + 56.0 * kEps) * kEps;
// orient2d: two products, each off by <= 2^-1075 when subnormal, then one subtraction: the total
// is <= 2^-1074 (1 + eps); add the possible underflow of the bound product, times 4 for slack.
constexpr double kOrient2dUnderflow = 0x1p-1072;
// orient3d: six 2x2 products (each error <= 2^-1075, scaled by |dz| <= sum |dz|) and three
// products with dz (each <= 2^-1075): <= 2^-1073 (sum |dz| + 2)(1 + 5 eps); times 8 for slack.
constexpr double kOrient3dUnderflow = 0x1p-1070;

int sign_of(double x) { return (x > 0) - (x < 0); }

/// The certified sign of orient2d, or nullopt when the filter cannot decide.
std::optional<int> orient2d_filter(double ax, double ay, double bx, double by, double cx,
                                   double cy) {
  const double left = (ax - cx) * (by - cy);
  const double right = (ay - cy) * (bx - cx);
  const double det = left - right;
  const double bound = kOrient2dBoundA * (std::fabs(left) + std::fabs(right)) + kOrient2dUnderflow;
  if (det > bound || -det > bound) return sign_of(det);
  return std::nullopt;
}

/// The certified sign of orient3d, or nullopt when the filter cannot decide.
std::optional<int> orient3d_filter(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double underflow =
      kOrient3dUnderflow * (std::fabs(adz) + std::fabs(bdz) + std::fabs(cdz) + 2.0);
  const double bound = kOrient3dBoundA * permanent + underflow;
  if (det > bound || -det > bound) return sign_of(det);
  return std::nullopt;
}

/// Throws unless every value is finite (mpq_class(double) is undefined for NaN and infinity).
void require_finite(const char* what, std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) {
      throw Error(ErrorCode::InvalidArgument,
                  std::string(what) + ": non-finite coordinate (" + std::to_string(v) + ")");
    }
  }
}

}  // namespace

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  require_finite("orient2d", {ax, ay, bx, by, cx, cy});
  const mpq_class qcx(cx), qcy(cy);
  const mpq_class left = (mpq_class(ax) - qcx) * (mpq_class(by) - qcy);
  const mpq_class right = (mpq_class(ay) - qcy) * (mpq_class(bx) - qcx);
  const int c = cmp(left, right);  // any sign-carrying int
  return (c > 0) - (c < 0);
}

int orient3d_exact(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  require_finite("orient3d",
                 {a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], d[0], d[1], d[2]});
  mpq_class ad[3], bd[3], cd[3];
  for (int k = 0; k < 3; ++k) {
    const mpq_class qd(d[k]);
    ad[k] = mpq_class(a[k]) - qd;
    bd[k] = mpq_class(b[k]) - qd;
    cd[k] = mpq_class(c[k]) - qd;
  }
  const mpq_class det = ad[2] * (bd[0] * cd[1] - cd[0] * bd[1]) +
                        bd[2] * (cd[0] * ad[1] - ad[0] * cd[1]) +
                        cd[2] * (ad[0] * bd[1] - bd[0] * ad[1]);
  return sgn(det);
}

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  if (const auto s = orient2d_filter(ax, ay, bx, by, cx, cy)) return *s;
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

int orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  if (const auto s = orient3d_filter(a, b, c, d)) return *s;
  return orient3d_exact(a, b, c, d);
}

bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  // Coinciding corners: collinear whatever the third point is.
  if (a == b || b == c || a == c) return true;
  // (b - a) x (c - a) = 0 exactly iff its three components, the orient2d of the projections on
  // the xy, yz and zx planes (its z, x and y components), all vanish. For a proper triangle the
  // first filter call usually settles it.
  if (orient2d(a[0], a[1], b[0], b[1], c[0], c[1]) != 0) return false;
  if (orient2d(a[1], a[2], b[1], b[2], c[1], c[2]) != 0) return false;
  return orient2d(a[2], a[0], b[2], b[0], c[2], c[0]) == 0;
}

}  // namespace spheremorph

// Placeholder: orient3d with d = 0 is already exact; a dedicated filter and SoS follow.
namespace spheremorph {
int orient_sphere(const Point3& a, const Point3& b, const Point3& c) {
  return orient3d(a, b, c, Point3{0, 0, 0});
}
int orient_sphere_exact(const Point3& a, const Point3& b, const Point3& c) {
  return orient3d_exact(a, b, c, Point3{0, 0, 0});
}
int orient_sphere_sos(const Point3& a, std::int64_t, const Point3& b, std::int64_t,
                      const Point3& c, std::int64_t) {
  return orient_sphere(a, b, c);
}
}  // namespace spheremorph
