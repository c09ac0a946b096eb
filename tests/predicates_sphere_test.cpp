// orient_sphere, orient_sphere_exact and orient_sphere_sos: exact signs on exactly and nearly
// degenerate inputs, agreement of the filtered predicate with the exact one and with an
// independent GMP evaluation written here, the alternating property, and for Simulation of
// Simplicity: never 0, equal to orient_sphere when that is not 0, equal to the sign of a
// determinant of actually perturbed points (a polynomial expansion in eps and a concrete small
// eps), and the Grassmann-Pluecker relations of a chirotope.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace {

using spheremorph::orient_sphere;
using spheremorph::orient_sphere_exact;
using spheremorph::orient_sphere_sos;
using spheremorph::Point3;

constexpr double kInf = std::numeric_limits<double>::infinity();

// v * 2^1074 as an integer: exact for every finite double (subnormals included).
mpz_class scaled_integer(double v) {
  if (v == 0) return 0;
  int e = 0;
  const double m = std::frexp(v, &e);  // v = m 2^e, 0.5 <= |m| < 1, m has <= 53 bits
  mpz_class z = static_cast<long>(std::ldexp(m, 53));
  const int shift = e - 53 + 1074;
  if (shift >= 0) {
    z <<= shift;
  } else {
    z >>= -shift;  // exact: the low bits of a subnormal's mantissa are zero
  }
  return z;
}

// The reference: det[a, b, c] by the Leibniz formula in integers (every coordinate scaled by
// 2^1074, which scales the determinant by a positive power of two).
int reference_sign(const Point3& a, const Point3& b, const Point3& c) {
  mpz_class A[3], B[3], C[3];
  for (int k = 0; k < 3; ++k) {
    A[k] = scaled_integer(a[k]);
    B[k] = scaled_integer(b[k]);
    C[k] = scaled_integer(c[k]);
  }
  const mpz_class det = A[0] * B[1] * C[2] + A[1] * B[2] * C[0] + A[2] * B[0] * C[1] -
                        A[2] * B[1] * C[0] - A[1] * B[0] * C[2] - A[0] * B[2] * C[1];
  return sgn(det);
}

// Plain floating-point sign, for showing that inputs are hard.
int naive_sign(const Point3& a, const Point3& b, const Point3& c) {
  const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                     a[2] * (b[0] * c[1] - b[1] * c[0]);
  return (det > 0) - (det < 0);
}

// |floating-point det| is at most 4 eps times the permanent: no first-order error bound can
// certify such a sign, so the predicate must decide it in its exact stage.
bool below_first_order_bound(const Point3& a, const Point3& b, const Point3& c) {
  const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                     a[2] * (b[0] * c[1] - b[1] * c[0]);
  const double perm = std::fabs(a[0]) * (std::fabs(b[1] * c[2]) + std::fabs(b[2] * c[1])) +
                      std::fabs(a[1]) * (std::fabs(b[2] * c[0]) + std::fabs(b[0] * c[2])) +
                      std::fabs(a[2]) * (std::fabs(b[0] * c[1]) + std::fabs(b[1] * c[0]));
  return std::fabs(det) <= 0x1p-51 * perm;
}

Point3 neg(const Point3& p) { return {-p[0], -p[1], -p[2]}; }

Point3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Point3 p{n(rng), n(rng), n(rng)};
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (r > 1e-3) return {p[0] / r, p[1] / r, p[2] / r};
  }
}

// p with every coordinate rounded to 24 significant bits (float precision), by Veltkamp's split
// rather than a float round trip: GCC 12.2 at -O2 vectorises static_cast<float> back to double
// in a std::array initialiser into a plain copy for two of the three elements (seen here).
Point3 to_float(const Point3& p) {
  Point3 r;
  for (int k = 0; k < 3; ++k) {
    const double c = (0x1p29 + 1.0) * p[k];
    r[k] = c - (c - p[k]);
  }
  return r;
}

// Checks the alternating property of one sign function on (a, b, c): cyclic shifts keep the sign,
// transpositions flip it.
void expect_alternating(const std::function<int(int, int, int)>& s, int a, int b, int c) {
  const int o = s(a, b, c);
  EXPECT_EQ(s(b, c, a), o);
  EXPECT_EQ(s(c, a, b), o);
  EXPECT_EQ(s(b, a, c), -o);
  EXPECT_EQ(s(a, c, b), -o);
  EXPECT_EQ(s(c, b, a), -o);
}

TEST(OrientSphere, SignConventionMatchesOrient3dAtTheCentre) {
  const Point3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_EQ(orient_sphere(x, y, z), 1);
  EXPECT_EQ(orient_sphere(y, x, z), -1);
  EXPECT_EQ(orient_sphere_exact(x, y, z), 1);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Point3 a = random_unit(rng), b = random_unit(rng), c = random_unit(rng);
    EXPECT_EQ(orient_sphere(a, b, c), spheremorph::orient3d(a, b, c, Point3{0, 0, 0}));
  }
}

TEST(OrientSphere, ExactZeroOnExactlyDegenerateInputs) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> small(-7, 7);
  int naive_nonzero = 0;
  for (int i = 0; i < 2000; ++i) {
    const Point3 a = random_unit(rng), b = random_unit(rng), c = random_unit(rng);
    // Repeated and antipodal points.
    for (const auto& [p, q, r] : {std::array{a, b, b}, std::array{a, a, c}, std::array{a, b, a},
                                  std::array{a, neg(a), c}, std::array{a, b, neg(b)}}) {
      EXPECT_EQ(orient_sphere(p, q, r), 0);
      EXPECT_EQ(orient_sphere_exact(p, q, r), 0);
    }
    // A great circle through exactly representable points: float coordinates times small
    // integers add up exactly in double, so s a + t b lies exactly in the plane of a and b.
    const Point3 fa = to_float(a), fb = to_float(b);
    const int s = small(rng), t = small(rng);
    const Point3 m{s * fa[0] + t * fb[0], s * fa[1] + t * fb[1], s * fa[2] + t * fb[2]};
    EXPECT_EQ(orient_sphere(fa, fb, m), 0) << i;
    EXPECT_EQ(orient_sphere(m, fa, fb), 0) << i;
    EXPECT_EQ(orient_sphere_exact(fa, fb, m), 0) << i;
    naive_nonzero += naive_sign(fa, fb, m) != 0;
  }
  // Plain floating point misses many of these zeros, so the exact stage decided them.
  EXPECT_GT(naive_nonzero, 200);
  // Points on the equator and on a tilted great circle with exact coordinates.
  for (double s : {0.5, 0.75, 0.6, 1.0 / 3.0, std::sqrt(0.5)}) {
    EXPECT_EQ(orient_sphere({1, 0, 0}, {0, 1, 0}, {s, s, 0}), 0);
    EXPECT_EQ(orient_sphere({s, s, 0}, {1, 0, 0}, {0, 1, 0}), 0);
  }
  const Point3 a{0.75, 0.5, 0.25}, b{0.125, -0.5, 1};
  EXPECT_EQ(orient_sphere(a, b, {3 * a[0] - 2 * b[0], 3 * a[1] - 2 * b[1], 3 * a[2] - 2 * b[2]}),
            0);
  EXPECT_EQ(orient_sphere(a, b, {0, 0, 0}), 0);
  EXPECT_EQ(orient_sphere({0.0, 0.5, 0.5}, {-0.0, -0.5, -0.5}, {1, 2, 3}), 0);
}

TEST(OrientSphere, PointsAHairOffThePlane) {
  // a, b on the equator with a x b = +z; c 1e-300 above or below it.
  const Point3 a{0.6, 0.8, 0}, b{-0.8, 0.6, 0};
  EXPECT_EQ(orient_sphere(a, b, {0.3, 0.7, 1e-300}), 1);
  EXPECT_EQ(orient_sphere(a, b, {0.3, 0.7, -1e-300}), -1);
  EXPECT_EQ(orient_sphere(a, b, {0.3, 0.7, 5e-324}), 1);  // the smallest subnormal
  EXPECT_EQ(orient_sphere(b, a, {-0.2, 0.9, 4e-320}), -1);
  EXPECT_EQ(orient_sphere({1, 0, 0}, {0, 1, 0}, {0.3, 0.7, 1e-300}), 1);
  // Generic a, b in the plane z = 0: the sign is that of (a x b)_z * c_z.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Point3 p{u(rng), u(rng), 0}, q{u(rng), u(rng), 0};
    const double cz = (i % 2 ? 1 : -1) * std::ldexp(1.0, -1074 + i % 1000);
    const Point3 c{u(rng), u(rng), cz};
    const int expect = reference_sign(p, q, c);
    EXPECT_EQ(orient_sphere(p, q, c), expect) << i;
    EXPECT_EQ(orient_sphere(c, p, q), expect) << i;
    EXPECT_NE(expect, 0);
  }
}

TEST(OrientSphere, TinyAndHugeMagnitudes) {
  // Products that underflow to 0 or overflow to infinity in floating point.
  EXPECT_EQ(orient_sphere({1e-160, 0, 0}, {0, 1e-160, 0}, {0, 0, 1e-160}), 1);
  EXPECT_EQ(orient_sphere({0, 1e-160, 0}, {1e-160, 0, 0}, {0, 0, 1e-160}), -1);
  EXPECT_EQ(orient_sphere({1, 0, 0}, {0, 1e-200, 0}, {0, 0, 1e-200}), 1);
  EXPECT_EQ(orient_sphere({1e300, 0, 0}, {0, 1e300, 0}, {0, 0, 1e300}), 1);
  EXPECT_EQ(orient_sphere({1e300, 1e300, 0}, {1e300, 1e300, 0}, {0, 0, 1e300}), 0);
  EXPECT_EQ(orient_sphere({1e300, 1e300, 1}, {-1e300, 1e300, 0}, {1e300, 5e299, 0}), -1);
  EXPECT_EQ(reference_sign({1e300, 1e300, 1}, {-1e300, 1e300, 0}, {1e300, 5e299, 0}), -1);
  // Random points scaled far beyond the range of the expansion stage, nearly degenerate.
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> exponent(-1000, 950);
  int zeros = 0;
  for (int i = 0; i < 3000; ++i) {
    const Point3 a = random_unit(rng), b = random_unit(rng);
    const double s = std::ldexp(1.0, exponent(rng)), t = std::ldexp(1.0, exponent(rng) / 8);
    const Point3 fa = to_float(a), fb = to_float(b);
    Point3 c{fa[0] + 3 * fb[0], fa[1] + 3 * fb[1], fa[2] + 3 * fb[2]};
    if (i % 3 == 1) c[i % 2] = std::nextafter(c[i % 2], kInf);
    const Point3 sa{fa[0] * s, fa[1] * s, fa[2] * s}, sc{c[0] * t, c[1] * t, c[2] * t};
    const int expect = reference_sign(sa, fb, sc);
    zeros += expect == 0;
    EXPECT_EQ(orient_sphere(sa, fb, sc), expect) << i;
    EXPECT_EQ(orient_sphere_exact(sa, fb, sc), expect) << i;
  }
  EXPECT_GT(zeros, 1000);
}

TEST(OrientSphere, NonFiniteInputThrowsInvalidArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Point3& bad : {Point3{nan, 0, 1}, Point3{0, kInf, 1}, Point3{-kInf, 0, 0}}) {
    for (int slot = 0; slot < 3; ++slot) {
      std::array<Point3, 3> p{Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}};
      p[slot] = bad;
      try {
        orient_sphere(p[0], p[1], p[2]);
        ADD_FAILURE() << "no throw, slot " << slot;
      } catch (const spheremorph::Error& e) {
        EXPECT_EQ(e.code(), spheremorph::ErrorCode::InvalidArgument);
      }
      EXPECT_THROW(orient_sphere_exact(p[0], p[1], p[2]), spheremorph::Error);
      EXPECT_THROW(orient_sphere_sos(p[0], 0, p[1], 1, p[2], 2), spheremorph::Error);
    }
  }
}

// The filtered predicate against the exact one on a million triples: random unit vectors,
// float-rounded near-degenerate combinations (some exactly degenerate, some a few ulps off), and
// every tenth against the independent reference.
TEST(OrientSphere, FilterAgreesWithExactOnAMillionTriples) {
  std::mt19937_64 rng(2025);
  std::uniform_int_distribution<int> small(-9, 9), ulps(-2, 2), kind(0, 3);
  std::uniform_real_distribution<double> u(-1, 1);
  int zeros = 0, naive_wrong = 0, below_bound = 0, checked = 0;
  for (int i = 0; i < 1000000; ++i) {
    Point3 a = random_unit(rng), b = random_unit(rng), c;
    switch (kind(rng)) {
      case 0:  // generic
        c = random_unit(rng);
        break;
      case 1: {  // exactly on the great circle through float-rounded a and b
        a = to_float(a);
        b = to_float(b);
        const int s = small(rng), t = small(rng);
        for (int k = 0; k < 3; ++k) c[k] = s * a[k] + t * b[k];
        break;
      }
      case 2: {  // near it: a few ulps off in each coordinate
        a = to_float(a);
        b = to_float(b);
        const int s = small(rng), t = small(rng);
        for (int k = 0; k < 3; ++k) {
          c[k] = s * a[k] + t * b[k];
          for (int n = ulps(rng); n != 0; n += n > 0 ? -1 : 1) {
            c[k] = std::nextafter(c[k], n > 0 ? kInf : -kInf);
          }
        }
        break;
      }
      default: {  // a rounded real combination: within rounding of the plane
        const double s = u(rng), t = u(rng);
        for (int k = 0; k < 3; ++k) c[k] = s * a[k] + t * b[k];
        break;
      }
    }
    const int f = orient_sphere(a, b, c);
    const int e = orient_sphere_exact(a, b, c);
    ASSERT_EQ(f, e) << "triple " << i;
    zeros += e == 0;
    naive_wrong += naive_sign(a, b, c) != e;
    below_bound += below_first_order_bound(a, b, c);
    if (i % 10 == 0) {
      ASSERT_EQ(e, reference_sign(a, b, c)) << "triple " << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 100000);
  EXPECT_GT(zeros, 100000);        // exact degeneracies really occurred
  EXPECT_GT(naive_wrong, 150000);  // floating point alone is often wrong on them
  EXPECT_GT(below_bound, 600000);  // so the exact stage ran often
}

TEST(OrientSphere, AlternatingOnRandomAndDegenerateTriples) {
  std::mt19937_64 rng(9);
  for (int i = 0; i < 3000; ++i) {
    const Point3 a = to_float(random_unit(rng)), b = to_float(random_unit(rng));
    Point3 c = random_unit(rng);
    if (i % 3 == 1) c = {a[0] - 2 * b[0], a[1] - 2 * b[1], a[2] - 2 * b[2]};
    if (i % 3 == 2) c = {a[0] + b[0], a[1] + b[1], std::nextafter(a[2] + b[2], 0.0)};
    const std::array<Point3, 3> p{a, b, c};
    expect_alternating([&](int x, int y, int z) { return orient_sphere(p[x], p[y], p[z]); }, 0, 1,
                       2);
  }
}

// --- Simulation of Simplicity.

// Points with small integer coordinates, heavily degenerate: the grid {-1, 0, 1}^3 (the origin,
// antipodal pairs, many points on common great circles), duplicates, and points in z = 0.
std::vector<Point3> degenerate_set() {
  std::vector<Point3> pts;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) pts.push_back({double(x), double(y), double(z)});
    }
  }
  pts.push_back({1, 0, 0});
  pts.push_back({1, 0, 0});
  pts.push_back({0, 0, 0});
  pts.push_back({-1, -1, -1});
  pts.push_back({2, 1, 0});
  pts.push_back({1, 2, 0});
  pts.push_back({2, -1, 0});
  return pts;
}

// Ids: distinct, spread over the whole int64 range, in no particular order.
std::vector<std::int64_t> shuffled_ids(std::size_t n, std::uint64_t seed) {
  std::vector<std::int64_t> ids{std::numeric_limits<std::int64_t>::min(),
                                std::numeric_limits<std::int64_t>::max(), 0, -1, 1};
  std::mt19937_64 rng(seed);
  while (ids.size() < n) {
    const auto v = static_cast<std::int64_t>(rng());
    if (std::find(ids.begin(), ids.end(), v) == ids.end()) ids.push_back(v);
  }
  ids.resize(n);
  std::shuffle(ids.begin(), ids.end(), rng);
  return ids;
}

TEST(OrientSphereSos, NeverZeroAlternatingAndEqualToOrientSphereWhenThatDecides) {
  const std::vector<Point3> pts = degenerate_set();
  const std::vector<std::int64_t> ids = shuffled_ids(pts.size(), 1);
  const int n = static_cast<int>(pts.size());
  auto sos = [&](int x, int y, int z) {
    return orient_sphere_sos(pts[x], ids[x], pts[y], ids[y], pts[z], ids[z]);
  };
  int degenerate = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        const int s = sos(i, j, k);
        ASSERT_NE(s, 0) << i << " " << j << " " << k;
        const int o = orient_sphere(pts[i], pts[j], pts[k]);
        if (o != 0) {
          EXPECT_EQ(s, o);
        } else {
          ++degenerate;
        }
        expect_alternating(sos, i, j, k);
      }
    }
  }
  EXPECT_GT(degenerate, 2000);  // most triples are degenerate: SoS decided them
  // Random (non-degenerate) triples: SoS is orient_sphere.
  std::mt19937_64 rng(4);
  for (int i = 0; i < 10000; ++i) {
    const Point3 a = random_unit(rng), b = random_unit(rng), c = random_unit(rng);
    ASSERT_EQ(orient_sphere_sos(a, 7, b, -3, c, 12), orient_sphere(a, b, c));
  }
}

TEST(OrientSphereSos, DependsOnTheOrderOfIdsOnly) {
  const std::vector<Point3> pts = degenerate_set();
  const std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  const std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  const int n = static_cast<int>(pts.size());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        if (i == j || j == k || i == k) continue;
        // Ids 1 < 2 < 3 against other increasing triples.
        const int s = orient_sphere_sos(pts[i], 1, pts[j], 2, pts[k], 3);
        ASSERT_EQ(orient_sphere_sos(pts[i], lo, pts[j], 0, pts[k], hi), s);
        ASSERT_EQ(orient_sphere_sos(pts[i], -9, pts[j], -8, pts[k], std::int64_t{1} << 62), s);
      }
    }
  }
}

TEST(OrientSphereSos, EqualIdsMeanEqualPointsAndGiveZero) {
  const Point3 a{1, 0, 0}, b{0, 1, 0};
  EXPECT_EQ(orient_sphere_sos(a, 5, a, 5, b, 6), 0);
  EXPECT_EQ(orient_sphere_sos(a, 5, b, 6, a, 5), 0);
  EXPECT_EQ(orient_sphere_sos(b, 6, a, 5, a, 5), 0);
  EXPECT_EQ(orient_sphere_sos(a, 5, a, 5, a, 5), 0);
  try {
    orient_sphere_sos(a, 5, b, 5, b, 6);
    ADD_FAILURE() << "equal ids on different points were accepted";
  } catch (const spheremorph::Error& e) {
    EXPECT_EQ(e.code(), spheremorph::ErrorCode::InvalidArgument);
  }
}

// The perturbed determinant as an exact polynomial in eps, independent of the library's table:
// coordinate j of the point of rank r (ids ascending) is p_j + eps^(2^(3r + j)); the entries are
// sparse polynomials (exponent -> coefficient), the determinant their Leibniz sum, and its sign
// for eps -> 0+ that of the coefficient of the lowest exponent. Coefficients are the doubles
// scaled by 2^1074 (integers), which scales the whole determinant by a positive factor.
using Poly = std::map<std::uint64_t, mpz_class>;

Poly poly_mul(const Poly& f, const Poly& g) {
  Poly h;
  for (const auto& [ef, cf] : f) {
    for (const auto& [eg, cg] : g) h[ef + eg] += cf * cg;
  }
  return h;
}

int perturbed_sign_polynomial(const std::array<Point3, 3>& p, const std::array<int, 3>& rank) {
  Poly m[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 3; ++j) {
      m[r][j][0] = scaled_integer(p[r][j]);
      m[r][j][std::uint64_t{1} << (3 * rank[r] + j)] += scaled_integer(1.0);
    }
  }
  Poly det;
  std::array<int, 3> perm{0, 1, 2};
  do {
    int inversions = 0;
    for (int x = 0; x < 3; ++x) {
      for (int y = x + 1; y < 3; ++y) inversions += perm[x] > perm[y];
    }
    const Poly term = poly_mul(poly_mul(m[0][perm[0]], m[1][perm[1]]), m[2][perm[2]]);
    for (const auto& [e, c] : term) det[e] += inversions % 2 ? -c : c;
  } while (std::next_permutation(perm.begin(), perm.end()));
  for (const auto& [e, c] : det) {
    if (c != 0) return sgn(c);
  }
  return 0;
}

std::vector<int> ranks_of(const std::vector<std::int64_t>& ids) {
  std::vector<int> order(ids.size()), rank(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return ids[x] < ids[y]; });
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<int>(r);
  return rank;
}

TEST(OrientSphereSos, MatchesThePolynomialExpansionOfThePerturbedDeterminant) {
  // 21 points: keys 3 r + j < 63 fit exponents in 64 bits.
  std::vector<Point3> pts = degenerate_set();
  std::mt19937_64 rng(8);
  std::shuffle(pts.begin(), pts.end(), rng);
  pts.resize(21);
  pts[3] = pts[4];       // a duplicate
  pts[5] = neg(pts[6]);  // an antipode
  pts[7] = {0, 0, 0};    // the centre
  pts[8] = {2, -1, 0};   // on the equator
  const std::vector<std::int64_t> ids = shuffled_ids(pts.size(), 2);
  const std::vector<int> rank = ranks_of(ids);
  const int n = static_cast<int>(pts.size());
  int compared = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        if (i == j || j == k || i == k) continue;
        const int expect =
            perturbed_sign_polynomial({pts[i], pts[j], pts[k]}, {rank[i], rank[j], rank[k]});
        ASSERT_NE(expect, 0);
        ASSERT_EQ(orient_sphere_sos(pts[i], ids[i], pts[j], ids[j], pts[k], ids[k]), expect)
            << i << " " << j << " " << k;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, n * (n - 1) * (n - 2));
}

// Real (non-integer) degenerate configurations whose 2x2 minors are tiny but not zero: points
// nearly parallel to q (a few ulps off a multiple of it), exact multiples of q, its antipode, a
// duplicate and the centre. The determinants through q and its duplicate are exactly 0, so SoS
// decides them from the minors, where plain floating point misjudges signs.
TEST(OrientSphereSos, MatchesThePolynomialExpansionOnNearlyParallelRealPoints) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> ulps(-2, 2);
  int compared = 0, tiny_minors = 0;
  for (int round = 0; round < 8; ++round) {
    const Point3 q = random_unit(rng);
    std::vector<Point3> pts{q, q, neg(q), {2 * q[0], 2 * q[1], 2 * q[2]}, {0, 0, 0}};
    for (int extra = 0; extra < 7; ++extra) {
      const double t = std::ldexp(1.0 + extra / 8.0, extra % 3 - 1);
      Point3 r;
      for (int k = 0; k < 3; ++k) {
        r[k] = t * q[k];
        for (int n = ulps(rng); n != 0; n += n > 0 ? -1 : 1) {
          r[k] = std::nextafter(r[k], n > 0 ? kInf : -kInf);
        }
      }
      pts.push_back(r);
    }
    const std::vector<std::int64_t> ids = shuffled_ids(pts.size(), 100 + round);
    const std::vector<int> rank = ranks_of(ids);
    const int n = static_cast<int>(pts.size());
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          if (i == j || j == k || i == k) continue;
          const int expect =
              perturbed_sign_polynomial({pts[i], pts[j], pts[k]}, {rank[i], rank[j], rank[k]});
          ASSERT_EQ(orient_sphere_sos(pts[i], ids[i], pts[j], ids[j], pts[k], ids[k]), expect)
              << "round " << round << ": " << i << " " << j << " " << k;
          ++compared;
        }
      }
      for (int j = 0; j < n; ++j) {
        const Point3 &a = pts[i], &b = pts[j];
        const double m = a[0] * b[1] - a[1] * b[0];
        tiny_minors += i != j && m != 0 && std::fabs(m) < 1e-15;
      }
    }
  }
  EXPECT_EQ(compared, 8 * 12 * 11 * 10);
  EXPECT_GT(tiny_minors, 100);
}

// One concrete real configuration: eps = 2^-10 and coordinate j of the point of rank r moved by
// eps^(2^(3 r + j)). With coordinates |p| <= 2 the perturbed determinant is a sum of at most 34
// monomials (1 + 9 + 18 + 6 choices of perturbed rows and columns) whose coefficients are
// integers of total absolute value <= 48 + 9 * 8 + 18 * 2 + 6 = 162 < 2^10. The exponents are
// distinct integers, so the first nonzero term (|coefficient| >= 1) outweighs all later ones
// together (each at least one power of eps smaller): the sign of this real determinant is the
// SoS sign. Evaluated exactly with integers, everything scaled by 2^(10 * 2^(3n)); sets of five
// points keep the numbers near 2^(3 * 10 * 2^15).
TEST(OrientSphereSos, MatchesTheDeterminantOfAConcretePerturbation) {
  const std::vector<std::vector<Point3>> sets{
      {{1, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 0}},
      {{1, 1, 0}, {0, 1, 0}, {2, 2, 0}, {1, 0, 0}, {-1, -1, 0}},
      {{1, 1, 1}, {-1, -1, -1}, {2, 2, 2}, {1, 0, -1}, {0, 1, -1}},
      {{0, 0, 1}, {0, 0, -1}, {0, 0, 2}, {1, -1, 0}, {2, 0, 0}}};
  constexpr int kBits = 10;
  for (std::size_t set = 0; set < sets.size(); ++set) {
    const std::vector<Point3>& pts = sets[set];
    const int n = static_cast<int>(pts.size());
    const std::vector<std::int64_t> ids = shuffled_ids(pts.size(), 10 + set);
    const std::vector<int> rank = ranks_of(ids);
    const unsigned long scale = kBits * (1ul << (3 * n));  // > every perturbation exponent
    std::vector<std::array<mpz_class, 3>> q(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < 3; ++j) {
        const unsigned long shift = kBits * (1ul << (3 * rank[i] + j));
        mpz_class v = static_cast<long>(pts[i][j]);
        v <<= scale;
        mpz_class e = 1;
        e <<= scale - shift;
        q[i][j] = v + e;
      }
    }
    int degenerate = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        for (int k = j + 1; k < n; ++k) {
          const auto &A = q[i], &B = q[j], &C = q[k];
          const mpz_class det = A[0] * (B[1] * C[2] - B[2] * C[1]) +
                                A[1] * (B[2] * C[0] - B[0] * C[2]) +
                                A[2] * (B[0] * C[1] - B[1] * C[0]);
          const int s = orient_sphere_sos(pts[i], ids[i], pts[j], ids[j], pts[k], ids[k]);
          ASSERT_NE(sgn(det), 0);
          EXPECT_EQ(s, sgn(det)) << "set " << set << ": " << i << " " << j << " " << k;
          EXPECT_EQ(orient_sphere_sos(pts[k], ids[k], pts[j], ids[j], pts[i], ids[i]), -sgn(det));
          degenerate += orient_sphere(pts[i], pts[j], pts[k]) == 0;
        }
      }
    }
    EXPECT_GE(degenerate, 4) << "set " << set;
  }
}

// Three-term Grassmann-Pluecker relations of a rank-3 chirotope: for a pivot x and any four
// further points a, b, c, d, [xab][xcd] - [xac][xbd] + [xad][xbc] = 0 for real vectors, so the
// signs {chi(xab) chi(xcd), -chi(xac) chi(xbd), chi(xad) chi(xbc)}, all nonzero here, must contain
// both +1 and -1. Returns the number of violated relations.
int grassmann_pluecker_violations(int n, const std::function<int(int, int, int)>& chi) {
  int violations = 0;
  for (int x = 0; x < n; ++x) {
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        for (int c = b + 1; c < n; ++c) {
          for (int d = c + 1; d < n; ++d) {
            if (x == a || x == b || x == c || x == d) continue;
            const int t1 = chi(x, a, b) * chi(x, c, d);
            const int t2 = -chi(x, a, c) * chi(x, b, d);
            const int t3 = chi(x, a, d) * chi(x, b, c);
            const bool has_pos = t1 > 0 || t2 > 0 || t3 > 0;
            const bool has_neg = t1 < 0 || t2 < 0 || t3 < 0;
            const bool all_zero = t1 == 0 && t2 == 0 && t3 == 0;
            violations += !(all_zero || (has_pos && has_neg));
          }
        }
      }
    }
  }
  return violations;
}

TEST(OrientSphereSos, SignsFormAChirotope) {
  std::vector<Point3> pts{{1, 0, 0}, {1, 0, 0},    {-1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                          {0, 0, 0}, {0, 0, 1},    {0, 0, -1}, {2, 2, 0}, {1, -1, 0},
                          {1, 1, 1}, {-1, -1, -1}, {0, 1, 1}};
  const int n = static_cast<int>(pts.size());
  const std::vector<std::int64_t> ids = shuffled_ids(pts.size(), 3);
  auto chi = [&](int x, int y, int z) {
    return orient_sphere_sos(pts[x], ids[x], pts[y], ids[y], pts[z], ids[z]);
  };
  EXPECT_EQ(grassmann_pluecker_violations(n, chi), 0);
  // The check can fail: random signs on the triples (extended to permutations by the alternating
  // rule) are no chirotope.
  std::mt19937_64 rng(12);
  std::map<std::array<int, 3>, int> random_sign;
  auto flipped = [&](int x, int y, int z) {
    std::array<int, 3> s{x, y, z};
    int parity = 1;
    for (int pass = 0; pass < 2; ++pass) {
      for (int t = 0; t + 1 < 3; ++t) {
        if (s[t] > s[t + 1]) {
          std::swap(s[t], s[t + 1]);
          parity = -parity;
        }
      }
    }
    auto [it, fresh] = random_sign.try_emplace(s, 0);
    if (fresh) it->second = rng() % 2 ? 1 : -1;
    return parity * it->second;
  };
  EXPECT_GT(grassmann_pluecker_violations(n, flipped), 0);
}

}  // namespace
