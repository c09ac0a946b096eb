// LinearInterpolator and frame_times: exact ends, the midpoint, linearity within rounding, the
// range checks, and evenly spaced times that include 0 and 1.
#include "spheremorph/morph/interpolate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "helpers.h"
#include "merged_fixture.h"
#include "spheremorph/core/errors.h"

namespace spheremorph::test {
namespace {

/// The merged mesh of the level-3 icosphere with a stretched, rotated copy, with a -0.0 and a
/// subnormal on A (the ends must keep them bit for bit).
MergedMesh sample_merged() {
  const Mesh a = icosphere(3);
  MergedMesh m = merged_of(a, stretched_rotated(a.V));
  m.PA(0, 0) = -0.0;
  m.PB(1, 1) = std::numeric_limits<double>::denorm_min();
  return m;
}

bool same_bits(const Eigen::MatrixX3d& x, const Eigen::MatrixX3d& y) {
  return x.rows() == y.rows() &&
         std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<std::size_t>(x.size())) == 0;
}

ErrorCode error_of(const Interpolator& in, double t) {
  try {
    in.positions(t);
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::Internal;  // no error: the caller's expectation fails
}

TEST(LinearInterpolator, EndsAreTheTwoSurfacesBitForBit) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  EXPECT_EQ(lin.name(), "linear");
  EXPECT_TRUE(same_bits(lin.positions(0.0), m.PA));
  EXPECT_TRUE(same_bits(lin.positions(-0.0), m.PA));
  EXPECT_TRUE(same_bits(lin.positions(1.0), m.PB));
  EXPECT_TRUE(std::signbit(lin.positions(0.0)(0, 0)));
}

TEST(LinearInterpolator, MidpointIsTheAverage) {
  const MergedMesh m = sample_merged();
  const std::unique_ptr<Interpolator> in = std::make_unique<LinearInterpolator>(m);
  const Eigen::MatrixX3d mid = in->positions(0.5);
  // 0.5·a + 0.5·b rounds once, like (a + b) / 2 (halving is exact): they are equal.
  ASSERT_EQ(mid.rows(), m.PA.rows());
  for (Eigen::Index v = 0; v < mid.rows(); ++v) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(mid(v, k), (m.PA(v, k) + m.PB(v, k)) / 2) << v;
  }
}

TEST(LinearInterpolator, InBetweenIsLinearWithinRounding) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (const double t : {1e-9, 0.1, 1.0 / 3, 0.75, 1 - 1e-12}) {
    const Eigen::MatrixX3d P = lin.positions(t);
    for (Eigen::Index v = 0; v < P.rows(); ++v) {
      for (int k = 0; k < 3; ++k) {
        const double a = m.PA(v, k), b = m.PB(v, k);
        // (1 - t)·a + t·b with four roundings (1 - t, two products, the sum), each of relative
        // size eps / 2, against a + t·(b - a) with three: 4 eps·(|a| + |b|) covers both.
        const double tol = 4 * eps * (std::fabs(a) + std::fabs(b));
        ASSERT_NEAR(P(v, k), a + t * (b - a), tol) << "t " << t << " vertex " << v;
        ASSERT_GE(P(v, k), std::min(a, b) - tol);
        ASSERT_LE(P(v, k), std::max(a, b) + tol);
      }
    }
  }
}

TEST(LinearInterpolator, TimesOutsideZeroOneAreRefused) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  for (const double t :
       {-1e-300, -0.5, std::nextafter(1.0, 2.0), 2.0, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(error_of(lin, t), ErrorCode::InvalidArgument) << t;
  }
}

TEST(LinearInterpolator, MismatchedPositionsAreRefused) {
  MergedMesh m = sample_merged();
  m.PB.conservativeResize(m.PB.rows() - 1, 3);
  try {
    const LinearInterpolator lin(m);
    ADD_FAILURE() << "mismatched ends were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

TEST(LinearInterpolator, OwnsItsEndsAndOutlivesTheMergedMesh) {
  std::unique_ptr<Interpolator> in;
  Eigen::MatrixX3d a, b;
  {
    const MergedMesh m = sample_merged();
    a = m.PA;
    b = m.PB;
    in = std::make_unique<LinearInterpolator>(m);
  }
  EXPECT_EQ(in->positions(0.0), a);
  EXPECT_EQ(in->positions(1.0), b);
  EXPECT_EQ(in->positions(0.5), 0.5 * a + 0.5 * b);
}

TEST(FrameTimes, EvenlySpacedFromZeroToOne) {
  EXPECT_EQ(frame_times(1), std::vector<double>{0.0});
  EXPECT_EQ(frame_times(2), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(frame_times(5), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  const std::vector<double> t = frame_times(1001);
  ASSERT_EQ(t.size(), 1001u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    ASSERT_LT(t[i], t[i + 1]);
    // Each time is i / 1000 correctly rounded, so symmetric pairs sum to 1 within an ulp.
    ASSERT_NEAR(t[i] + t[t.size() - 1 - i], 1.0, std::numeric_limits<double>::epsilon()) << i;
  }
}

TEST(FrameTimes, FewerThanOneFrameIsRefused) {
  for (const int n : {0, -1, std::numeric_limits<int>::min()}) {
    try {
      frame_times(n);
      ADD_FAILURE() << "no error for " << n;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
  }
}

}  // namespace
}  // namespace spheremorph::test
