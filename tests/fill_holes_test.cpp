// Tests of the hole-filling programme and of fill_holes on small soups.
#include "prepare/fill_holes.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "helpers.h"
#include "prepare/soup_topology.h"

namespace spheremorph::detail {
namespace {

using Tris = std::vector<std::array<std::int32_t, 3>>;
using Points = std::vector<std::array<double, 3>>;
using test::six_volume;
using test::soup_of;

const auto kAnyDiagonal = [](std::int32_t, std::int32_t) { return true; };

// True when every edge of the soup has exactly two faces that traverse it in opposite ways.
bool closed_and_oriented(const PolygonSoup& s) {
  const SoupEdges edges = build_edges(s);
  for (std::int64_t e = 0; e < edges.edge_count(); ++e) {
    if (edges.edge_size(e) != 2) return false;
    if (s.indices[edges.edge_corner(e, 0)] == s.indices[edges.edge_corner(e, 1)]) return false;
  }
  return true;
}

// An open tube of `n` segments around the z axis, z in [0, 1], both ends open; outward.
PolygonSoup open_tube(int n) {
  Points p;
  std::vector<std::vector<std::int32_t>> faces;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    p.push_back({std::cos(a), std::sin(a), 0});
    p.push_back({std::cos(a), std::sin(a), 1});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces.push_back({2 * i, 2 * j, 2 * j + 1});
    faces.push_back({2 * i, 2 * j + 1, 2 * i + 1});
  }
  return soup_of(p, faces);
}

TEST(TriangulateHole, SquareGivesTwoIncreasingTriangles) {
  Tris out;
  ASSERT_TRUE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, kAnyDiagonal, out));
  ASSERT_EQ(out.size(), 2u);
  for (const auto& t : out) EXPECT_TRUE(t[0] < t[1] && t[1] < t[2]);
}

TEST(TriangulateHole, ForbiddenDiagonalIsAvoided) {
  Tris out;
  const auto no_02 = [](std::int32_t i, std::int32_t j) { return !(i == 0 && j == 2); };
  ASSERT_TRUE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, no_02, out));
  EXPECT_EQ(out, (Tris{{0, 1, 3}, {1, 2, 3}}));
  out.clear();
  const auto no_13 = [](std::int32_t i, std::int32_t j) { return !(i == 1 && j == 3); };
  ASSERT_TRUE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, no_13, out));
  EXPECT_EQ(out, (Tris{{0, 2, 3}, {0, 1, 2}}));
}

TEST(TriangulateHole, NoDiagonalAllowedFails) {
  Tris out;
  const auto none = [](std::int32_t, std::int32_t) { return false; };
  EXPECT_FALSE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, none, out));
  EXPECT_TRUE(out.empty());
}

TEST(TriangulateHole, ZeroAreaTriangleIsAvoided) {
  // Corners 0, 1, 2 are collinear: the only valid split uses corner 3 twice.
  Tris out;
  ASSERT_TRUE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, kAnyDiagonal, out));
  EXPECT_EQ(out, (Tris{{0, 1, 3}, {1, 2, 3}}));
}

TEST(TriangulateHole, TinyButNonZeroAreaIsAllowed) {
  // Corner 1 is 1e-20 off the line 0-2: the exact test accepts the sliver (0, 1, 2), which is
  // the only split left once diagonal 1-3 is forbidden.
  Tris out;
  const auto no_13 = [](std::int32_t i, std::int32_t j) { return !(i == 1 && j == 3); };
  ASSERT_TRUE(triangulate_hole({{0, 0, 0}, {1, 1e-20, 0}, {2, 0, 0}, {1, 1, 0}}, no_13, out));
  EXPECT_EQ(out, (Tris{{0, 2, 3}, {0, 1, 2}}));
  out.clear();
  EXPECT_FALSE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, no_13, out));
}

TEST(TriangulateHole, CollinearTriangleAloneFails) {
  Tris out;
  EXPECT_FALSE(triangulate_hole({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, kAnyDiagonal, out));
}

TEST(TriangulateHole, PrefersTheSmallerAreaOfANonPlanarHole) {
  // Splitting along 0-2 covers area 1.5 + 1 = 2.5; along 1-3, sqrt(5)/2 + sqrt(2) = 2.532.
  const Points p = {{0, 0, 0}, {2, 0, 1}, {2, 1, 0}, {0, 1, 0}};
  Tris out;
  ASSERT_TRUE(triangulate_hole(p, kAnyDiagonal, out));
  EXPECT_EQ(out, (Tris{{0, 2, 3}, {0, 1, 2}}));
}

TEST(TriangulateHole, PlanarTieGoesToTheShorterDiagonal) {
  // A planar kite: every split has the same area; 1-3 (length 2) is shorter than 0-2 (4).
  const Points p = {{0, 0, 0}, {3, -1, 0}, {4, 0, 0}, {3, 1, 0}};
  Tris out;
  ASSERT_TRUE(triangulate_hole(p, kAnyDiagonal, out));
  EXPECT_EQ(out, (Tris{{0, 1, 3}, {1, 2, 3}}));
}

TEST(FillHoles, OctahedronMissingAFace) {
  PolygonSoup s = test::octahedron();
  const std::array<std::int32_t, 3> removed = {s.face_begin(5)[0], s.face_begin(5)[1],
                                               s.face_begin(5)[2]};
  PolygonSoup open = soup_of(
      s.positions, {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {3, 1, 5}, {0, 3, 5}});
  const HoleFillReport r = fill_holes(open);
  EXPECT_EQ(r.loops, 1);
  EXPECT_EQ(r.filled, 1);
  EXPECT_EQ(r.filled_edges, 3);
  EXPECT_EQ(r.triangles, 1);
  EXPECT_EQ(r.centroids, 0);
  EXPECT_EQ(r.failed, 0);
  ASSERT_EQ(open.face_count(), 8);
  EXPECT_TRUE(closed_and_oriented(open));
  // The new face is the removed one, up to rotation, with the same orientation.
  const std::int32_t* f = open.face_begin(7);
  bool same = false;
  for (int k = 0; k < 3; ++k) {
    same = same ||
           (f[k] == removed[0] && f[(k + 1) % 3] == removed[1] && f[(k + 2) % 3] == removed[2]);
  }
  EXPECT_TRUE(same);
  ASSERT_EQ(open.face_original.size(), 8u);
  EXPECT_EQ(open.face_original[6], 6);
  EXPECT_EQ(open.face_original[7], -1);
  EXPECT_EQ(open.vertex_original.size(), 6u);
}

TEST(FillHoles, TubeEndsByTheProgramme) {
  PolygonSoup s = open_tube(12);
  s.face_source.assign(24, 100);
  s.source_kind = SourceKind::Line;
  const HoleFillReport r = fill_holes(s);
  EXPECT_EQ(r.loops, 2);
  EXPECT_EQ(r.filled, 2);
  EXPECT_EQ(r.filled_edges, 24);
  EXPECT_EQ(r.triangles, 20);
  EXPECT_EQ(r.centroids, 0);
  EXPECT_EQ(s.face_count(), 44);
  EXPECT_EQ(s.vertex_count(), 24);
  EXPECT_EQ(s.face_source.size(), 44u);
  EXPECT_EQ(s.face_source[43], -1);
  EXPECT_TRUE(closed_and_oriented(s));
  EXPECT_GT(six_volume(s), 0);
}

TEST(FillHoles, LongLoopsGetACentroidFan) {
  PolygonSoup s = open_tube(12);
  s.vertex_source.assign(24, 7);
  const HoleFillReport r = fill_holes(s, /*max_programme_loop=*/8);
  EXPECT_EQ(r.filled, 2);
  EXPECT_EQ(r.centroids, 2);
  EXPECT_EQ(r.triangles, 24);
  EXPECT_EQ(s.vertex_count(), 26);
  EXPECT_EQ(s.vertex_original[25], -1);
  EXPECT_EQ(s.vertex_source[24], -1);
  EXPECT_EQ(s.positions[24][2], 0.0);  // the centroid of the bottom loop
  EXPECT_EQ(s.positions[25][2], 1.0);
  EXPECT_TRUE(closed_and_oriented(s));
  EXPECT_GT(six_volume(s), 0);
}

TEST(FillHoles, ExistingEdgesAreNeverReused) {
  // A pyramid open at its base 0-1-2-3, whose cheapest split is along 0-2 (see
  // PrefersTheSmallerAreaOfANonPlanarHole), and a separate fin (0, 2, 5) that owns edge 0-2.
  PolygonSoup s = soup_of({{0, 0, 0}, {2, 0, 1}, {2, 1, 0}, {0, 1, 0}, {1, 0.5, 3}, {5, 5, 5}},
                          {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {0, 2, 5}});
  const HoleFillReport r = fill_holes(s);
  EXPECT_EQ(r.loops, 2);
  EXPECT_EQ(r.filled, 1);
  EXPECT_EQ(r.triangles, 2);
  EXPECT_EQ(r.failed, 1);  // the fin is a single face
  const SoupEdges edges = build_edges(s);
  const auto faces_on = [&](std::int32_t a, std::int32_t b) {
    const Id e = edges.find_edge(a, b);
    return e < 0 ? 0 : edges.edge_size(e);
  };
  EXPECT_EQ(faces_on(0, 2), 1);
  EXPECT_EQ(faces_on(1, 3), 2);

  // Control: without the fin the programme takes 0-2.
  PolygonSoup bare = soup_of({{0, 0, 0}, {2, 0, 1}, {2, 1, 0}, {0, 1, 0}, {1, 0.5, 3}},
                             {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  EXPECT_EQ(fill_holes(bare).triangles, 2);
  EXPECT_TRUE(closed_and_oriented(bare));
  const SoupEdges bare_edges = build_edges(bare);
  EXPECT_TRUE(bare_edges.has_edge(0, 2));
  EXPECT_FALSE(bare_edges.has_edge(1, 3));
}

TEST(FillHoles, IsolatedFaceIsLeftOpen) {
  PolygonSoup s = soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const HoleFillReport r = fill_holes(s);
  EXPECT_EQ(r.loops, 1);
  EXPECT_EQ(r.filled, 0);
  EXPECT_EQ(r.failed, 1);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("single face"), std::string::npos) << r.failures[0];
  EXPECT_EQ(s.face_count(), 1);
}

TEST(FillHoles, ClosedMeshIsUnchanged) {
  PolygonSoup s = test::tetrahedron();
  const HoleFillReport r = fill_holes(s);
  EXPECT_EQ(r.loops, 0);
  EXPECT_EQ(r.triangles, 0);
  EXPECT_EQ(s.face_count(), 4);
}

}  // namespace
}  // namespace spheremorph::detail
