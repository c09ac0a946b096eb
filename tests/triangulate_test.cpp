// Tests of triangulate_polygon: fans of convex polygons, ear clipping, and refusals.
#include "prepare/triangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "shapes.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {
namespace {

using Tris = std::vector<std::array<std::int32_t, 3>>;
using Points = std::vector<std::array<double, 3>>;

// Triangulates the polygon whose corners are all of `points`, in order.
PolygonFailure run(const Points& points, Tris& out) {
  std::vector<std::int32_t> corners(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) corners[i] = static_cast<std::int32_t>(i);
  PolygonScratch scratch;
  return triangulate_polygon(points, corners.data(), static_cast<std::int32_t>(points.size()), out,
                             scratch);
}

// Twice the signed area of triangle t projected on the xy plane.
double twice_area_xy(const Points& p, const std::array<std::int32_t, 3>& t) {
  const auto& a = p[t[0]];
  const auto& b = p[t[1]];
  const auto& c = p[t[2]];
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

TEST(Triangulate, TriangleIsKept) {
  Tris out;
  ASSERT_EQ(run({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, out), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{0, 1, 2}}));
}

TEST(Triangulate, ConvexQuadIsFannedFromCornerZero) {
  Tris out;
  ASSERT_EQ(run({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, out), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Triangulate, ConvexPentagonInAVerticalPlaneIsFanned) {
  // In the plane x = 3, turning clockwise seen from +x (Newell normal -x).
  const Points p = {{3, 0, 0}, {3, 0, 2}, {3, 1, 3}, {3, 2, 2}, {3, 2, 0}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(Triangulate, CornerIdsComeFromTheCornerList) {
  const Points positions = {{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::int32_t corners[] = {4, 1, 2, 3};
  Tris out = {{7, 7, 7}};  // existing content is kept
  PolygonScratch scratch;
  ASSERT_EQ(triangulate_polygon(positions, corners, 4, out, scratch), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{7, 7, 7}, {4, 1, 2}, {4, 2, 3}}));
}

TEST(Triangulate, LShapeIsEarClipped) {
  // An L: reflex corner at (1, 1), index 3.
  const Points p = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), 4u);
  double total = 0;
  for (const auto& t : out) {
    EXPECT_GT(twice_area_xy(p, t), 0) << t[0] << " " << t[1] << " " << t[2];
    total += twice_area_xy(p, t);
  }
  EXPECT_EQ(total, 6.0);  // twice the L's area of 3
  // Deterministic: the ear at corner 0 has the reflex corner on its side, so the walk clips
  // corner 1, then 2, 3 and 4, always against corner 0.
  EXPECT_EQ(out, (Tris{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}));
}

TEST(Triangulate, ClockwisePolygonKeepsItsOrientation) {
  // The L of the previous test, reversed: seen from +z it turns clockwise.
  const Points p = {{0, 2, 0}, {1, 2, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}, {0, 0, 0}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), 4u);
  double total = 0;
  for (const auto& t : out) {
    EXPECT_LT(twice_area_xy(p, t), 0);
    total += twice_area_xy(p, t);
  }
  EXPECT_EQ(total, -6.0);
}

TEST(Triangulate, CollinearCornerOnASideGivesNoZeroAreaTriangle) {
  // A square with an extra corner in the middle of its bottom side: not strictly convex.
  const Points p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), 3u);
  for (const auto& t : out) EXPECT_FALSE(collinear(p[t[0]], p[t[1]], p[t[2]]));
}

TEST(Triangulate, ManyCollinearCornersOnOneSide) {
  // A triangle whose base carries 6 extra corners: only a fan from the apex is valid.
  Points p;
  for (int i = 0; i <= 7; ++i) p.push_back({static_cast<double>(i), 0, 0});
  p.push_back({3.5, 4, 0});
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), 7u);
  for (const auto& t : out) {
    EXPECT_GT(twice_area_xy(p, t), 0);
    EXPECT_TRUE(t[0] == 8 || t[1] == 8 || t[2] == 8);
  }
}

TEST(Triangulate, AllCornersCollinearHasNoPlane) {
  Tris out;
  EXPECT_EQ(run({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}, out), PolygonFailure::NoPlane);
  EXPECT_TRUE(out.empty());
}

TEST(Triangulate, BowTieCancelsOut) {
  Tris out;
  EXPECT_EQ(run({{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 2, 0}}, out), PolygonFailure::NoPlane);
}

TEST(Triangulate, SelfOverlappingPolygonHasNoEar) {
  // The last side runs back along the first: every split has a zero-area triangle.
  Tris out = {{1, 2, 3}};
  EXPECT_EQ(run({{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {2, 0, 0}}, out),
            PolygonFailure::NoEar);
  EXPECT_EQ(out, (Tris{{1, 2, 3}}));  // left as it was
}

TEST(Triangulate, NonFiniteCornerIsFannedWithoutTests) {
  const double nan = std::nan("");
  Tris out;
  ASSERT_EQ(run({{0, 0, 0}, {nan, 0, 0}, {1, 1, 0}, {0, 1, 0}}, out), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Triangulate, NonPlanarQuadSplitsIntoTwoTriangles) {
  // A saddle quad (spot_quads.obj has many mildly non-planar quads).
  const Points p = {{0, 0, 0}, {1, 0, 0.3}, {1, 1, 0}, {0, 1, 0.3}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  EXPECT_EQ(out, (Tris{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Triangulate, ReflexQuadUsesTheReflexDiagonal) {
  // A dart: corner 2 is reflex, so the fan from corner 0 would fold; the split is at 0-2.
  const Points p = {{0, 0, 0}, {4, 1, 0}, {1, 1, 0}, {1, 4, 0}};
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& t : out) {
    EXPECT_GT(twice_area_xy(p, t), 0);
    EXPECT_TRUE((t[0] == 0 || t[1] == 0 || t[2] == 0) && (t[0] == 2 || t[1] == 2 || t[2] == 2));
  }
}

TEST(Triangulate, LargeStarPolygon) {
  // A 200-corner star: alternate radii 1 and 0.5.
  Points p;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const double r = i % 2 ? 0.5 : 1.0;
    p.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  Tris out;
  ASSERT_EQ(run(p, out), PolygonFailure::None);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(n - 2));
  for (const auto& t : out) EXPECT_GT(twice_area_xy(p, t), 0);
}

// Twice the signed area of the polygon `p` in the xy plane (shoelace).
double twice_polygon_area_xy(const Points& p) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    sum += a[0] * b[1] - a[1] * b[0];
  }
  return sum;
}

// Checks that `out` splits `p` into n - 2 triangles that all face its way and add up to its area.
void expect_triangulation(const Points& p, const Tris& out) {
  ASSERT_EQ(out.size(), p.size() - 2);
  double total = 0;
  std::size_t wrong = 0;
  for (const auto& t : out) {
    const double a = twice_area_xy(p, t);
    wrong += !(a > 0);
    total += a;
  }
  EXPECT_EQ(wrong, 0u);
  const double want = twice_polygon_area_xy(p);
  EXPECT_NEAR(total, want, 1e-9 * std::fabs(want));
}

TEST(Triangulate, TenThousandCornerStarAndComb) {
  // The readers' default cap. Ear clipping that tested every corner against each ear took 0.2 s
  // for the star and 7 s for the comb; bench_prepare times them against a linear pass.
  const int n = 10000;
  const Points star = test::star(n), comb = test::comb(n);
  for (const Points* p : {&star, &comb}) {
    SCOPED_TRACE(p == &star ? "star" : "comb");
    Tris out;
    ASSERT_EQ(run(*p, out), PolygonFailure::None);
    expect_triangulation(*p, out);
  }
}

TEST(Triangulate, RandomStarShapedPolygonsAddUpToTheirArea) {
  std::uint64_t state = 7;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + static_cast<int>(uniform() * 300);
    Points p;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * (i + 0.9 * uniform()) / n;
      const double r = 0.05 + uniform();
      p.push_back({r * std::cos(a), r * std::sin(a), 0});
    }
    SCOPED_TRACE(trial);
    Tris out;
    ASSERT_EQ(run(p, out), PolygonFailure::None);
    expect_triangulation(p, out);
  }
}

TEST(Triangulate, PolygonPinchedAtACornerHasNoEar) {
  // Two pieces that touch at (2, 0), corners 1 and 5: 3 + 4 corners give only 3 triangles of
  // non-zero area, not 5, so no split exists and none is made across the pinch.
  const Points p = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {4, 4, 0}, {2, 1, 0}, {2, 0, 0}, {0, 4, 0}};
  Tris out;
  EXPECT_EQ(run(p, out), PolygonFailure::NoEar);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace spheremorph::detail
