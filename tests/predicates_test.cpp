// Exact predicates: signs on easy and exactly degenerate inputs, underflow and overflow, symmetry,
// and agreement with a plain GMP evaluation (written here, independently) on near-degenerate
// random inputs where floating point alone gets the sign wrong.
#include "spheremorph/core/predicates.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "spheremorph/core/errors.h"

namespace {

using spheremorph::collinear;
using spheremorph::orient2d;
using spheremorph::orient3d;
using spheremorph::Point3;

// The reference: the determinants in rationals, straight from their definitions.
int gmp_orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const mpq_class det = (mpq_class(bx) - mpq_class(ax)) * (mpq_class(cy) - mpq_class(ay)) -
                        (mpq_class(by) - mpq_class(ay)) * (mpq_class(cx) - mpq_class(ax));
  return sgn(det);
}

int gmp_orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  mpq_class m[3][3];
  for (int k = 0; k < 3; ++k) {
    m[0][k] = mpq_class(a[k]) - mpq_class(d[k]);
    m[1][k] = mpq_class(b[k]) - mpq_class(d[k]);
    m[2][k] = mpq_class(c[k]) - mpq_class(d[k]);
  }
  const mpq_class det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                        m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                        m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return sgn(det);
}

bool gmp_collinear(const Point3& a, const Point3& b, const Point3& c) {
  mpq_class u[3], v[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = mpq_class(b[k]) - mpq_class(a[k]);
    v[k] = mpq_class(c[k]) - mpq_class(a[k]);
  }
  return u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 &&
         u[0] * v[1] - u[1] * v[0] == 0;
}

int naive_orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  return (det > 0) - (det < 0);
}

TEST(Orient2d, SignsOfSimpleTurns) {
  EXPECT_EQ(orient2d(0, 0, 1, 0, 0, 1), 1);
  EXPECT_EQ(orient2d(0, 0, 0, 1, 1, 0), -1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 2, 2), 0);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 2, 2.0000000000000004), 1);
}

TEST(Orient2d, ExactlyCollinearAwkwardCoordinates) {
  // Multiples of an awkward direction by powers of two are exact, so these lie exactly on one
  // line through the origin although no coordinate is a short binary fraction.
  const double vx = 0.1, vy = 0.7;
  EXPECT_EQ(orient2d(vx, vy, 2 * vx, 2 * vy, -0.5 * vx, -0.5 * vy), 0);
  EXPECT_EQ(orient2d(vx * 0x1p-40, vy * 0x1p-40, vx * 0x1p60, vy * 0x1p60, -vx, -vy), 0);
  // a + t (b - a) with t = 1/2, representable by construction.
  const double ax = 1, ay = 1, bx = 1 + 3 * 0x1p-30, by = 1 + 5 * 0x1p-30;
  const double cx = ax + 0.5 * (bx - ax), cy = ay + 0.5 * (by - ay);
  ASSERT_EQ(gmp_orient2d(ax, ay, bx, by, cx, cy), 0);
  EXPECT_EQ(orient2d(ax, ay, bx, by, cx, cy), 0);
  // Large integers near 2^53: differences are exact, products are not.
  const double big = 9007199254740991.0;  // 2^53 - 1
  EXPECT_EQ(orient2d(big, 1, big - 1, 3, big - 2, 5), 0);
  EXPECT_EQ(orient2d(big, 1, big - 1, 3, big - 2, 7), -1);
}

TEST(Orient2d, OneThreeHundredthOffALine) {
  // c is 1e-300 below the diagonal through a and b.
  EXPECT_EQ(orient2d(0, 0, 1, 1, 3e-300, 2e-300), -1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 2e-300, 3e-300), 1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 3e-300, 3e-300), 0);
}

TEST(Orient2d, TinyMagnitudesThatUnderflow) {
  // Every product is about 1e-400: it underflows to zero in doubles, so a filter without an
  // underflow term would call these collinear. The exact answers differ.
  const double c = 3e-200, c_up = std::nextafter(3e-200, 1.0);
  ASSERT_EQ(naive_orient2d(0, 0, 1e-200, 1e-200, c, c_up), 0);
  EXPECT_EQ(gmp_orient2d(0, 0, 1e-200, 1e-200, c, c_up), 1);
  EXPECT_EQ(orient2d(0, 0, 1e-200, 1e-200, c, c_up), 1);
  EXPECT_EQ(orient2d(0, 0, 1e-200, 1e-200, c_up, c), -1);
  EXPECT_EQ(orient2d(0, 0, 1e-200, 1e-200, c, c), 0);
  const double sub = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(orient2d(0, 0, sub, 0, 0, sub), 1);
  EXPECT_EQ(orient2d(0, 0, sub, sub, 2 * sub, 2 * sub), 0);
}

TEST(Orient2d, HugeMagnitudesThatOverflow) {
  // Products near 1e600 overflow to infinity; the exact stage still decides.
  const double h = 1e300, h_up = std::nextafter(1e300, 2e300);
  EXPECT_EQ(orient2d(-h, -h, h, h, h_up, h), gmp_orient2d(-h, -h, h, h, h_up, h));
  EXPECT_EQ(orient2d(-h, -h, h, h, h_up, h), -1);
  EXPECT_EQ(orient2d(-h, -h, h, h, 0.5 * h, 0.5 * h), 0);
  const double m = std::numeric_limits<double>::max();
  EXPECT_EQ(orient2d(-m, 0, m, 0, 0, m), 1);
}

TEST(Orient2d, DuplicatedPoints) {
  EXPECT_EQ(orient2d(0.1, 0.3, 0.1, 0.3, 5, 7), 0);
  EXPECT_EQ(orient2d(0.1, 0.3, 5, 7, 0.1, 0.3), 0);
  EXPECT_EQ(orient2d(0.1, 0.3, 0.1, 0.3, 0.1, 0.3), 0);
  EXPECT_EQ(orient2d(0.0, 0.0, -0.0, -0.0, 1, 1), 0);
}

TEST(Orient2d, NonFiniteInputThrowsInvalidArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  try {
    orient2d(0, 0, 1, nan, 0, 1);
    FAIL() << "no exception for NaN";
  } catch (const spheremorph::Error& e) {
    EXPECT_EQ(e.code(), spheremorph::ErrorCode::InvalidArgument);
  }
  EXPECT_THROW(orient2d(0, 0, inf, 0, 0, 1), spheremorph::Error);
  EXPECT_THROW(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, inf}), spheremorph::Error);
}

TEST(Orient3d, SignConvention) {
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(orient3d(a, b, c, {0, 0, -1}), 1);  // below the counter-clockwise triangle
  EXPECT_EQ(orient3d(a, b, c, {0, 0, 1}), -1);
  EXPECT_EQ(orient3d(a, b, c, {0.3, 0.3, 0}), 0);
  EXPECT_EQ(orient3d(a, b, c, {0.3, 0.3, -1e-300}), 1);
}

TEST(Orient3d, ExactlyCoplanarAwkwardAndExtremePoints) {
  const Point3 u{0.1, 0.7, -0.3}, v{1.0 / 3, 0.2, 0.9};
  auto combo = [&](double s, double t) {  // s u + t v, exact for powers of two
    return Point3{s * u[0] + t * v[0], s * u[1] + t * v[1], s * u[2] + t * v[2]};
  };
  const Point3 o{0, 0, 0};
  const Point3 p = combo(1, 0), q = combo(0, 1), r{4 * u[0], 4 * u[1], 4 * u[2]};
  EXPECT_EQ(orient3d(o, p, q, r), 0);
  EXPECT_EQ(gmp_orient3d(o, p, q, r), 0);
  // Tiny: the triple products underflow.
  const Point3 t1{1e-120, 0, 0}, t2{0, 1e-120, 0}, t3{0, 0, 1e-120};
  EXPECT_EQ(orient3d(o, t1, t2, t3), gmp_orient3d(o, t1, t2, t3));
  EXPECT_EQ(orient3d(o, t1, t2, t3), -1);
  // Huge: the triple products overflow.
  const Point3 h1{1e200, 0, 0}, h2{0, 1e200, 0}, h3{0, 0, -1e200};
  EXPECT_EQ(orient3d(o, h1, h2, h3), 1);
  EXPECT_EQ(orient3d(o, h1, h2, {1e200, 1e200, 0}), 0);
}

TEST(Orient3d, DuplicatedPoints) {
  const Point3 a{0.1, 0.2, 0.3}, b{1.7, -2.5, 3.25}, c{-4, 5, 0.125};
  EXPECT_EQ(orient3d(a, a, b, c), 0);
  EXPECT_EQ(orient3d(a, b, c, c), 0);
  EXPECT_EQ(orient3d(a, b, a, c), 0);
}

TEST(Collinear, ExactDecisions) {
  const Point3 v{0.1, 0.7, -0.3};
  EXPECT_TRUE(
      collinear(v, {2 * v[0], 2 * v[1], 2 * v[2]}, {-0.25 * v[0], -0.25 * v[1], -0.25 * v[2]}));
  EXPECT_TRUE(collinear(v, v, {5, 6, 7}));                   // two coincide
  EXPECT_TRUE(collinear(v, v, v));                           // all coincide
  EXPECT_TRUE(collinear({0, 0, 0}, {0, 0, 1}, {0, 0, -7}));  // on an axis: two projections vanish
  EXPECT_FALSE(collinear({0, 0, 0}, {1, 1, 1}, {2, 2, std::nextafter(2.0, 3.0)}));
  EXPECT_FALSE(collinear({0, 0, 0}, {1, 1, 0}, {3e-300, 2e-300, 0}));
  EXPECT_FALSE(collinear({0, 0, 0}, {0, 1, 1}, {0, 1e-300, 0}));  // only the yz plane sees it
  EXPECT_FALSE(collinear({0, 0, 0}, {1, 0, 1}, {1e-300, 0, 0}));  // only the zx plane sees it
  // Midpoint of an awkward segment (halving is exact): collinear; one ulp off: not.
  const Point3 a{0.1, 0.0, 0.3}, b{0.0, 0.1, 0.45};  // 0.3 + 0.45 is exact
  const Point3 m{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  ASSERT_TRUE(gmp_collinear(a, b, m));
  EXPECT_TRUE(collinear(a, b, m));
  EXPECT_FALSE(collinear(a, b, {m[0], std::nextafter(m[1], 1.0), m[2]}));
}

TEST(Predicates, AntisymmetryUnderSwapsOnRandomInputs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    // Half of the cases nearly degenerate: c close to the segment ab.
    const double t = u(rng);
    Point3 c{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
    if (i % 2) c = {u(rng), u(rng), u(rng)};
    const Point3 d{a[0] + 0.5 * (c[0] - a[0]), a[1] + 0.5 * (c[1] - a[1]), u(rng)};
    const int o = orient2d(a[0], a[1], b[0], b[1], c[0], c[1]);
    EXPECT_EQ(orient2d(b[0], b[1], c[0], c[1], a[0], a[1]), o);
    EXPECT_EQ(orient2d(c[0], c[1], a[0], a[1], b[0], b[1]), o);
    EXPECT_EQ(orient2d(b[0], b[1], a[0], a[1], c[0], c[1]), -o);
    EXPECT_EQ(orient2d(a[0], a[1], c[0], c[1], b[0], b[1]), -o);
    const int s = orient3d(a, b, c, d);
    EXPECT_EQ(orient3d(b, a, c, d), -s);
    EXPECT_EQ(orient3d(a, c, b, d), -s);
    EXPECT_EQ(orient3d(a, b, d, c), -s);
    EXPECT_EQ(orient3d(d, b, c, a), -s);
    EXPECT_EQ(orient3d(b, c, a, d), s);
    EXPECT_EQ(collinear(a, b, c), collinear(c, a, b));
    EXPECT_EQ(collinear(a, b, c), collinear(b, a, c));
  }
}

// Nudges x by k ulps (k may be negative).
double nudge(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

TEST(Predicates, AgreeWithPlainGmpOnNearDegenerateRandomInputs) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ulps(-3, 3);
  std::uniform_int_distribution<int> exponent(-60, 60);
  int zeros2 = 0, naive_wrong2 = 0, zeros3 = 0, collinear_count = 0;
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, exponent(rng));
    const double shift = (i % 3 == 0) ? std::ldexp(u(rng), exponent(rng)) : 0.0;
    auto point = [&] {
      return Point3{shift + scale * u(rng), shift + scale * u(rng), shift + scale * u(rng)};
    };
    const Point3 a = point(), b = point(), e = point();
    const double t = (i % 4 == 0) ? 0.5 : u(rng);
    Point3 c;
    for (int k = 0; k < 3; ++k) c[k] = nudge(a[k] + t * (b[k] - a[k]), i % 5 ? ulps(rng) : 0);
    const int o = orient2d(a[0], a[1], b[0], b[1], c[0], c[1]);
    const int g = gmp_orient2d(a[0], a[1], b[0], b[1], c[0], c[1]);
    ASSERT_EQ(o, g) << "orient2d case " << i;
    EXPECT_EQ(spheremorph::orient2d_exact(a[0], a[1], b[0], b[1], c[0], c[1]), g);
    zeros2 += g == 0;
    naive_wrong2 += naive_orient2d(a[0], a[1], b[0], b[1], c[0], c[1]) != g;
    ASSERT_EQ(collinear(a, b, c), gmp_collinear(a, b, c)) << "collinear case " << i;
    collinear_count += gmp_collinear(a, b, c);
    // d near the plane of a, b, e.
    const double s = u(rng), w = u(rng);
    Point3 d;
    for (int k = 0; k < 3; ++k) {
      d[k] = nudge(a[k] + s * (b[k] - a[k]) + w * (e[k] - a[k]), i % 5 ? ulps(rng) : 0);
    }
    const int o3 = orient3d(a, b, e, d);
    const int g3 = gmp_orient3d(a, b, e, d);
    ASSERT_EQ(o3, g3) << "orient3d case " << i;
    EXPECT_EQ(spheremorph::orient3d_exact(a, b, e, d), g3);
    zeros3 += g3 == 0;
  }
  // The inputs really were degenerate or nearly so: exact zeros occur, and plain floating point
  // gets many signs wrong (those the filter must not certify).
  EXPECT_GT(zeros2, 500);
  EXPECT_GT(naive_wrong2, 500);
  EXPECT_GT(zeros3, 300);
  EXPECT_GT(collinear_count, 500);
}

}  // namespace
