// predicates.cpp: orient2d, orient3d and collinear, exact on doubles; orient_sphere and its
// Simulation-of-Simplicity variant in the second half of the file.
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
#include "spheremorph/core/predicates.h"

#include <gmpxx.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "spheremorph/core/errors.h"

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

// ---------------------------------------------------------------------------------------------
// orient_sphere: the sign of det[a, b, c] = a . (b x c), the orientation of a spherical triangle.
//
// Filter. det is evaluated as  t0 + t1 + t2,  t_k = a_k * (x_k - y_k),  with the 2x2 minors of
// b and c: x_0 = b1 c2, y_0 = b2 c1;  x_1 = b2 c0, y_1 = b0 c2;  x_2 = b0 c1, y_2 = b1 c0,
// summed as (t0 + t1) + t2. There are no differences of inputs (the point d of orient3d is the
// origin), so each t_k sees three roundings (its product x_k or y_k, the subtraction, the product
// with a_k) and t0, t1 one more in the first addition. With eps = 2^-53 and the exact
// "permanent"  P = sum_k |a_k| (|x_k| + |y_k|), the exact sum D~ of the rounded operands of the
// last addition satisfies  |D~ - det| <= ((1 + eps)^4 - 1) P  (a product of at most four
// (1 + d_i) factors per term). The computed permanent Pc (same products, |.|, two additions,
// a product and two more additions: five roundings downwards at worst) satisfies
// P <= Pc / (1 - eps)^5. The last addition's rounding keeps the sign, and the computed det
// certifies it when |det| > (1 + eps) |D~ - det|, that is when
//     |det| > K Pc,  K = (1 + eps) ((1 + eps)^4 - 1) / (1 - eps)^5 = (4 + 34 eps + O(eps^2)) eps.
// This is Shewchuk's stage-A argument (orient3d's 7 eps becomes 4 eps: three differences are gone).
//
// Underflow. A product that lands below 2^-1022 has an absolute error of at most
// mu = 2^-1075 instead of a relative one (additions and subtractions that land there are exact).
// The products of b and c add 2 mu |a_k| (1 + eps)^2 to the error of t_k, its product with a_k
// one more mu, and the same products lower Pc by at most 2 mu (S + 1.5), S = sum_k |a_k|: the
// condition becomes |det| > K Pc + 2 mu (S + 1.5) (1 + 5 eps). Adding that term in the bound, as
// orient3d does, makes the bound subnormal on every call, and arithmetic on subnormals costs a
// microcode assist (~100 cycles on x86). Instead the filter also requires
//     fl(S + 2) <= Pc * 2^980          (exact scaling, or +inf when it overflows),
// which fails only when the products are near the underflow range (or Pc = 0, when det = 0 is
// uncertain anyway). Under it the underflow term is at most 2^-92 Pc (also when Pc * 2^980
// overflows: then Pc >= 2^44 and S + 2 <= 2^1026), and an underflow of the bound's own product
// costs at most mu <= 2^-95 Pc. So the computed bound fl(C Pc) suffices when
//     C (1 - eps) >= K + 2^-92 + 2^-95,
// which C = (4 + 2^-30) eps satisfies (checked in exact rational arithmetic: the margin is
// about 2^-83, against 2^-92 needed). The filter is correct for every finite input.
//
// Overflow and non-finite input: an overflowing product makes Pc infinite (|det| <= Pc holds
// for the rounded values too, by monotonicity), so the bound is infinite or NaN and no sign is
// certified; a NaN or infinite coordinate makes Pc or S infinite or NaN, likewise. Such input
// goes to the exact stage, which rejects non-finite coordinates.
//
// Contraction. The filter's analysis survives fused multiply-adds (a fused operation is one
// rounding instead of two, within the same model), but the exact expansion arithmetic below does
// not: it relies on every product and sum being rounded on its own. The project builds in ISO
// C++ mode, where GCC does not contract across statements; where FMA instructions are enabled
// we switch contraction off for the rest of this file to be safe under -std=gnu++ builds too.
//
// Exact stage. When the filter is uncertain: equal or opposite points give 0 at once (the
// common exact degeneracy of meshes); otherwise the determinant is evaluated exactly with
// Shewchuk's expansion arithmetic (each 2x2 minor as a 4-component expansion from two exact
// products, scaled by a_k, summed: at most 24 components, whose largest carries the sign).
// Expansions are exact only without overflow and without underflow; we use them when every
// nonzero coordinate lies in [2^-280, 2^280]: then every intermediate is zero or a multiple of
// 2^-996 (ulp >= 2^-332 per coordinate, three factors per term), so nothing is subnormal, and
// no value exceeds 2^870 (Dekker's split multiplies by 2^27 + 1), so nothing overflows.
// Coordinates outside that range (rare: 1e-300 offsets, 1e300 magnitudes) take GMP rationals.
// ---------------------------------------------------------------------------------------------

#if defined(__FP_FAST_FMA) && defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#elif defined(__clang__)
#pragma clang fp contract(off)
#endif

namespace spheremorph {
namespace {

constexpr double kSphereBoundA = (4.0 + 0x1p-30) * kEps;
constexpr double kNoUnderflowScale = 0x1p980;  // S + 2 <= Pc 2^980 rules out relevant underflow

/// The sign of a . (b x c) certified by the filter derived above, or kUncertain.
constexpr int kUncertain = 2;
inline int orient_sphere_filter(const Point3& a, const Point3& b, const Point3& c) {
  const double bycz = b[1] * c[2], bzcy = b[2] * c[1];
  const double bzcx = b[2] * c[0], bxcz = b[0] * c[2];
  const double bxcy = b[0] * c[1], bycx = b[1] * c[0];
  const double det = a[0] * (bycz - bzcy) + a[1] * (bzcx - bxcz) + a[2] * (bxcy - bycx);
  const double ax = std::fabs(a[0]), ay = std::fabs(a[1]), az = std::fabs(a[2]);
  const double permanent = ax * (std::fabs(bycz) + std::fabs(bzcy)) +
                           ay * (std::fabs(bzcx) + std::fabs(bxcz)) +
                           az * (std::fabs(bxcy) + std::fabs(bycx));
  const double bound = kSphereBoundA * permanent;
  // Well-predicted branches only; the sign itself without branches (random signs mispredict).
  if (std::fabs(det) > bound && ax + ay + az + 2.0 <= permanent * kNoUnderflowScale) {
    return sign_of(det);
  }
  return kUncertain;
}

// Ranges in which expansion arithmetic is exact (see above): 3x3 determinants of doubles whose
// nonzero magnitudes lie in [2^-280, 2^280], and 2x2 ones in [2^-450, 2^450] (then every
// intermediate is zero or a multiple of 2^-1004 and below 2^930).
constexpr double kExp3Lo = 0x1p-280, kExp3Hi = 0x1p280;
constexpr double kExp2Lo = 0x1p-450, kExp2Hi = 0x1p450;

bool in_range(double v, double lo, double hi) {
  const double m = std::fabs(v);
  return m <= hi && (m >= lo || m == 0.0);
}

// --- Expansion arithmetic (Shewchuk 1997, sections 2.2-2.8, written from the paper). An
// expansion is a sum of doubles, nonoverlapping, stored in increasing order of magnitude; its
// sign is the sign of its largest component. Assumes round-to-nearest-even, no underflow and no
// overflow (guaranteed by the range checks above).

// x + y = a + b exactly, x = fl(a + b) (Knuth's two-sum, no precondition on magnitudes).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// hi + lo = a, each with at most 26 significant bits (Dekker's split).
inline void split(double a, double& hi, double& lo) {
  constexpr double kSplitter = 0x1p27 + 1.0;
  const double c = kSplitter * a;
  const double big = c - a;
  hi = c - big;
  lo = a - hi;
}

// x + y = a * b exactly, x = fl(a * b) (Dekker's two-product; every product inside is exact).
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  const double err1 = x - ahi * bhi;
  const double err2 = err1 - alo * bhi;
  const double err3 = err2 - ahi * blo;
  y = alo * blo - err3;
}

// The expansion of (a1 + a0) - (b1 + b0) into h[0..3] (Shewchuk's Two_Two_Diff; may hold zeros).
inline void two_two_diff(double a1, double a0, double b1, double b0, double h[4]) {
  double i, j, k;
  two_sum(a0, -b0, i, h[0]);
  two_sum(a1, i, j, k);
  two_sum(k, -b1, i, h[1]);
  two_sum(j, i, h[3], h[2]);
}

// h = e * b for an expansion e of n components; returns the length of h (zeros removed, at least
// one component). h needs room for 2 n components (Shewchuk's scale_expansion_zeroelim).
int scale_expansion(const double* e, int n, double b, double* h) {
  int len = 0;
  double q, hh;
  two_product(e[0], b, q, hh);
  if (hh != 0.0) h[len++] = hh;
  for (int i = 1; i < n; ++i) {
    double p1, p0, sum;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, sum, hh);
    if (hh != 0.0) h[len++] = hh;
    two_sum(p1, sum, q, hh);
    if (hh != 0.0) h[len++] = hh;
  }
  if (q != 0.0 || len == 0) h[len++] = q;
  return len;
}

// h = e + f (lengths ne, nf >= 1); returns the length of h (zeros removed, at least one). The
// components are merged in order of magnitude and accumulated (Shewchuk's
// fast_expansion_sum_zeroelim, with two-sum in place of its fast variant: the same results).
int expansion_sum(const double* e, int ne, const double* f, int nf, double* h) {
  int ie = 0, jf = 0, len = 0;
  // The next component in order of magnitude, from e or f.
  auto next = [&]() {
    if (jf >= nf || (ie < ne && std::fabs(e[ie]) <= std::fabs(f[jf]))) return e[ie++];
    return f[jf++];
  };
  double q = next();
  while (ie < ne || jf < nf) {
    double sum, hh;
    two_sum(q, next(), sum, hh);
    if (hh != 0.0) h[len++] = hh;
    q = sum;
  }
  if (q != 0.0 || len == 0) h[len++] = q;
  return len;
}

int sign_of_expansion(const double* e, int n) { return sign_of(e[n - 1]); }

/// Exact sign of a d - b c by expansions (inputs within kExp2 range).
int det2_expansion(double a, double d, double b, double c) {
  double x1, x0, y1, y0, h[4];
  two_product(a, d, x1, x0);
  two_product(b, c, y1, y0);
  two_two_diff(x1, x0, y1, y0, h);
  for (int k = 3; k >= 0; --k) {
    if (h[k] != 0.0) return sign_of(h[k]);
  }
  return 0;
}

/// Exact sign of a . (b x c) by expansions (coordinates within kExp3 range).
int orient_sphere_expansion(const Point3& a, const Point3& b, const Point3& c) {
  // Minor k of b and c, scaled by a_k, for k = 0, 1, 2 (the same minors as the filter).
  double scaled[3][8];
  int len[3];
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;  // minor_k = b_i c_j - b_j c_i
    double x1, x0, y1, y0, minor[4];
    two_product(b[i], c[j], x1, x0);
    two_product(b[j], c[i], y1, y0);
    two_two_diff(x1, x0, y1, y0, minor);
    len[k] = scale_expansion(minor, 4, a[k], scaled[k]);
  }
  double sum01[16], total[24];
  const int n01 = expansion_sum(scaled[0], len[0], scaled[1], len[1], sum01);
  const int n = expansion_sum(sum01, n01, scaled[2], len[2], total);
  return sign_of_expansion(total, n);
}

/// Exact sign of a . (b x c) in GMP rationals (any finite coordinates).
int orient_sphere_gmp(const Point3& a, const Point3& b, const Point3& c) {
  mpq_class qa[3], qb[3], qc[3];
  for (int k = 0; k < 3; ++k) {
    qa[k] = a[k];
    qb[k] = b[k];
    qc[k] = c[k];
  }
  const mpq_class det = qa[0] * (qb[1] * qc[2] - qb[2] * qc[1]) +
                        qa[1] * (qb[2] * qc[0] - qb[0] * qc[2]) +
                        qa[2] * (qb[0] * qc[1] - qb[1] * qc[0]);
  return sgn(det);
}

bool is_opposite(const Point3& p, const Point3& q) {
  return p[0] == -q[0] && p[1] == -q[1] && p[2] == -q[2];
}

/// The exact stage of orient_sphere, out of line so that the filter stays small.
[[gnu::noinline]] int orient_sphere_uncertain(const Point3& a, const Point3& b, const Point3& c) {
  // Two equal or opposite rows: exactly 0, without the expansions (also for +0 / -0 mixes).
  if (a == b || b == c || a == c || is_opposite(a, b) || is_opposite(b, c) || is_opposite(a, c)) {
    return 0;
  }
  return orient_sphere_exact(a, b, c);
}

/// Exact sign of a d - b c for finite doubles. Filter: rounding is monotone (also through
/// underflow and overflow to infinity), so a d <= b c would give fl(a d) <= fl(b c); hence
/// fl(a d) > fl(b c) proves a d > b c, and the other way round. Only equal rounded products
/// leave the sign open: then expansions, or GMP outside their range.
int sign_det2(double a, double d, double b, double c) {
  const double x = a * d, y = b * c;
  if (x > y) return 1;
  if (x < y) return -1;
  if (in_range(a, kExp2Lo, kExp2Hi) && in_range(d, kExp2Lo, kExp2Hi) &&
      in_range(b, kExp2Lo, kExp2Hi) && in_range(c, kExp2Lo, kExp2Hi)) {
    return det2_expansion(a, d, b, c);
  }
  return sgn(mpq_class(a) * mpq_class(d) - mpq_class(b) * mpq_class(c));
}

/// The SoS sign of det[P; Q; R] (rows in increasing id order) when det[P; Q; R] = 0 exactly.
///
/// The perturbation: coordinate j of the point of rank r (ids in increasing order, over all ids
/// ever used: int64 order, so the scheme is one fixed configuration) is moved by
/// e_{r,j} = epsilon^(2^(3 r + j)) for an infinitesimal epsilon > 0; smaller ids, and within a
/// point lower coordinates, get the larger perturbations. By multilinearity the perturbed
/// determinant is a sum of monomials, one for each choice of perturbed rows and of distinct columns
/// for them: prod e_{r,j} times the determinant with those rows replaced by unit vectors e_j.
/// Exponents are sums of distinct powers of two, so distinct monomials never merge, and the
/// order of two monomials (as epsilon -> 0, the smaller exponent dominates) is the order of the
/// binary numbers: it depends on the relative order of the three ids only. The sign is the
/// sign of the first nonzero coefficient in increasing exponent order. With keys 3 r + j
/// (P0 P1 P2 = 0 1 2, Q0 Q1 Q2 = 3 4 5, R0 R1 R2 = 6 7 8) the sequence is (exponent: coefficient)
///    0: det[P;Q;R]
///    1: Q1 R2 - Q2 R1     2: Q2 R0 - Q0 R2     4: Q0 R1 - Q1 R0      (e_P0, e_P1, e_P2)
///    8: P2 R1 - P1 R2    10: -R2    12: R1                           (e_Q0, e_P1 e_Q0, ..)
///   16: P0 R2 - P2 R0    17: R2     20: -R0
///   32: P1 R0 - P0 R1    33: -R1    34: R0
///   64: P1 Q2 - P2 Q1    66: Q2     68: -Q1     80: -P2
///   84: -1  (e_P2 e_Q1 e_R0: det[e2; e1; e0] = -1, never 0, so the sequence ends here)
/// (generated by enumerating the valid key sets in binary order and expanding each determinant
/// symbolically; the tests check the signs against an independent polynomial expansion and a
/// concrete perturbation.) The 2x2 minors are decided exactly by sign_det2.
int sos_degenerate(const Point3& P, const Point3& Q, const Point3& R) {
  if (const int s = sign_det2(Q[1], R[2], Q[2], R[1])) return s;  // 1
  if (const int s = sign_det2(Q[2], R[0], Q[0], R[2])) return s;  // 2
  if (const int s = sign_det2(Q[0], R[1], Q[1], R[0])) return s;  // 4
  if (const int s = sign_det2(P[2], R[1], P[1], R[2])) return s;  // 8
  if (const int s = sign_of(R[2])) return -s;                     // 10
  if (const int s = sign_of(R[1])) return s;                      // 12
  if (const int s = sign_det2(P[0], R[2], P[2], R[0])) return s;  // 16
  // 17 (R2) is 0: R2 = 0 was found at 10.
  if (const int s = sign_of(R[0])) return -s;  // 20
  // Now R = 0 (10, 12, 20), so 32, 33 and 34 are 0 as well.
  if (const int s = sign_det2(P[1], Q[2], P[2], Q[1])) return s;  // 64
  if (const int s = sign_of(Q[2])) return s;                      // 66
  if (const int s = sign_of(Q[1])) return -s;                     // 68
  if (const int s = sign_of(P[2])) return -s;                     // 80
  return -1;                                                      // 84
}

}  // namespace

int orient_sphere(const Point3& a, const Point3& b, const Point3& c) {
  const int s = orient_sphere_filter(a, b, c);
  return s != kUncertain ? s : orient_sphere_uncertain(a, b, c);
}

int orient_sphere_exact(const Point3& a, const Point3& b, const Point3& c) {
  require_finite("orient_sphere", {a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
  bool expansion_ok = true;
  for (const Point3* p : {&a, &b, &c}) {
    for (double v : *p) expansion_ok = expansion_ok && in_range(v, kExp3Lo, kExp3Hi);
  }
  return expansion_ok ? orient_sphere_expansion(a, b, c) : orient_sphere_gmp(a, b, c);
}

bool same_ray(const Point3& p, const Point3& q) {
  if (p == q) return p[0] != 0 || p[1] != 0 || p[2] != 0;
  if (sign_det2(p[1], q[2], p[2], q[1]) != 0 || sign_det2(p[2], q[0], p[0], q[2]) != 0 ||
      sign_det2(p[0], q[1], p[1], q[0]) != 0) {
    return false;
  }
  // Proportional (or one of them zero): the same ray when a nonzero coordinate agrees in sign.
  for (int k = 0; k < 3; ++k) {
    if (p[k] != 0 || q[k] != 0) return sign_of(p[k]) == sign_of(q[k]);
  }
  return false;
}

int orient_sphere_sos(const Point3& a, std::int64_t ia, const Point3& b, std::int64_t ib,
                      const Point3& c, std::int64_t ic) {
  if (ia == ib || ib == ic || ia == ic) {
    // A repeated id is a repeated point: two equal rows, determinant 0 whatever the perturbation.
    const bool same = (ia != ib || a == b) && (ib != ic || b == c) && (ia != ic || a == c);
    if (!same) {
      throw Error(ErrorCode::InvalidArgument,
                  "orient_sphere_sos: points with equal ids differ (ids " + std::to_string(ia) +
                      ", " + std::to_string(ib) + ", " + std::to_string(ic) + ")");
    }
    require_finite("orient_sphere_sos", {a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
    return 0;
  }
  if (const int s = orient_sphere(a, b, c)) return s;
  // Sort the rows by id (three compare-and-swaps); each swap flips the determinant's sign.
  const Point3* p[3] = {&a, &b, &c};
  std::int64_t id[3] = {ia, ib, ic};
  int parity = 1;
  auto order = [&](int i, int j) {
    if (id[i] > id[j]) {
      std::swap(id[i], id[j]);
      std::swap(p[i], p[j]);
      parity = -parity;
    }
  };
  order(0, 1);
  order(1, 2);
  order(0, 1);
  return parity * sos_degenerate(*p[0], *p[1], *p[2]);
}

}  // namespace spheremorph
