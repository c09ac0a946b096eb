// validate(): one tiny handwritten soup per problem kind (exact codes, counts and ids), and every
// mesh of ../shared/meshes compared live with ../shared/tools/meshcheck.py.
#include "spheremorph/prepare/validate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "helpers.h"
#include "shapes.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace {

using spheremorph::ErrorCode;
using spheremorph::Orientation;
using spheremorph::PolygonSoup;
using spheremorph::validate;
using spheremorph::ValidationReport;
using spheremorph::test::octahedron;
using spheremorph::test::soup_of;
using spheremorph::test::tetrahedron;
using Faces = std::vector<std::vector<std::int32_t>>;
using Ids = std::vector<std::int64_t>;
using Edge = std::array<std::int64_t, 2>;

std::vector<ErrorCode> codes(const ValidationReport& r) {
  std::vector<ErrorCode> out;
  for (const auto& d : r.problems) out.push_back(d.code);
  return out;
}

const std::string& message(const ValidationReport& r, ErrorCode code) {
  for (const auto& d : r.problems) {
    if (d.code == code) return d.message;
  }
  static const std::string none = "(no such problem)";
  return none;
}

bool has_warning(const ValidationReport& r, const std::string& text) {
  for (const auto& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

/// A soup with its faces reversed.
PolygonSoup reversed(PolygonSoup s) {
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    std::reverse(s.indices.begin() + s.offsets[f], s.indices.begin() + s.offsets[f + 1]);
  }
  return s;
}

/// Appends `b` to `a`, shifting b's indices.
PolygonSoup disjoint_union(PolygonSoup a, const PolygonSoup& b) {
  const auto shift = static_cast<std::int32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (std::int64_t f = 0; f < b.face_count(); ++f) {
    std::vector<std::int32_t> face(b.face_begin(f), b.face_begin(f) + b.face_size(f));
    for (auto& v : face) v += shift;
    a.add_face(face.data(), static_cast<std::int64_t>(face.size()));
  }
  return a;
}

/// A torus as an n x m grid of quads, each split into two triangles (genus 1).
PolygonSoup torus(int n, int m, double shift = 0) {
  PolygonSoup s;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      s.positions.push_back(
          {shift + (2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const std::int32_t t1[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)};
      const std::int32_t t2[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      s.add_face(t1, 3);
      s.add_face(t2, 3);
    }
  }
  return s;
}

/// A Moebius strip of n quads (split into triangles): vertices 2i on one rail, 2i+1 on the other.
PolygonSoup moebius(int n) {
  PolygonSoup s;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (double w : {0.5, -0.5}) {
      s.positions.push_back({(1 + w * std::cos(u / 2)) * std::cos(u),
                             (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::int32_t t = 2 * i, b = 2 * i + 1;
    // The last quad closes the strip with the rails swapped: the half twist.
    const std::int32_t t1 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    const std::int32_t f1[3] = {t, b, b1}, f2[3] = {t, b1, t1};
    s.add_face(f1, 3);
    s.add_face(f2, 3);
  }
  return s;
}

TEST(Validate, TetrahedronIsUsable) {
  const auto r = validate(tetrahedron());
  EXPECT_TRUE(r.usable()) << (r.problems.empty() ? "" : r.problems[0].message);
  EXPECT_EQ(r.vertices, 4);
  EXPECT_EQ(r.faces, 4);
  EXPECT_EQ(r.edges, 6);
  EXPECT_EQ(r.faces_by_size, (std::map<std::int64_t, std::int64_t>{{3, 4}}));
  EXPECT_EQ(r.euler_characteristic, 2);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.component_faces, Ids{4});
  ASSERT_EQ(r.patches.size(), 1u);
  EXPECT_EQ(r.patches[0].vertices, 4);
  EXPECT_EQ(r.patches[0].edges, 6);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.orientable);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.orientation, Orientation::Outward);
  EXPECT_NEAR(r.signed_volume, 8.0 / 3.0, 1e-14);
  EXPECT_NEAR(r.surface_area, 8 * std::sqrt(3.0), 1e-13);
  EXPECT_EQ(r.bbox_min, (std::array<double, 3>{-1, -1, -1}));
  EXPECT_EQ(r.bbox_max, (std::array<double, 3>{1, 1, 1}));
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Validate, CubeOfQuadsIsUsableWithAWarning) {
  const auto r = validate(spheremorph::test::cube_quads());
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.edges, 12);
  EXPECT_EQ(r.faces_by_size, (std::map<std::int64_t, std::int64_t>{{4, 6}}));
  EXPECT_EQ(r.polygons_without_fan.count, 0);
  EXPECT_DOUBLE_EQ(r.signed_volume, 1.0);
  EXPECT_DOUBLE_EQ(r.surface_area, 6.0);
  EXPECT_TRUE(has_warning(r, "not all triangles (face sizes 4:6)"));
}

TEST(Validate, OctahedronIsUsable) {
  const auto r = validate(octahedron());
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.edges, 12);
  EXPECT_NEAR(r.signed_volume, 4.0 / 3.0, 1e-15);
}

TEST(Validate, InwardOrientationIsAWarningOnly) {
  const auto r = validate(reversed(tetrahedron()));
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.orientation, Orientation::Inward);
  EXPECT_NEAR(r.signed_volume, -8.0 / 3.0, 1e-14);
  EXPECT_TRUE(has_warning(r, "inward"));
}

/// The octahedron without its face 0 = (0, 2, 4).
PolygonSoup open_octahedron() {
  return soup_of(octahedron().positions,
                 {{2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}

TEST(Validate, OneHole) {
  const auto r = validate(open_octahedron());
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::NotClosed});
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_EQ(r.boundary_loop_lengths, Ids{3});
  // First boundary edges in face order, as their faces traverse them.
  EXPECT_EQ(r.boundary_edge_sample, (std::vector<Edge>{{4, 2}, {0, 4}, {2, 0}}));
  EXPECT_EQ(r.euler_characteristic, 1);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.patches[0].boundary_loops, 1);
  EXPECT_EQ(r.orientation, Orientation::Undefined);
  EXPECT_NE(message(r, ErrorCode::NotClosed).find("3 boundary edges in 1 loop"), std::string::npos)
      << message(r, ErrorCode::NotClosed);
  EXPECT_NE(message(r, ErrorCode::NotClosed).find("(4,2) in face 0"), std::string::npos);
}

TEST(Validate, TwoHolesAreTwoLoops) {
  auto s = octahedron();  // drop faces (0, 2, 4) and (3, 1, 5), which share no vertex
  PolygonSoup h =
      soup_of(s.positions, {{2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {0, 3, 5}});
  const auto r = validate(h);
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::NotClosed});
  EXPECT_EQ(r.boundary_edges, 6);
  EXPECT_EQ(r.boundary_loop_lengths, (Ids{3, 3}));
  EXPECT_EQ(*r.genus, 0);  // chi = 6 - 12 + 6 = 0 = 2 - 2g - 2
}

TEST(Validate, NonManifoldEdge) {
  auto s = tetrahedron();
  s.positions.push_back({2, 2, 0});
  const std::int32_t fin[3] = {0, 1, 4};  // a third face on edge (0, 1)
  s.add_face(fin, 3);
  const auto r = validate(s);
  EXPECT_EQ(codes(r), (std::vector<ErrorCode>{ErrorCode::NotClosed, ErrorCode::NonManifoldEdge}));
  EXPECT_EQ(r.nonmanifold_edges, 1);
  EXPECT_EQ(r.nonmanifold_edge_sample, (std::vector<Edge>{{0, 1}}));
  EXPECT_EQ(r.boundary_edges, 2);
  EXPECT_EQ(r.nonmanifold_vertices.count, 0);
  EXPECT_FALSE(r.genus.has_value());
  // Every face on the edge, not only the first (robustness.md (b) 21).
  EXPECT_NE(message(r, ErrorCode::NonManifoldEdge).find("(0,1) on 3 faces: 0, 1, 4"),
            std::string::npos)
      << message(r, ErrorCode::NonManifoldEdge);
}

TEST(Validate, NonManifoldEdgeNamesEveryFaceWithItsLine) {
  // Edge (0,1) of a tetrahedron with 9 fins (11 faces: the first 8 named, then the count) and
  // edge (2,3) with one (3 faces); faces named by original id and line, edges apart by "; ".
  auto s = tetrahedron();
  for (int i = 0; i < 9; ++i) {
    s.positions.push_back({2.0 + i, 2, 0});
    const std::int32_t fin[3] = {0, 1, static_cast<std::int32_t>(4 + i)};
    s.add_face(fin, 3);
  }
  s.positions.push_back({-2, -2, 3});
  const std::int32_t fin[3] = {2, 3, 13};
  s.add_face(fin, 3);
  s.source_kind = spheremorph::SourceKind::Line;
  s.vertex_source.resize(s.positions.size());
  for (std::size_t v = 0; v < s.positions.size(); ++v) s.vertex_source[v] = 1 + v;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    s.face_original.push_back(100 + f);
    s.face_source.push_back(21 + f);
  }
  const auto r = validate(s);
  EXPECT_EQ(r.nonmanifold_edges, 2);
  EXPECT_EQ(r.nonmanifold_edge_sample, (std::vector<Edge>{{0, 1}, {2, 3}}));
  EXPECT_NE(message(r, ErrorCode::NonManifoldEdge)
                .find("2 edges have more than two faces: (0,1) on 11 faces: 100 (line 21), "
                      "101 (line 22), 104 (line 25), 105 (line 26), 106 (line 27), 107 (line 28), "
                      "108 (line 29), 109 (line 30), ... (11 in all); (2,3) on 3 faces: "
                      "102 (line 23), 103 (line 24), 113 (line 34)"),
            std::string::npos)
      << message(r, ErrorCode::NonManifoldEdge);
}

TEST(Validate, PinchedVertexOfTwoTetrahedra) {
  // Two tetrahedra sharing vertex 3 (one component, two edge-connected patches).
  auto s = soup_of(
      {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {-3, -3, 3}, {-1, -3, 1}, {-3, -1, 1}},
      {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {3, 5, 4}, {3, 4, 6}, {3, 6, 5}, {4, 5, 6}});
  const auto r = validate(s);
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::NonManifoldVertex});
  EXPECT_EQ(r.nonmanifold_vertices.count, 1);
  EXPECT_EQ(r.nonmanifold_vertices.first, Ids{3});
  EXPECT_EQ(r.components, 1);
  ASSERT_EQ(r.patches.size(), 2u);
  EXPECT_EQ(*r.patches[0].genus, 0);
  EXPECT_EQ(*r.patches[1].genus, 0);
  EXPECT_FALSE(r.genus.has_value());  // several patches
  EXPECT_EQ(r.euler_characteristic, 3);
  EXPECT_TRUE(r.closed());
}

TEST(Validate, PinchedVertexNamesOriginalIdsAndLines) {
  auto s = soup_of(
      {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {-3, -3, 3}, {-1, -3, 1}, {-3, -1, 1}},
      {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {3, 5, 4}, {3, 4, 6}, {3, 6, 5}, {4, 5, 6}});
  s.vertex_original = {100, 101, 102, 103, 104, 105, 106};
  s.source_kind = spheremorph::SourceKind::Line;
  s.vertex_source = {1, 2, 3, 4, 5, 6, 7};
  const auto r = validate(s);
  EXPECT_EQ(r.nonmanifold_vertices.first, Ids{103});
  EXPECT_NE(message(r, ErrorCode::NonManifoldVertex).find("103 (line 4)"), std::string::npos)
      << message(r, ErrorCode::NonManifoldVertex);
}

TEST(Validate, TwoComponents) {
  auto s = disjoint_union(tetrahedron(), octahedron());
  const auto r = validate(s);
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::Components});
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.component_faces, (Ids{8, 4}));  // largest first
  EXPECT_EQ(r.patches.size(), 2u);
  EXPECT_EQ(r.patches[0].faces, 8);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_NE(message(r, ErrorCode::Components).find("faces per component: 8, 4"), std::string::npos)
      << message(r, ErrorCode::Components);
}

TEST(Validate, TorusHasGenusOne) {
  const auto r = validate(torus(4, 5));
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::Genus});
  EXPECT_EQ(r.euler_characteristic, 0);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 1);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.orientation, Orientation::Outward);
  EXPECT_NE(message(r, ErrorCode::Genus).find("genus 1"), std::string::npos);
}

TEST(Validate, SeveralPatchesReportTheirGenera) {
  const auto r = validate(disjoint_union(torus(4, 5), torus(3, 4, 10)));
  EXPECT_EQ(codes(r), (std::vector<ErrorCode>{ErrorCode::Components, ErrorCode::Genus}));
  EXPECT_EQ(r.patches.size(), 2u);
  EXPECT_NE(message(r, ErrorCode::Genus).find("(largest first): 1, 1"), std::string::npos)
      << message(r, ErrorCode::Genus);
}

TEST(Validate, MoebiusStripIsNonOrientable) {
  const auto r = validate(moebius(8));
  EXPECT_EQ(codes(r), (std::vector<ErrorCode>{ErrorCode::NotClosed, ErrorCode::NonOrientable}));
  EXPECT_FALSE(r.orientable);
  EXPECT_EQ(r.boundary_edges, 16);
  EXPECT_EQ(r.boundary_loop_lengths, Ids{16});  // one boundary curve, twice around
  ASSERT_EQ(r.patches.size(), 1u);
  EXPECT_FALSE(r.patches[0].orientable);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_GT(r.misoriented_edges, 0);
}

TEST(Validate, OneFlippedFaceIsInconsistent) {
  auto s = soup_of(tetrahedron().positions, {{0, 2, 1}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
  const auto r = validate(s);
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::InconsistentOrientation});
  EXPECT_TRUE(r.orientable);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.misoriented_edges, 3);
  EXPECT_EQ(r.misoriented_edge_sample, (std::vector<Edge>{{0, 2}, {2, 1}, {1, 0}}));
  EXPECT_EQ(r.orientation, Orientation::Undefined);
}

TEST(Validate, DuplicateFace) {
  auto s = tetrahedron();
  const std::int32_t again[3] = {1, 2, 0};  // face 0 rotated
  s.add_face(again, 3);
  const auto r = validate(s);
  EXPECT_EQ(codes(r),
            (std::vector<ErrorCode>{ErrorCode::DuplicateFace, ErrorCode::NonManifoldEdge}));
  EXPECT_EQ(r.duplicate_faces.count, 1);
  EXPECT_EQ(r.duplicate_faces.first, Ids{4});
  EXPECT_EQ(r.nonmanifold_edges, 3);
  EXPECT_NE(message(r, ErrorCode::DuplicateFace).find("4 repeats 0"), std::string::npos)
      << message(r, ErrorCode::DuplicateFace);
  EXPECT_NE(message(r, ErrorCode::DuplicateFace).find("--remove-duplicate-faces"),
            std::string::npos)
      << message(r, ErrorCode::DuplicateFace);
}

TEST(Validate, BackToBackFaceIsADuplicate) {
  auto s = tetrahedron();
  const std::int32_t back[3] = {0, 2, 1};
  s.add_face(back, 3);
  const auto r = validate(s);
  EXPECT_EQ(r.duplicate_faces.first, Ids{4});
  EXPECT_EQ(r.nonmanifold_edges, 3);
}

/// The octahedron with vertex 6 on edge (0, 2), that edge's lower face split at it, and a sliver
/// (0, 6, 2) closing the gap: closed and manifold, with one exactly zero-area face (id 9).
PolygonSoup octahedron_with_sliver(const std::array<double, 3>& m) {
  auto s = octahedron();
  for (auto& p : s.positions) {
    for (auto& x : p) x *= 0.1;  // awkward coordinates
  }
  s.positions.push_back(m);
  return soup_of(s.positions, {{0, 2, 4},
                               {2, 1, 4},
                               {1, 3, 4},
                               {3, 0, 4},
                               {1, 2, 5},
                               {3, 1, 5},
                               {0, 3, 5},
                               {2, 6, 5},
                               {6, 0, 5},
                               {0, 6, 2}});
}

TEST(Validate, ZeroAreaFaceWithDistinctIndices) {
  // The midpoint of 0.1 (1,0,0) and 0.1 (0,1,0): halving is exact, so it is exactly collinear.
  const auto r = validate(octahedron_with_sliver({0.05, 0.05, 0}));
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::ZeroArea});
  EXPECT_EQ(r.zero_area_faces.count, 1);
  EXPECT_EQ(r.zero_area_faces.first, Ids{9});
  EXPECT_EQ(r.faces_repeating_index.count, 0);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_NEAR(r.signed_volume, 4.0 / 3.0 * 1e-3, 1e-17);
}

TEST(Validate, NearlyZeroAreaFaceIsNotZero) {
  // One ulp off the segment: tiny but not zero, so the exact test says no.
  const auto r = validate(octahedron_with_sliver({0.05, std::nextafter(0.05, 1.0), 0}));
  EXPECT_EQ(r.zero_area_faces.count, 0);
  EXPECT_TRUE(r.usable()) << (r.problems.empty() ? "" : r.problems[0].message);
  EXPECT_TRUE(has_warning(r, "1 near-zero-area face"));
}

TEST(Validate, NeedlesAndCapsAreWarnings) {
  // robustness.md G4: a corner angle below 1e-6 rad on a face of non-zero area. The sliver's
  // apex 5e-9 off the segment on both axes (7.07e-9 across it) gives angles of 1e-7 at corners 0
  // and 2: a cap, usable, named.
  const double off = 5e-9;
  const auto cap = validate(octahedron_with_sliver({0.05 + off, 0.05 + off, 0}));
  EXPECT_TRUE(cap.usable()) << (cap.problems.empty() ? "" : cap.problems[0].message);
  EXPECT_TRUE(has_warning(cap, "1 needle or cap face (an angle below 1e-6 rad): 9"));
  EXPECT_FALSE(has_warning(cap, "near-zero-area"));  // its area, 5e-10, is not tiny
  // 100 times further off (1e-5 rad): no warning; nor on a normal mesh.
  const auto wide = validate(octahedron_with_sliver({0.05 + 100 * off, 0.05 + 100 * off, 0}));
  EXPECT_FALSE(has_warning(wide, "needle")) << wide.warnings.size();
  EXPECT_FALSE(has_warning(validate(octahedron()), "needle"));
  EXPECT_FALSE(has_warning(validate(torus(100, 150)), "needle"));
  // Needles: the octahedron stretched 1e7 times along z has apex angles of 1.4e-7 on all 8 faces.
  auto tall = octahedron();
  for (auto& p : tall.positions) p[2] *= 1e7;
  const auto needles = validate(tall);
  EXPECT_TRUE(needles.usable()) << (needles.problems.empty() ? "" : needles.problems[0].message);
  EXPECT_TRUE(has_warning(needles, "8 needle or cap faces (an angle below 1e-6 rad): 0, 1, 2, 3"));
  // At 1e5 times, 1.4e-5 rad: none.
  for (auto& p : tall.positions) p[2] *= 1e-2;
  EXPECT_FALSE(has_warning(validate(tall), "needle"));
  // Edges of 1e-160 beside a face of size 1, whose squares underflow: angles of 1e-7 and 1e-3
  // (only the first a needle).
  for (const double y : {1e-167, 1e-163}) {
    const auto tiny = validate(
        soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1e-160, 0, 1}, {1e-160, y, 1}},
                {{0, 1, 2}, {3, 4, 5}}));
    EXPECT_EQ(has_warning(tiny, "1 needle or cap face (an angle below 1e-6 rad): 1"), y == 1e-167)
        << y;
  }
  // An exactly zero-area face is ZERO_AREA, not a needle as well.
  const auto zero = validate(octahedron_with_sliver({0.05, 0.05, 0}));
  EXPECT_EQ(codes(zero), std::vector<ErrorCode>{ErrorCode::ZeroArea});
  EXPECT_FALSE(has_warning(zero, "needle"));
}

TEST(Validate, NearDuplicateVerticesAreWarnings) {
  // robustness.md G6: distinct positions closer than 1e-12 diagonal (3.46e-12 here). Face 0 of
  // the tetrahedron uses vertex 4, a copy of vertex 0 moved by `d`: a crack, and at 1e-14 a
  // near-duplicate pair, both named.
  auto with_copy = [](double d) {
    auto t = tetrahedron();
    auto P = t.positions;
    P.push_back({P[0][0] + d, P[0][1], P[0][2]});
    return soup_of(P, {{4, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
  };
  const auto near = validate(with_copy(1e-14));
  EXPECT_TRUE(has_warning(near,
                          "2 vertices lie within 1e-12 diagonal of another (not welded; --weld "
                          "EPS merges them): 0, 4"));
  EXPECT_EQ(codes(near), std::vector<ErrorCode>{ErrorCode::NotClosed});  // warnings only
  EXPECT_FALSE(has_warning(validate(with_copy(1e-6)), "within 1e-12 diagonal"));
  // Exact duplicates keep their own warning, and only that.
  const auto exact = validate(with_copy(0));
  EXPECT_TRUE(has_warning(exact, "1 vertex shares the position of an earlier vertex: 4"));
  EXPECT_FALSE(has_warning(exact, "within 1e-12 diagonal"));
  EXPECT_FALSE(has_warning(validate(tetrahedron()), "within 1e-12 diagonal"));
  // An exact copy of a near-duplicate is one too (and an exact duplicate).
  auto twice = with_copy(1e-14);
  twice.positions.push_back(twice.positions[4]);
  const std::int32_t again[3] = {5, 3, 2};
  twice.add_face(again, 3);
  const auto both = validate(twice);
  EXPECT_TRUE(has_warning(both, "3 vertices lie within 1e-12 diagonal of another"))
      << codes(both).size();
  EXPECT_TRUE(has_warning(both, "them): 0, 4, 5"));
  EXPECT_TRUE(has_warning(both, "1 vertex shares the position of an earlier vertex: 5"));
}

TEST(Validate, ManyCopiesOfOnePointAreCheckedForNearDuplicates) {
  // A fan of 100000 triangles whose centre is a separate vertex in each, all at one position:
  // the near-duplicate pass meets that position once, not each copy every other (1e10 tests;
  // bench_prepare times it against a plain sphere).
  const int n = 100000;
  const auto r = validate(spheremorph::test::apex_copies(n));
  EXPECT_EQ(r.duplicate_positions.count, n - 1);
  EXPECT_FALSE(has_warning(r, "within 1e-12 diagonal"));
}

TEST(Validate, NearDuplicatesAreFoundAcrossGridCells) {
  // 300 pairs at random places and in random directions, half at 0.5 and half at 2 times the
  // distance (1e-12 diagonal, the diagonal fixed at sqrt(3) by a face on the unit cube's
  // corners): the close pairs are found wherever they fall in the grid, the others never.
  std::uint64_t state = 7;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  };
  const double near = 1e-12 * std::sqrt(3.0);
  std::vector<std::array<double, 3>> P{{0, 0, 0}, {1, 1, 1}, {1, 0, 0}};
  Faces faces{{0, 1, 2}};
  Ids close;
  for (int i = 0; i < 300; ++i) {
    const std::array<double, 3> a{0.1 + 0.8 * uniform(), 0.1 + 0.8 * uniform(),
                                  0.1 + 0.8 * uniform()};
    std::array<double, 3> u{uniform() - 0.5, uniform() - 0.5, uniform() - 0.5};
    const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double d = (i % 2 ? 2.0 : 0.5) * near;
    const auto at = static_cast<std::int32_t>(P.size());
    P.push_back(a);
    P.push_back({a[0] + d * u[0] / len, a[1] + d * u[1] / len, a[2] + d * u[2] / len});
    P.push_back({a[0] + 0.01, a[1], a[2] + 0.01});
    faces.push_back({at, at + 1, at + 2});
    if (i % 2 == 0) {
      close.push_back(at);
      close.push_back(at + 1);
    }
  }
  const auto r = validate(soup_of(P, faces));
  const std::string want = "300 vertices lie within 1e-12 diagonal of another";
  EXPECT_TRUE(has_warning(r, want)) << (r.warnings.empty() ? "" : r.warnings.back());
  std::string first;
  for (std::size_t k = 0; k < 20; ++k) first += (k ? ", " : "") + std::to_string(close[k]);
  EXPECT_TRUE(has_warning(r, "them): " + first + ", ... (300 in all)")) << first;
}

TEST(Validate, FewerThanFourVertices) {
  // Two triangles back to back on 3 vertices: closed and oriented, but flat and too small.
  const auto r = validate(soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 1}}));
  EXPECT_EQ(codes(r), (std::vector<ErrorCode>{ErrorCode::TooFew, ErrorCode::DuplicateFace,
                                              ErrorCode::ZeroVolume}));
  EXPECT_NE(message(r, ErrorCode::TooFew).find("3 referenced vertices and 2 faces"),
            std::string::npos);
}

TEST(Validate, FewerThanFourFaces) {
  // A tetrahedron missing a face: 4 vertices but 3 faces (robustness.md (b) 30, the faces alone).
  auto t = tetrahedron();
  const auto r = validate(soup_of(t.positions, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}}));
  EXPECT_EQ(codes(r), (std::vector<ErrorCode>{ErrorCode::TooFew, ErrorCode::NotClosed}));
  EXPECT_NE(message(r, ErrorCode::TooFew).find("4 referenced vertices and 3 faces"),
            std::string::npos)
      << message(r, ErrorCode::TooFew);
}

TEST(Validate, EmptySoupIsTooFewOnly) {
  const auto r = validate(PolygonSoup{});
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::TooFew});
  EXPECT_EQ(r.components, 0);
  EXPECT_TRUE(r.patches.empty());
  EXPECT_FALSE(r.genus.has_value());
}

/// A square sheet, both sides: the top split along (0,2), the bottom along (1,3), so no face
/// repeats another. Closed, manifold, oriented, genus 0 — and flat.
PolygonSoup flat_sheet() {
  return soup_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                 {{0, 1, 2}, {0, 2, 3}, {1, 0, 3}, {1, 3, 2}});
}

TEST(Validate, FlatSheetHasZeroVolume) {
  const auto r = validate(flat_sheet());
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::ZeroVolume});
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.signed_volume, 0.0);
  EXPECT_EQ(r.orientation, Orientation::Undefined);
}

TEST(Validate, ZeroVolumeSaysWhyAndWhatToTry) {
  const std::string m = message(validate(flat_sheet()), ErrorCode::ZeroVolume);
  for (const char* what : {"folded or two-sided sheet", "solidify", "--remove-duplicate-faces"}) {
    EXPECT_NE(m.find(what), std::string::npos) << what << ": " << m;
  }
}

TEST(Validate, ZeroVolumeMessageFormatsNumbersWithoutTheLocale) {
  // Six significant digits, shortest form (std::to_string gave "0.000000" and "2.000000").
  const auto r = validate(flat_sheet());
  EXPECT_NE(message(r, ErrorCode::ZeroVolume).find("(signed volume 0, area 2)"), std::string::npos)
      << message(r, ErrorCode::ZeroVolume);
  auto s = flat_sheet();
  for (auto& p : s.positions) p = {p[0] * 1e-4, p[1] * 1e-4, p[2]};
  EXPECT_NE(message(validate(s), ErrorCode::ZeroVolume).find("area 2e-08)"), std::string::npos)
      << message(validate(s), ErrorCode::ZeroVolume);
}

TEST(Validate, TiltedAndShiftedFlatSheetHasZeroVolumeToo) {
  // Tilted and moved far away: the rounded coordinates are no longer exactly coplanar, so the
  // volume is zero only within the bound.
  for (double offset : {0.0, 1e4, 1e7}) {
    SCOPED_TRACE(offset);
    auto s = flat_sheet();
    const double c = std::cos(0.7), sn = std::sin(0.7);
    for (auto& p : s.positions) {
      p = {offset + c * p[0], -0.3 * offset + c * p[1], 0.7 * offset + sn * p[0] + 0.3 * p[1]};
    }
    const auto r = validate(s);
    EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::ZeroVolume});
    EXPECT_LT(std::fabs(r.signed_volume), 1e-9);
  }
  // A genuinely thin closed box of thickness 1e-6 is not flat.
  auto box = spheremorph::test::cube_quads();
  for (auto& p : box.positions) p[2] *= 1e-6;
  EXPECT_TRUE(validate(box).usable());
}

TEST(Validate, NaNCoordinateIsNonFinite) {
  auto s = tetrahedron();
  s.positions[2][0] = std::numeric_limits<double>::quiet_NaN();
  s.source_kind = spheremorph::SourceKind::Line;
  s.vertex_source = {10, 11, 12, 13};
  const auto r = validate(s);
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::NonFinite});
  EXPECT_EQ(r.nonfinite_vertices.count, 1);
  EXPECT_EQ(r.nonfinite_vertices.first, Ids{2});
  EXPECT_EQ(r.zero_area_faces.count, 0);
  EXPECT_TRUE(std::isnan(r.signed_volume));
  EXPECT_EQ(r.orientation, Orientation::Undefined);
  EXPECT_NE(message(r, ErrorCode::NonFinite).find("2 (line 12)"), std::string::npos)
      << message(r, ErrorCode::NonFinite);
}

TEST(Validate, InfiniteCoordinateIsNonFinite) {
  auto s = octahedron();
  s.positions[5][2] = -std::numeric_limits<double>::infinity();
  const auto r = validate(s);
  EXPECT_EQ(codes(r)[0], ErrorCode::NonFinite);
  EXPECT_EQ(r.nonfinite_vertices.first, Ids{5});
}

TEST(Validate, RepeatedIndexAndShortFaces) {
  auto s = octahedron();
  const std::int32_t rep[3] = {0, 1, 1}, two[2] = {2, 3}, one[1] = {4};
  s.add_face(rep, 3);
  s.add_face(two, 2);
  s.add_face(one, 1);
  const auto r = validate(s);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.problems[0].code, ErrorCode::FewIndices);
  EXPECT_EQ(r.faces_repeating_index.count, 1);
  EXPECT_EQ(r.faces_repeating_index.first, Ids{8});
  EXPECT_EQ(r.faces_fewer_than_3.count, 2);
  EXPECT_EQ(r.faces_fewer_than_3.first, (Ids{9, 10}));
  EXPECT_EQ(r.zero_area_faces.count, 0);  // a repeated index is not counted as zero area
  EXPECT_EQ(r.faces_by_size, (std::map<std::int64_t, std::int64_t>{{1, 1}, {2, 1}, {3, 9}}));
  EXPECT_NE(message(r, ErrorCode::FewIndices).find("3 faces have"), std::string::npos)
      << message(r, ErrorCode::FewIndices);
}

TEST(Validate, PolygonWithoutValidFan) {
  // Cube face 0 as a bow tie (corners 0, 2, 3, 1 of the square): no fan faces its way.
  auto s = spheremorph::test::cube_quads();
  const std::int32_t bow[4] = {0, 2, 3, 1};
  std::copy(bow, bow + 4, s.indices.begin());
  const auto r = validate(s);
  EXPECT_EQ(r.polygons_without_fan.count, 1);
  EXPECT_EQ(r.polygons_without_fan.first, Ids{0});
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.problems[0].code, ErrorCode::BadPolygon);
  // A non-convex dart is fine: a fan from its reflex corner works.
  auto dart = soup_of({{0, 0, 0}, {2, 1, 0}, {0, 2, 0}, {0.5, 1, 0}, {0.5, 1, 1}},
                      {{0, 1, 2, 3}, {0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}});
  const auto rd = validate(dart);
  EXPECT_EQ(rd.polygons_without_fan.count, 0);
}

TEST(Validate, DuplicatePositionsAndUnreferencedVerticesAreWarnings) {
  // The tetrahedron with its faces on separate copies of vertex 0 (faces 0 and 1 use vertex 4),
  // plus 25 unreferenced vertices.
  auto s = soup_of({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, 1, 1}},
                   {{4, 1, 2}, {4, 3, 1}, {0, 2, 3}, {1, 3, 2}});
  for (int i = 0; i < 25; ++i) s.positions.push_back({0.5 * i, 0, 0});
  s.positions.push_back({-0.0, 0, 0});
  const auto r = validate(s);
  EXPECT_EQ(r.duplicate_positions.count, 1);
  EXPECT_EQ(r.duplicate_positions.first, Ids{4});
  EXPECT_EQ(r.unreferenced_vertices.count, 26);
  EXPECT_EQ(r.unreferenced_vertices.first.size(), 20u);
  EXPECT_EQ(r.unreferenced_vertices.first.front(), 5);
  EXPECT_TRUE(has_warning(r, "1 vertex shares the position of an earlier vertex: 4"));
  EXPECT_TRUE(has_warning(r, "26 unreferenced vertices"));
  // Split along vertex 0/4, the surface is open; that is a problem, the duplicates are not.
  EXPECT_EQ(codes(r), std::vector<ErrorCode>{ErrorCode::NotClosed});
  // -0 equals 0 and NaN equals nothing, as with == on doubles.
  auto z = soup_of({{0, 0, 0}, {-0.0, 0, -0.0}, {1, 0, 0}, {0, 1, 0}}, {{0, 2, 3}, {1, 3, 2}});
  EXPECT_EQ(validate(z).duplicate_positions.first, Ids{1});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto n = soup_of({{nan, 0, 0}, {nan, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 2, 3}, {1, 3, 2}});
  EXPECT_EQ(validate(n).duplicate_positions.count, 0);
}

TEST(Validate, ProblemsComeInTheFixedOrder) {
  // Infinity, a repeated index (whose face also pinches vertices 20 and 21), two components, a
  // hole, genus 1: codes in validate.h's order.
  auto s = disjoint_union(torus(4, 5), open_octahedron());
  s.positions[0][1] = std::numeric_limits<double>::infinity();
  const std::int32_t rep[3] = {20, 21, 20};
  s.add_face(rep, 3);
  const auto r = validate(s);
  const std::vector<ErrorCode> want{ErrorCode::NonFinite,         ErrorCode::FewIndices,
                                    ErrorCode::Components,        ErrorCode::NotClosed,
                                    ErrorCode::NonManifoldVertex, ErrorCode::Genus};
  EXPECT_EQ(codes(r), want);
}

TEST(Validate, RejectsABrokenSoupStructure) {
  auto s = tetrahedron();
  s.indices[5] = 9;  // out of range
  try {
    validate(s);
    FAIL() << "no exception";
  } catch (const spheremorph::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(e.message().find("corner 5"), std::string::npos) << e.message();
  }
  auto t = tetrahedron();
  t.offsets.back() = 99;
  EXPECT_THROW(validate(t), spheremorph::Error);
}

TEST(Validate, LargeGridTorusCounts) {
  // Enough faces for the radix sorts and bucket sorts to take their large-input paths.
  const auto r = validate(torus(100, 150));
  EXPECT_EQ(r.faces, 30000);
  EXPECT_EQ(r.edges, 45000);
  EXPECT_EQ(r.duplicate_faces.count, 0);
  EXPECT_EQ(r.duplicate_positions.count, 0);
  EXPECT_EQ(*r.genus, 1);
  // Every face twice: 30000 duplicates, each naming the face it repeats.
  auto twice = torus(100, 150);
  const PolygonSoup once = twice;
  for (std::int64_t f = 0; f < once.face_count(); ++f) twice.add_face(once.face_begin(f), 3);
  const auto r2 = validate(twice);
  EXPECT_EQ(r2.duplicate_faces.count, 30000);
  EXPECT_EQ(r2.duplicate_faces.first.front(), 30000);
  EXPECT_EQ(r2.nonmanifold_edges, 45000);  // each edge now has 4 faces
}

TEST(Validate, HighDegreeVerticesInABipyramid) {
  // Two apexes (vertices 0 and 1) with 100 faces each: their half-edge buckets are large.
  const int n = 100;
  PolygonSoup s;
  s.positions = {{0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < n; ++i) {
    s.positions.push_back({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0});
  }
  for (int i = 0; i < n; ++i) {
    const std::int32_t a = 2 + i, b = 2 + (i + 1) % n;
    const std::int32_t top[3] = {0, a, b}, bottom[3] = {1, b, a};
    s.add_face(top, 3);
    s.add_face(bottom, 3);
  }
  const auto r = validate(s);
  EXPECT_TRUE(r.usable()) << (r.problems.empty() ? "" : r.problems[0].message);
  EXPECT_EQ(r.edges, 3 * n);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.orientation, Orientation::Outward);
}

// ---------------------------------------------------------------------------------------------
// Every mesh of ../shared/meshes against meshcheck.py, run live.

std::string run_capture(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, p)) > 0) out.append(buffer, n);
  ::pclose(p);
  return out;
}

/// meshcheck's genus value as a sortable list of optional integers (a half-integer or None is
/// "undefined", as in PatchInfo).
std::vector<std::optional<std::int64_t>> genera(const nlohmann::json& g) {
  std::vector<std::optional<std::int64_t>> out;
  auto one = [](const nlohmann::json& x) -> std::optional<std::int64_t> {
    if (x.is_number_integer()) return x.get<std::int64_t>();
    return std::nullopt;
  };
  if (g.is_array()) {
    for (const auto& x : g) out.push_back(one(x));
  } else {
    out.push_back(one(g));
  }
  std::sort(out.begin(), out.end());
  return out;
}

using spheremorph::test::one_polygon;
using spheremorph::test::Points;

/// meshcheck's fan test literally: every corner, every triangle of its fan, in order, against the
/// unit Newell normal; true when one fan faces the normal's way throughout (or it is convex).
bool fan_by_every_corner(const Points& P) {
  const std::int64_t n = static_cast<std::int64_t>(P.size());
  auto at = [&](std::int64_t i) -> const std::array<double, 3>& { return P[((i % n) + n) % n]; };
  auto sub = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  };
  auto turn = [](const std::array<double, 3>& a, const std::array<double, 3>& b,
                 const std::array<double, 3>& m) {  // dot(cross(a, b), m)
    return (a[1] * b[2] - a[2] * b[1]) * m[0] + (a[2] * b[0] - a[0] * b[2]) * m[1] +
           (a[0] * b[1] - a[1] * b[0]) * m[2];
  };
  double nx = 0, ny = 0, nz = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const auto &a = at(i), &b = at(i + 1);
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double ln = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (ln == 0) return false;
  const std::array<double, 3> m{nx / ln, ny / ln, nz / ln};
  bool convex = true;
  for (std::int64_t i = 0; i < n && convex; ++i) {
    convex = turn(sub(at(i), at(i - 1)), sub(at(i + 1), at(i)), m) > 0.0;
  }
  if (convex) return true;
  for (std::int64_t s = 0; s < n; ++s) {
    bool good = true;
    for (std::int64_t k = 1; k < n - 1 && good; ++k) {
      good = turn(sub(at(s + k), at(s)), sub(at(s + k + 1), at(s)), m) > 0.0;
    }
    if (good) return true;
  }
  return false;
}

TEST(Validate, FanTestAgreesWithTryingEveryCorner) {
  // Random star-shaped polygons (random radii at increasing angles, slightly off their plane):
  // about half have a fan. Batches of 20 so that every id of the sample can be compared.
  std::uint64_t state = 99;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  };
  std::int64_t with_fan = 0, without = 0;
  for (int batch = 0; batch < 15; ++batch) {
    PolygonSoup s;
    Ids expected;
    for (int f = 0; f < 20; ++f) {
      const int n = 4 + static_cast<int>(uniform() * 40);
      std::vector<std::int32_t> corners;
      Points local;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * (i + 0.8 * uniform()) / n;
        const double r = 0.2 + uniform();
        local.push_back({r * std::cos(a), r * std::sin(a), 0.01 * uniform()});
        corners.push_back(static_cast<std::int32_t>(s.positions.size()));
        s.positions.push_back(local.back());
      }
      s.add_face(corners.data(), n);
      if (fan_by_every_corner(local)) {
        ++with_fan;
      } else {
        ++without;
        expected.push_back(f);
      }
    }
    const auto r = validate(s);
    EXPECT_EQ(r.polygons_without_fan.count, static_cast<std::int64_t>(expected.size()));
    EXPECT_EQ(r.polygons_without_fan.first, expected);
  }
  EXPECT_GT(with_fan, 30);
  EXPECT_GT(without, 30);
}

TEST(Validate, FanTestOfLongPolygons) {
  // 10000 corners (the readers' default cap). A circle with a narrow slit: only the slit's
  // corners see every side, so trying the corners in order scans ~n/2 sides for each of ~n
  // corners (0.4 s; 7 s at 50000); a star and a comb have no fan at all. bench_prepare times
  // them against a convex polygon.
  const int n = 10000;
  const Points slit = spheremorph::test::slit_circle(n), star = spheremorph::test::star(n),
               comb = spheremorph::test::comb(n);
  for (const auto& [points, fan] :
       {std::pair<const Points*, bool>{&slit, true}, {&star, false}, {&comb, false}}) {
    const PolygonSoup s = one_polygon(*points);
    const auto r = validate(s);
    EXPECT_EQ(r.polygons_without_fan.count, fan ? 0 : 1) << points->size();
  }
}

TEST(ValidateSharedMeshes, AgreeWithMeshcheck) {
  const std::string python = "/usr/bin/python3";
  const std::string meshcheck = spheremorph::test::shared_dir() + "/tools/meshcheck.py";
  ASSERT_EQ(::access(python.c_str(), X_OK), 0) << python << " is needed to run " << meshcheck;
  ASSERT_EQ(::access(meshcheck.c_str(), R_OK), 0) << meshcheck << " is missing";
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(spheremorph::test::shared_dir() + "/meshes")) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 30u);
  std::string command = python + " " + meshcheck + " --json";
  for (const auto& f : files) command += " '" + f + "'";
  std::map<std::string, nlohmann::json> reference;
  std::string output = run_capture(command + " 2>/dev/null");
  for (std::size_t start = 0; start < output.size();) {
    std::size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    if (end > start) {
      const auto j = nlohmann::json::parse(output.substr(start, end - start));
      reference[j.at("file").get<std::string>()] = j;
    }
    start = end + 1;
  }
  ASSERT_EQ(reference.size(), files.size()) << "meshcheck did not report every file";

  for (const auto& file : files) {
    SCOPED_TRACE(file);
    const auto& m = reference.at(file);
    const auto r = validate(spheremorph::read_soup(file));
    if (file.size() > 4 && file.substr(file.size() - 4) == ".stl") {
      // meshcheck welds STL corners before its analysis; compare what welding leaves alone.
      EXPECT_EQ(r.faces, m.at("faces").get<std::int64_t>());
      EXPECT_EQ(r.vertices, m.at("stl_soup_vertices").get<std::int64_t>());
      continue;
    }
    EXPECT_EQ(r.vertices, m.at("vertices").get<std::int64_t>());
    EXPECT_EQ(r.faces, m.at("faces").get<std::int64_t>());
    EXPECT_EQ(r.edges, m.at("edges").get<std::int64_t>());
    EXPECT_EQ(r.boundary_edges, m.at("boundary_edges").get<std::int64_t>());
    EXPECT_EQ(static_cast<std::int64_t>(r.boundary_loop_lengths.size()),
              m.at("boundary_loops").get<std::int64_t>());
    EXPECT_EQ(r.nonmanifold_edges, m.at("non_manifold_edges").get<std::int64_t>());
    EXPECT_EQ(r.nonmanifold_vertices.count, m.at("non_manifold_vertices").get<std::int64_t>());
    EXPECT_EQ(r.components, m.at("components").get<std::int64_t>());
    EXPECT_EQ(static_cast<std::int64_t>(r.patches.size()),
              m.at("surface_components").get<std::int64_t>());
    std::vector<std::optional<std::int64_t>> ours;
    for (const auto& p : r.patches) ours.push_back(p.genus);
    std::sort(ours.begin(), ours.end());
    EXPECT_EQ(ours, genera(m.at("genus")));
    if (r.patches.size() == 1) {
      EXPECT_EQ(r.genus, genera(m.at("genus"))[0]);
    }
    EXPECT_EQ(r.euler_characteristic, m.at("euler_characteristic").get<std::int64_t>());
    EXPECT_EQ(r.misoriented_edges, m.at("misoriented_edges").get<std::int64_t>());
    EXPECT_EQ(r.orientable, m.at("orientable").get<bool>());
    EXPECT_EQ(r.duplicate_faces.count, m.at("duplicate_faces").get<std::int64_t>());
    EXPECT_EQ(r.duplicate_positions.count, m.at("duplicate_vertices").get<std::int64_t>());
    EXPECT_EQ(r.unreferenced_vertices.count, m.at("unreferenced_vertices").get<std::int64_t>());
    EXPECT_EQ(r.faces_repeating_index.count,
              m.at("faces_with_repeated_vertex").get<std::int64_t>());
    // meshcheck's zero-area count includes faces that repeat an index; ours (exact) does not.
    EXPECT_EQ(r.zero_area_faces.count, m.at("degenerate_faces").get<std::int64_t>() -
                                           m.at("faces_with_repeated_vertex").get<std::int64_t>());
    EXPECT_EQ(r.polygons_without_fan.count, m.value("polygons_without_valid_fan", std::int64_t{0}));
    EXPECT_EQ(r.usable(), m.at("usable").get<bool>())
        << (r.problems.empty() ? "" : r.problems[0].message);
    EXPECT_NEAR(r.surface_area, m.at("surface_area").get<double>(),
                1e-12 * m.at("surface_area").get<double>());
    EXPECT_NEAR(r.signed_volume, m.at("signed_volume").get<double>(),
                1e-9 * std::fabs(m.at("signed_volume").get<double>()));
    const auto& o = m.at("orientation");
    const Orientation want = o.is_null()      ? Orientation::Undefined
                             : o == "outward" ? Orientation::Outward
                                              : Orientation::Inward;
    EXPECT_EQ(r.orientation, want);
  }
  // The README's verdicts that matter most: horse.ply (inward faces) is usable, bob.ply is not.
  EXPECT_TRUE(
      validate(spheremorph::read_soup(spheremorph::test::shared_mesh("horse.ply"))).usable());
  const auto bob = validate(spheremorph::read_soup(spheremorph::test::shared_mesh("bob.ply")));
  EXPECT_EQ(codes(bob), std::vector<ErrorCode>{ErrorCode::Genus});
}

}  // namespace
