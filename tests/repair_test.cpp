// Tests of prepare(): each lossless fix and opt-in repair on tiny soups, the edge structure they
// share, and the repairs on the real meshes of ../shared/meshes.
#include "spheremorph/prepare/repair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "helpers.h"
#include "prepare/prepare.h"
#include "prepare/soup_topology.h"
#include "shapes.h"
#include "spheremorph/io/io.h"

namespace spheremorph {
namespace {

using test::six_volume;
using test::soup_of;
using Faces = std::vector<std::vector<std::int32_t>>;
using Points = std::vector<std::array<double, 3>>;

// The soup's faces as lists of vertex ids.
Faces faces_of(const PolygonSoup& s) {
  Faces out;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    out.emplace_back(s.face_begin(f), s.face_begin(f) + s.face_size(f));
  }
  return out;
}

// The steps of the notes, in order.
std::vector<std::string> steps(const std::vector<FixNote>& fixes) {
  std::vector<std::string> out;
  for (const auto& n : fixes) out.push_back(n.step);
  return out;
}

// The note of a step (the first one), or an empty note.
FixNote note(const std::vector<FixNote>& fixes, const std::string& step) {
  for (const auto& n : fixes) {
    if (n.step == step) return n;
  }
  return FixNote{"", -1, ""};
}

// True when some problem of the report has the code.
bool has_problem(const ValidationReport& r, ErrorCode code) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [code](const Diagnostic& d) { return d.code == code; });
}

// The soup with faces `flipped` reversed.
PolygonSoup with_reversed(PolygonSoup s, const std::vector<std::int64_t>& flipped) {
  for (std::int64_t f : flipped) {
    std::reverse(s.indices.begin() + s.offsets[f], s.indices.begin() + s.offsets[f + 1]);
  }
  return s;
}

// The soup without face f.
PolygonSoup without_face(const PolygonSoup& s, std::int64_t f) {
  Faces faces;
  for (std::int64_t g = 0; g < s.face_count(); ++g) {
    if (g != f) faces.emplace_back(s.face_begin(g), s.face_begin(g) + s.face_size(g));
  }
  return soup_of(s.positions, faces);
}

// Two tetrahedra sharing vertex 0 (a pinch): vertices 0-3 and 0, 4, 5, 6.
PolygonSoup double_tetrahedron() {
  return soup_of(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}});
}

// A Moebius band of n quads.
PolygonSoup moebius(int n) {
  Points p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    for (double w : {0.5, -0.5}) {
      const double r = 2 + w * std::cos(t / 2);
      p.push_back({r * std::cos(t), r * std::sin(t), w * std::sin(t / 2)});
    }
  }
  Faces f;
  for (int i = 0; i + 1 < n; ++i) f.push_back({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
  f.push_back({2 * (n - 1), 1, 0, 2 * (n - 1) + 1});  // the twist: top meets bottom
  return soup_of(p, f);
}

// ---- the edge structure ---------------------------------------------------------------------

TEST(SoupTopology, EdgesOfTheQuadCube) {
  const PolygonSoup s = test::cube_quads();
  const detail::SoupEdges e = detail::build_edges(s);
  ASSERT_EQ(e.edge_count(), 12);
  for (detail::Id k = 0; k < e.edge_count(); ++k) {
    EXPECT_EQ(e.edge_size(k), 2);
    if (k > 0) EXPECT_LT(e.edge_keys[k - 1], e.edge_keys[k]);
    for (detail::Id i = 0; i < e.edge_size(k); ++i) {
      const detail::Id c = e.edge_corner(k, i);
      EXPECT_EQ(e.corner_edge[c], k);
      const std::int32_t a = s.indices[c];
      const std::int32_t b = s.indices[detail::next_corner(s, e, c)];
      EXPECT_EQ(detail::edge_key(a, b), e.edge_keys[k]);
    }
  }
  EXPECT_TRUE(e.has_edge(0, 1));
  EXPECT_TRUE(e.has_edge(1, 0));
  EXPECT_FALSE(e.has_edge(0, 2));
  EXPECT_EQ(e.find_edge(0, 6), -1);
  // One fan per vertex on a closed manifold; one patch.
  const std::vector<detail::Id> fans = detail::corner_fans(s, e);
  std::vector<int> per_vertex(8, 0);
  for (std::size_t c = 0; c < fans.size(); ++c)
    per_vertex[s.indices[c]] += fans[c] == static_cast<detail::Id>(c);
  EXPECT_EQ(per_vertex, std::vector<int>(8, 1));
  const std::vector<detail::Id> patches = detail::face_patches(s, e);
  EXPECT_EQ(patches, std::vector<detail::Id>(6, 0));
}

TEST(SoupTopology, PinchedVertexHasTwoFans) {
  const PolygonSoup s = double_tetrahedron();
  const detail::SoupEdges e = detail::build_edges(s);
  const std::vector<detail::Id> fans = detail::corner_fans(s, e);
  int fans_at_0 = 0;
  for (std::size_t c = 0; c < fans.size(); ++c) {
    fans_at_0 += s.indices[c] == 0 && fans[c] == static_cast<detail::Id>(c);
  }
  EXPECT_EQ(fans_at_0, 2);
  const std::vector<detail::Id> patches = detail::face_patches(s, e);
  EXPECT_EQ(patches, (std::vector<detail::Id>{0, 0, 0, 0, 4, 4, 4, 4}));
}

TEST(SoupTopology, EdgeKeySetGrows) {
  detail::EdgeKeySet set(2);
  for (std::int32_t i = 0; i < 1000; ++i) set.insert(detail::edge_key(i, i + 7));
  for (std::int32_t i = 0; i < 1000; ++i) {
    EXPECT_TRUE(set.contains(detail::edge_key(i + 7, i)));
    EXPECT_FALSE(set.contains(detail::edge_key(i, i + 8)));
  }
}

// ---- lossless fixes -------------------------------------------------------------------------

TEST(Prepare, UsableTetrahedronIsUnchanged) {
  const PrepareResult r = prepare(test::tetrahedron());
  EXPECT_TRUE(r.usable());
  EXPECT_TRUE(r.fixes.empty());
  EXPECT_EQ(faces_of(r.soup), faces_of(test::tetrahedron()));
  EXPECT_EQ(r.soup.vertex_original, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(r.soup.face_original, (std::vector<std::int64_t>{0, 1, 2, 3}));
}

TEST(Prepare, ConvexQuadsAreFanned) {
  const PrepareResult r = prepare(test::cube_quads());
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].step, "triangulate");
  EXPECT_EQ(r.fixes[0].count, 6);
  EXPECT_EQ(r.fixes[0].message, "triangulated 6 polygons into 12 triangles");
  ASSERT_EQ(r.soup.face_count(), 12);
  EXPECT_EQ(r.soup.face_original, (std::vector<std::int64_t>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5}));
  EXPECT_EQ(faces_of(r.soup)[0], (std::vector<std::int32_t>{0, 3, 2}));
  EXPECT_EQ(faces_of(r.soup)[1], (std::vector<std::int32_t>{0, 2, 1}));
  EXPECT_EQ(r.before.faces, 6);
  EXPECT_EQ(r.after.faces, 12);
}

TEST(Prepare, LShapedPrismIsEarClipped) {
  // An L-shaped prism: two hexagons (non-convex) and six quads.
  const Points base = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  Points p = base;
  for (const auto& q : base) p.push_back({q[0], q[1], 1});
  Faces f = {{5, 4, 3, 2, 1, 0}, {6, 7, 8, 9, 10, 11}};
  for (int i = 0; i < 6; ++i) f.push_back({i, (i + 1) % 6, (i + 1) % 6 + 6, i + 6});
  const PrepareResult r = prepare(soup_of(p, f));
  EXPECT_TRUE(r.usable()) << (r.after.problems.empty() ? "" : r.after.problems[0].message);
  EXPECT_EQ(note(r.fixes, "triangulate").message, "triangulated 8 polygons into 20 triangles");
  EXPECT_EQ(r.soup.face_count(), 20);
  EXPECT_DOUBLE_EQ(six_volume(r.soup), 18.0);  // volume 3
}

TEST(Prepare, PolygonThatCannotBeTriangulatedIsBadPolygon) {
  PolygonSoup s = test::tetrahedron();
  for (int i = 0; i < 4; ++i) s.positions.push_back({static_cast<double>(i), 0, 5});
  const std::int32_t flat[] = {4, 5, 6, 7};
  s.add_face(flat, 4);
  s.name = "flat.obj";
  s.source_kind = SourceKind::Line;
  s.face_source = {20, 21, 22, 23, 24};
  s.face_original = {10, 11, 12, 13, 14};
  // prepare() does not throw: the input is validated as read, the polygon stays as it is, and a
  // BAD_POLYGON problem names it with its line, before the topological problems.
  const PrepareResult r = prepare(s);
  EXPECT_EQ(r.before.faces, 5);
  EXPECT_EQ(r.before.vertices, 8);
  EXPECT_EQ(r.before.polygons_without_fan.count, 1);
  EXPECT_FALSE(r.usable());
  // ZERO_AREA (its corners are collinear) and BAD_POLYGON, in validate()'s order.
  ASSERT_GE(r.after.problems.size(), 2u);
  EXPECT_EQ(r.after.problems[0].code, ErrorCode::ZeroArea);
  const Diagnostic& d = r.after.problems[1];
  EXPECT_EQ(d.code, ErrorCode::BadPolygon);
  EXPECT_NE(d.message.find("face 14 (line 24)"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("collinear"), std::string::npos) << d.message;
  EXPECT_EQ(std::count_if(r.after.problems.begin(), r.after.problems.end(),
                          [](const Diagnostic& x) { return x.code == ErrorCode::BadPolygon; }),
            1);
  EXPECT_TRUE(has_problem(r.after, ErrorCode::Components));
  EXPECT_EQ(r.soup.face_count(), 5);
  EXPECT_EQ(faces_of(r.soup)[4], (std::vector<std::int32_t>{4, 5, 6, 7}));
  EXPECT_EQ(r.soup.face_original[4], 14);
  EXPECT_EQ(note(r.fixes, "triangulate").count, 0);
  // The stages that need a usable mesh get it as an error: here a bow tie (no plane, but not
  // zero area) as the cube's face 0.
  s = test::cube_quads();
  const std::int32_t bow[4] = {0, 2, 3, 1};
  std::copy(bow, bow + 4, s.indices.begin());
  s.name = "flat.obj";
  s.source_kind = SourceKind::Line;
  s.face_source = {24, 25, 26, 27, 28, 29};
  s.face_original = {14, 15, 16, 17, 18, 19};
  try {
    prepare_usable_mesh(s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::BadPolygon);
    EXPECT_EQ(e.where().file, "flat.obj");
    EXPECT_NE(e.message().find("face 14 (line 24)"), std::string::npos) << e.message();
  }
}

TEST(Prepare, SeveralPolygonsThatCannotBeTriangulatedAreNamedInOneProblem) {
  PolygonSoup s = test::cube_quads();
  const std::int32_t bow[4] = {0, 2, 3, 1};  // faces 0 and 1 as bow ties (no plane)
  std::copy(bow, bow + 4, s.indices.begin());
  const std::int32_t bow2[4] = {4, 6, 7, 5};
  std::copy(bow2, bow2 + 4, s.indices.begin() + 4);
  const PrepareResult r = prepare(s);
  ASSERT_FALSE(r.after.problems.empty());
  EXPECT_EQ(r.after.problems[0].code, ErrorCode::BadPolygon);
  EXPECT_EQ(r.after.problems[0].message.rfind(
                "2 polygons cannot be split into triangles of non-zero area (left "
                "untriangulated): face 0, a polygon of 4 corners: ",
                0),
            0u)
      << r.after.problems[0].message;
  EXPECT_NE(r.after.problems[0].message.find("; face 1, a polygon of 4 corners: "),
            std::string::npos)
      << r.after.problems[0].message;
  EXPECT_EQ(r.soup.face_count(), 2 + 4 * 2);
}

TEST(Prepare, ExactlyEqualPositionsAreWelded) {
  // Face 3 uses vertex 4, a copy of vertex 1.
  PolygonSoup s = soup_of({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, -1}},
                          {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {4, 3, 2}});
  s.source_kind = SourceKind::Line;
  s.vertex_source = {1, 2, 3, 4, 5};
  const PrepareResult r = prepare(s);
  EXPECT_FALSE(r.before.usable());
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].step, "weld");
  EXPECT_EQ(r.fixes[0].count, 1);
  EXPECT_EQ(r.fixes[0].message, "welded 1 exactly equal positions");
  EXPECT_EQ(r.soup.vertex_count(), 4);
  EXPECT_EQ(r.soup.vertex_original, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(r.soup.vertex_source, (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(faces_of(r.soup)[3], (std::vector<std::int32_t>{1, 3, 2}));
}

TEST(Prepare, NegativeZeroWeldsAndNaNNever) {
  const double nan = std::nan("");
  const PolygonSoup s = soup_of({{0, 0, 0}, {-0.0, 0, -0.0}, {1, 0, 0}, {nan, 0, 0}, {nan, 0, 0}},
                                {{0, 2, 3}, {1, 4, 2}});
  std::vector<FixNote> fixes;
  const PolygonSoup out = detail::apply_fixes(s, {}, fixes);
  EXPECT_EQ(note(fixes, "weld").count, 1);  // 1 onto 0; 3 and 4 stay apart
  EXPECT_EQ(out.vertex_count(), 4);
  EXPECT_EQ(out.vertex_original, (std::vector<std::int64_t>{0, 2, 3, 4}));
  EXPECT_EQ(faces_of(out), (Faces{{0, 1, 2}, {0, 3, 1}}));
}

TEST(Prepare, FacesRepeatingAnIndex) {
  PolygonSoup s = test::cube_quads();
  // Face 0 (0, 3, 2, 1) written with consecutive repeats, also across the wrap.
  PolygonSoup t = soup_of(s.positions, {{1, 0, 3, 3, 2, 1},
                                        {4, 5, 6, 7},
                                        {0, 1, 5, 4},
                                        {1, 2, 6, 5},
                                        {2, 3, 7, 6},
                                        {3, 0, 4, 7},
                                        {1, 2, 1},     // 2 distinct
                                        {0, 1, 0, 2},  // a repeat that is not consecutive
                                        {5, 5},        // fewer than 3 corners
                                        {6}});
  t.face_original = {30, 31, 32, 33, 34, 35, 36, 37, 38, 39};
  const PrepareResult r = prepare(t);
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes),
            (std::vector<std::string>{"collapse_repeating", "drop_repeating", "triangulate"}));
  EXPECT_EQ(note(r.fixes, "collapse_repeating").count, 1);
  EXPECT_EQ(note(r.fixes, "collapse_repeating").message,
            "removed consecutive repeated corners from 1 face");
  EXPECT_EQ(note(r.fixes, "drop_repeating").count, 4);
  EXPECT_EQ(note(r.fixes, "drop_repeating").message,
            "dropped 4 faces with fewer than 3 distinct corners or a repeated corner");
  ASSERT_EQ(r.soup.face_count(), 12);
  EXPECT_EQ(faces_of(r.soup)[0], (std::vector<std::int32_t>{1, 0, 3}));
  EXPECT_EQ(r.soup.face_original[0], 30);
  EXPECT_EQ(r.soup.face_original[11], 35);
}

TEST(Prepare, UnreferencedVerticesAreDropped) {
  PolygonSoup s = soup_of({{1, 1, 1}, {9, 9, 9}, {1, -1, -1}, {8, 8, 8}, {-1, 1, -1}, {-1, -1, 1}},
                          {{0, 2, 4}, {0, 5, 2}, {0, 4, 5}, {2, 5, 4}});
  s.source_kind = SourceKind::ByteOffset;
  s.vertex_source = {100, 112, 124, 136, 148, 160};
  const PrepareResult r = prepare(s);
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].step, "drop_unreferenced");
  EXPECT_EQ(r.fixes[0].message, "dropped 2 unreferenced vertices");
  EXPECT_EQ(r.soup.vertex_original, (std::vector<std::int64_t>{0, 2, 4, 5}));
  EXPECT_EQ(r.soup.vertex_source, (std::vector<std::int64_t>{100, 124, 148, 160}));
  EXPECT_EQ(faces_of(r.soup), faces_of(test::tetrahedron()));
}

TEST(Prepare, InwardTetrahedronIsFlipped) {
  const PolygonSoup inward = with_reversed(test::tetrahedron(), {0, 1, 2, 3});
  const PrepareResult r = prepare(inward);
  EXPECT_EQ(r.before.orientation, Orientation::Inward);
  EXPECT_EQ(r.after.orientation, Orientation::Outward);
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].step, "flip");
  EXPECT_EQ(r.fixes[0].count, 4);
  EXPECT_EQ(r.fixes[0].message, "flipped all 4 faces: the mesh was oriented inward");
  EXPECT_GT(six_volume(r.soup), 0);
}

TEST(Prepare, OpenInwardMeshIsNotFlipped) {
  PolygonSoup s = with_reversed(test::octahedron(), {0, 1, 2, 3, 4, 5, 6, 7});
  s.indices.resize(21);
  s.offsets.resize(8);  // drop the last face: open
  const PrepareResult r = prepare(s);
  EXPECT_TRUE(r.fixes.empty());
  EXPECT_TRUE(has_problem(r.after, ErrorCode::NotClosed));
}

TEST(Prepare, FlipFollowsValidatesOrientation) {
  // Two inward tetrahedra on one non-manifold edge (0, 1), or on one pinched vertex 0: closed
  // and consistently oriented, so validate() calls them inward; the flip used to look for a
  // manifold mesh on its own and left them so.
  const PolygonSoup on_edge = with_reversed(
      soup_of(
          {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {3, 1, -1}, {3, -1, 1}},
          {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {0, 4, 1}, {0, 1, 5}, {0, 5, 4}, {1, 4, 5}}),
      {0, 1, 2, 3, 4, 5, 6, 7});
  const PolygonSoup on_vertex = with_reversed(
      soup_of(
          {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {3, 3, 1}, {3, 1, -1}, {1, 3, -1}},
          {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {4, 5, 6}, {4, 0, 5}, {4, 6, 0}, {5, 0, 6}}),
      {0, 1, 2, 3, 4, 5, 6, 7});
  for (const PolygonSoup& s : {on_edge, on_vertex}) {
    const PrepareResult r = prepare(s);
    EXPECT_EQ(r.before.orientation, Orientation::Inward);
    EXPECT_EQ(note(r.fixes, "flip").count, 8);
    EXPECT_EQ(r.after.orientation, Orientation::Outward);
    EXPECT_GT(r.after.signed_volume, 0);
    EXPECT_DOUBLE_EQ(r.after.signed_volume, -r.before.signed_volume);
    EXPECT_EQ(six_volume(r.soup), 32);  // two tetrahedra of volume 8 / 3
    // The report is that of the flipped soup.
    const ValidationReport again = validate(r.soup);
    EXPECT_EQ(again.signed_volume, r.after.signed_volume);
    EXPECT_EQ(again.warnings, r.after.warnings);
    ASSERT_EQ(again.problems.size(), r.after.problems.size());
    for (std::size_t i = 0; i < again.problems.size(); ++i) {
      EXPECT_EQ(again.problems[i].message, r.after.problems[i].message);
    }
    EXPECT_EQ(again.nonmanifold_edge_sample, r.after.nonmanifold_edge_sample);
  }
}

TEST(Prepare, StepsComeInOrder) {
  // An inward cube of quads with a split seam (vertex 8 = vertex 6), a face repeating an index
  // and an unreferenced vertex.
  PolygonSoup s = with_reversed(test::cube_quads(), {0, 1, 2, 3, 4, 5});
  s.positions.push_back(s.positions[6]);  // 8
  s.positions.push_back({5, 5, 5});       // 9, unused
  for (std::size_t c = s.offsets[4]; c < static_cast<std::size_t>(s.offsets[5]); ++c) {
    if (s.indices[c] == 6) s.indices[c] = 8;
  }
  const std::int32_t bad[] = {0, 1, 1};
  s.add_face(bad, 3);
  const PrepareResult r = prepare(s);
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes), (std::vector<std::string>{"weld", "drop_repeating", "drop_unreferenced",
                                                      "triangulate", "flip"}));
  EXPECT_EQ(note(r.fixes, "flip").message, "flipped all 12 faces: the mesh was oriented inward");
}

// ---- opt-in repairs -------------------------------------------------------------------------

TEST(Repair, FillARemovedOctahedronFace) {
  const PolygonSoup s = without_face(test::octahedron(), 5);
  const PrepareResult plain = prepare(s);
  EXPECT_FALSE(plain.usable());
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::NotClosed));
  const PrepareResult r = prepare(s, {.fill_holes = true});
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].step, "fill_holes");
  EXPECT_EQ(r.fixes[0].count, 1);
  EXPECT_EQ(r.fixes[0].message, "filled 1 hole (3 boundary edges) with 1 triangle");
  EXPECT_EQ(r.soup.face_count(), 8);
  EXPECT_EQ(r.soup.face_original.back(), -1);
}

TEST(Repair, SplitPinchedDoubleTetrahedronThenKeepTheLargest) {
  const PolygonSoup s = double_tetrahedron();
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::NonManifoldVertex));

  const PrepareResult split = prepare(s, {.split_nonmanifold = true});
  EXPECT_EQ(note(split.fixes, "split_nonmanifold").count, 1);
  EXPECT_EQ(note(split.fixes, "split_nonmanifold").message,
            "split 1 non-manifold vertex into fans of their own: 1 new vertex");
  EXPECT_EQ(split.soup.vertex_count(), 8);
  EXPECT_EQ(split.soup.vertex_original.back(), 0);  // the copy names the file's vertex 0
  EXPECT_FALSE(has_problem(split.after, ErrorCode::NonManifoldVertex));
  EXPECT_TRUE(has_problem(split.after, ErrorCode::Components));

  const PrepareResult r = prepare(s, {.split_nonmanifold = true, .largest_component = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes), (std::vector<std::string>{"split_nonmanifold", "largest_component",
                                                      "drop_unreferenced"}));
  EXPECT_EQ(note(r.fixes, "largest_component").message,
            "kept the largest of 2 edge-connected patches (4 faces); dropped 4 faces");
  // A tie: the patch with the smallest face id wins.
  EXPECT_EQ(r.soup.face_original, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(r.soup.vertex_original, (std::vector<std::int64_t>{0, 1, 2, 3}));
  const Mesh m = prepare_usable_mesh(s, {.split_nonmanifold = true, .largest_component = true});
  EXPECT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.F.rows(), 4);
}

TEST(Repair, SplitNonManifoldEdges) {
  // Three triangles on edge 0-1 (a book with three pages), joined by nothing else: every page
  // gets its own copies of 0 and 1.
  const PolygonSoup book = soup_of({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}},
                                   {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  std::vector<FixNote> fixes;
  const PolygonSoup out = detail::apply_fixes(book, {.split_nonmanifold = true}, fixes);
  EXPECT_EQ(note(fixes, "split_nonmanifold").message,
            "split 2 non-manifold vertices (1 non-manifold edge) into fans of their own: 4 new "
            "vertices");
  EXPECT_EQ(out.vertex_count(), 9);
  const detail::SoupEdges e = detail::build_edges(out);
  EXPECT_EQ(e.edge_count(), 9);
  for (detail::Id k = 0; k < e.edge_count(); ++k) EXPECT_EQ(e.edge_size(k), 1);
  // Copies are made in corner order: face 1 is (1, 0, 3), face 2 is (0, 1, 4).
  EXPECT_EQ(out.vertex_original, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 1, 0, 0, 1}));
}

TEST(Repair, SplitAFinOffATetrahedron) {
  // A fin (0, 1, 4) on the tetrahedron's edge 0-1: the tetrahedron's faces around 0 and 1 are
  // joined through their other edges, so only the fin gets new copies of 0 and 1.
  PolygonSoup s = test::tetrahedron();
  s.positions.push_back({3, 3, 0});
  const std::int32_t fin[] = {0, 1, 4};
  s.add_face(fin, 3);
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::NonManifoldEdge));
  const PrepareResult split = prepare(s, {.split_nonmanifold = true});
  EXPECT_EQ(note(split.fixes, "split_nonmanifold").count, 2);
  EXPECT_EQ(faces_of(split.soup)[4], (std::vector<std::int32_t>{5, 6, 4}));
  EXPECT_FALSE(has_problem(split.after, ErrorCode::NonManifoldEdge));
  EXPECT_TRUE(has_problem(split.after, ErrorCode::Components));
  const PrepareResult r = prepare(s, {.split_nonmanifold = true, .largest_component = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(faces_of(r.soup), faces_of(test::tetrahedron()));
}

TEST(Repair, WeldWithinADistance) {
  // Face 3 uses vertex 4, 1e-4 away from vertex 1.
  const PolygonSoup s =
      soup_of({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1.0001, -1, -1}},
              {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {4, 3, 2}});
  const PrepareResult near = prepare(s, {.weld_epsilon = 1e-3});
  EXPECT_TRUE(near.usable());
  ASSERT_EQ(near.fixes.size(), 1u);
  EXPECT_EQ(near.fixes[0].step, "weld_epsilon");
  EXPECT_EQ(near.fixes[0].message, "welded 1 vertex closer than 0.001 to another");
  EXPECT_EQ(near.soup.positions[1][0], 1.0);  // the smallest id keeps its position
  const PrepareResult far = prepare(s, {.weld_epsilon = 1e-5});
  EXPECT_TRUE(far.fixes.empty());
  EXPECT_TRUE(has_problem(far.after, ErrorCode::NotClosed));
}

TEST(Repair, WeldWithinADistanceIsTransitive) {
  // 0-1 and 1-2 are closer than eps, 0-2 is not: all three merge into vertex 0.
  const PolygonSoup s = soup_of({{0, 0, 0}, {0.0006, 0, 0}, {0.0012, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                {{0, 3, 4}, {1, 4, 3}, {2, 3, 4}});
  std::vector<FixNote> fixes;
  const PolygonSoup out = detail::apply_fixes(s, {.weld_epsilon = 1e-3}, fixes);
  EXPECT_EQ(note(fixes, "weld_epsilon").count, 2);
  EXPECT_EQ(out.vertex_original, (std::vector<std::int64_t>{0, 3, 4}));
  EXPECT_EQ(faces_of(out), (Faces{{0, 1, 2}, {0, 2, 1}, {0, 1, 2}}));
}

// The classes of the closure of weld_close by brute force over all pairs.
std::vector<std::int32_t> brute_weld(const Points& p, double eps) {
  detail::DisjointSets<detail::Id> sets(static_cast<detail::Id>(p.size()));
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      if (detail::weld_close(p[a], p[b], eps)) {
        sets.unite(static_cast<detail::Id>(a), static_cast<detail::Id>(b));
      }
    }
  }
  return std::move(sets).take_roots();
}

TEST(Repair, WeldClassesAgreeWithAllPairs) {
  // Clusters and chains of points at every scale, with distances near eps, against the brute
  // force closure of the same test: tiny and subnormal eps, coordinates whose cell numbers would
  // overflow (1e300 with eps 1e-300), a huge eps, and differences that overflow.
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // in [0, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  };
  struct Case {
    double scale, eps;
  };
  const Case cases[] = {{1, 0.1},         {1, 0.01},        {1, 1e-3},        {1e3, 7.0},
                        {1e300, 1e298},   {1e300, 1e-300},  {1e-300, 1e-301}, {1e-310, 3e-311},
                        {4e-323, 1e-323}, {1e308, 1.7e308}, {1, 1e300},       {1e8, 1e-9}};
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "scale " << c.scale << " eps " << c.eps);
    Points p;
    for (int cluster = 0; cluster < 12; ++cluster) {
      const std::array<double, 3> centre{(uniform() - 0.5) * c.scale, (uniform() - 0.5) * c.scale,
                                         (uniform() - 0.5) * c.scale};
      for (int i = 0; i < 15; ++i) {
        std::array<double, 3> q = centre;
        for (int k = 0; k < 3; ++k) q[k] += (uniform() - 0.5) * 2.5 * c.eps;
        if (!std::isfinite(q[0] + q[1] + q[2])) continue;  // (1e308 + 2e308)
        p.push_back(q);
        if (i % 4 == 0) p.push_back(centre);  // exact copies too
      }
    }
    const std::vector<std::uint8_t> all(p.size(), 1);
    const std::vector<std::int32_t> got = detail::weld_classes(p, all, c.eps);
    EXPECT_EQ(got, brute_weld(p, c.eps));
    std::int64_t merged = 0;
    for (std::size_t v = 0; v < got.size(); ++v) merged += got[v] != static_cast<std::int32_t>(v);
    EXPECT_GT(merged, 0);
    if (c.eps < c.scale) EXPECT_LT(merged, static_cast<std::int64_t>(p.size()) - 1);
    // At exactly eps: apart; just under eps: merged.
    const Points edge = {{0, 0, 0}, {c.eps, 0, 0}, {0, std::nextafter(c.eps, 0.0), 0}};
    EXPECT_EQ(detail::weld_classes(edge, {1, 1, 1}, c.eps), (std::vector<std::int32_t>{0, 1, 0}));
  }
}

TEST(Repair, WeldClassesLeaveIneligibleVerticesAlone) {
  const Points p = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1e-9, 0, 0}};
  EXPECT_EQ(detail::weld_classes(p, {1, 0, 1, 1}, 1e-6), (std::vector<std::int32_t>{0, 1, 0, 0}));
}

TEST(Repair, WeldWithinTinyAndHugeDistances) {
  // 1e-310 welds the subnormal neighbour of vertex 0 but not vertices an ulp of 1 apart.
  const PolygonSoup s = soup_of({{0, 0, 0},
                                 {1, 0, 0},
                                 {0, 1, 0},
                                 {0, 0, 1},
                                 {1e-320, 0, 0},
                                 {std::nextafter(1.0, 2.0), 0, 0}},
                                {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {5, 2, 3}, {4, 2, 3}});
  std::vector<FixNote> fixes;
  const PolygonSoup tiny = detail::apply_fixes(s, {.weld_epsilon = 1e-310}, fixes);
  EXPECT_EQ(note(fixes, "weld_epsilon").count, 1);
  EXPECT_EQ(tiny.vertex_original, (std::vector<std::int64_t>{0, 1, 2, 3, 5}));
  // A distance larger than the mesh merges everything into vertex 0 (and no face is left).
  fixes.clear();
  const PolygonSoup huge = detail::apply_fixes(s, {.weld_epsilon = 1e300}, fixes);
  EXPECT_EQ(note(fixes, "weld_epsilon").count, 5);
  EXPECT_EQ(huge.face_count(), 0);
}

TEST(Repair, WeldWithinWorksWhateverTheDistance) {
  // 45k vertices. The grid of 2 eps cells used to put every vertex in one cell for a tiny eps
  // (p / 2 eps overflowed) or a huge one, and then tested every pair: minutes. How long it takes
  // against a plain pass is bench_prepare's; here, what it gives.
  const PolygonSoup s = test::uv_sphere(300);
  ASSERT_EQ(s.vertex_count(), 300 * 149 + 2);
  for (double eps : {1e-310, 1e-12, 1e-3, 0.05, 10.0}) {
    SCOPED_TRACE(eps);
    std::vector<FixNote> fixes;
    const PolygonSoup out = detail::apply_fixes(s, {.weld_epsilon = eps}, fixes);
    if (eps < 1e-9) EXPECT_EQ(out.vertex_count(), s.vertex_count());
    if (eps == 10.0) EXPECT_EQ(note(fixes, "weld_epsilon").count, s.vertex_count() - 1);
  }
}

TEST(Repair, WeldDistanceMustBeFinite) {
  for (double eps : {-1.0, std::nan(""), HUGE_VAL}) {
    try {
      prepare(test::tetrahedron(), {.weld_epsilon = eps});
      FAIL() << eps;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
  }
}

TEST(Repair, ReorientCubeWithTwoFlippedFaces) {
  const PolygonSoup s = with_reversed(test::cube_quads(), {1, 3});
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::InconsistentOrientation));
  const PrepareResult r = prepare(s, {.reorient = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes), (std::vector<std::string>{"reorient", "triangulate"}));
  EXPECT_EQ(note(r.fixes, "reorient").count, 2);
  EXPECT_EQ(note(r.fixes, "reorient").message, "flipped 2 faces to agree with their neighbours");
  // Face 1, given as (7, 6, 5, 4), turned back keeping its first corner: (7, 4, 5, 6).
  EXPECT_EQ(faces_of(r.soup)[2], (std::vector<std::int32_t>{7, 4, 5}));
}

TEST(Repair, ReorientFollowsAFlippedFirstFaceThenFlipsOutward) {
  // Faces 0 and 2 flipped: the other four are turned to agree with face 0, which leaves the cube
  // inward, and the lossless flip turns it outward.
  const PrepareResult r = prepare(with_reversed(test::cube_quads(), {0, 2}), {.reorient = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes), (std::vector<std::string>{"reorient", "triangulate", "flip"}));
  EXPECT_EQ(note(r.fixes, "reorient").count, 4);
  EXPECT_EQ(note(r.fixes, "flip").count, 12);
  EXPECT_GT(six_volume(r.soup), 0);
}

TEST(Repair, MoebiusBandCannotBeReoriented) {
  PolygonSoup s = moebius(8);
  s.source_kind = SourceKind::Line;
  s.face_source = {40, 41, 42, 43, 44, 45, 46, 47};
  const PrepareResult r = prepare(s, {.reorient = true});
  const FixNote n = note(r.fixes, "reorient");
  EXPECT_EQ(n.count, 0);
  EXPECT_EQ(n.message,
            "could not reorient 1 non-orientable patch (the first has face 0 (line 40))");
  EXPECT_TRUE(has_problem(r.after, ErrorCode::NonOrientable));
  // Its boundary cannot be followed either: one loop left open, reported once.
  const PrepareResult filled = prepare(s, {.reorient = true, .fill_holes = true});
  const auto it = std::find_if(filled.fixes.begin(), filled.fixes.end(),
                               [](const FixNote& f) { return f.step == "fill_holes"; });
  ASSERT_NE(it, filled.fixes.end());
  EXPECT_EQ(it->count, 0);
  EXPECT_EQ(it->message.rfind("left ", 0), 0u) << it->message;
}

TEST(Repair, RemoveDegenerateFaces) {
  // A zero-area sliver (0, 4, 1) on the tetrahedron's edge 0-1, vertex 4 in the middle of it.
  PolygonSoup s = test::tetrahedron();
  s.positions.push_back({1, 0, 0});
  const std::int32_t sliver[] = {0, 4, 1};
  s.add_face(sliver, 3);
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::ZeroArea));
  const PrepareResult r = prepare(s, {.remove_degenerate = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(steps(r.fixes), (std::vector<std::string>{"remove_degenerate", "drop_unreferenced"}));
  EXPECT_EQ(note(r.fixes, "remove_degenerate").message, "dropped 1 zero-area face");
  EXPECT_EQ(r.soup.face_count(), 4);
}

TEST(Repair, LargestComponentKeepsTheBiggerPiece) {
  PolygonSoup s = test::tetrahedron();
  const PolygonSoup octa = test::octahedron();
  for (const auto& p : octa.positions) s.positions.push_back({p[0] + 5, p[1], p[2]});
  for (std::int64_t f = 0; f < octa.face_count(); ++f) {
    std::int32_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = octa.face_begin(f)[k] + 4;
    s.add_face(c, 3);
  }
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::Components));
  const PrepareResult r = prepare(s, {.largest_component = true});
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(note(r.fixes, "largest_component").message,
            "kept the largest of 2 edge-connected patches (8 faces); dropped 4 faces");
  EXPECT_EQ(note(r.fixes, "drop_unreferenced").count, 4);
  EXPECT_EQ(r.soup.face_original, (std::vector<std::int64_t>{4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(r.soup.vertex_original, (std::vector<std::int64_t>{4, 5, 6, 7, 8, 9}));
}

TEST(Repair, PrepareUsableMeshThrowsTheFirstProblem) {
  PolygonSoup s = test::octahedron();
  s.indices.resize(21);
  s.offsets.resize(8);
  s.name = "open.obj";
  std::vector<FixNote> fixes{{"stale", 1, "x"}};
  try {
    prepare_usable_mesh(s, {}, &fixes);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::NotClosed);
    EXPECT_EQ(e.where().file, "open.obj");
    EXPECT_NE(e.message().find("--fill-holes"), std::string::npos) << e.message();
  }
  EXPECT_TRUE(fixes.empty());
  const Mesh m = prepare_usable_mesh(s, {.fill_holes = true}, &fixes);
  EXPECT_EQ(m.F.rows(), 8);
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_EQ(fixes[0].step, "fill_holes");
}

TEST(Repair, OutOfRangeIndexIsRejected) {
  PolygonSoup s = test::tetrahedron();
  s.indices[5] = 4;
  try {
    prepare(s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  }
}

TEST(Repair, MismatchedSourceArraysAreRejected) {
  PolygonSoup s = test::tetrahedron();
  s.face_source = {1, 2, 3};  // 4 faces
  try {
    prepare(s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

TEST(Repair, SoupWithoutFacesGivesAnEmptyResult) {
  PolygonSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}};
  const std::int32_t line[] = {0, 1};
  s.add_face(line, 2);
  std::vector<FixNote> fixes;
  const RepairOptions all{.weld_epsilon = 0.5,
                          .split_nonmanifold = true,
                          .remove_degenerate = true,
                          .largest_component = true,
                          .reorient = true,
                          .fill_holes = true};
  const PolygonSoup out = detail::apply_fixes(s, all, fixes);
  EXPECT_EQ(out.face_count(), 0);
  EXPECT_EQ(out.vertex_count(), 0);
  EXPECT_EQ(steps(fixes), (std::vector<std::string>{"drop_repeating", "drop_unreferenced"}));
  const PrepareResult r = prepare(s, all);
  EXPECT_FALSE(r.usable());
}

// ---- real meshes ----------------------------------------------------------------------------

// prepare() on a file of ../shared/meshes.
PrepareResult prepare_file(const std::string& name, const RepairOptions& options = {}) {
  return prepare(read_soup(test::shared_mesh(name)), options);
}

// The code of the first problem, for messages.
std::string first_problem(const PrepareResult& r) {
  return r.after.problems.empty() ? "" : error_code_name(r.after.problems.front().code);
}

TEST(RepairMeshes, BunnyHolesFilled) {
  const PrepareResult plain = prepare_file("bunny_holes.obj");
  EXPECT_EQ(first_problem(plain), "NOT_CLOSED");
  const PrepareResult r = prepare_file("bunny_holes.obj", {.fill_holes = true});
  EXPECT_TRUE(r.usable()) << first_problem(r);
  EXPECT_EQ(note(r.fixes, "fill_holes").message,
            "filled 5 holes (223 boundary edges) with 213 triangles");
  EXPECT_EQ(note(r.fixes, "drop_unreferenced").count, 1113);
  EXPECT_EQ(r.soup.vertex_count(), 34834);
  EXPECT_EQ(r.soup.face_count(), 69451 + 213);
}

TEST(RepairMeshes, HandOpenFilled) {
  const PrepareResult r = prepare_file("hand_open.obj", {.fill_holes = true});
  EXPECT_TRUE(r.usable()) << first_problem(r);
  EXPECT_EQ(note(r.fixes, "fill_holes").message,
            "filled 1 hole (16 boundary edges) with 14 triangles");
  EXPECT_EQ(r.soup.face_count(), 1616);
}

TEST(RepairMeshes, SpotQuadsTriangulated) {
  const PrepareResult r = prepare_file("spot_quads.obj");
  EXPECT_TRUE(r.usable()) << first_problem(r);
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].message, "triangulated 2928 polygons into 5856 triangles");
  EXPECT_EQ(r.soup.face_count(), 5856);
  EXPECT_EQ(r.soup.vertex_count(), 2930);
}

TEST(RepairMeshes, HorseFlipped) {
  const PrepareResult r = prepare_file("horse.ply");
  EXPECT_EQ(r.before.orientation, Orientation::Inward);
  EXPECT_TRUE(r.usable()) << first_problem(r);
  EXPECT_EQ(r.after.orientation, Orientation::Outward);
  ASSERT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.fixes[0].message, "flipped all 96966 faces: the mesh was oriented inward");
}

// ---- degenerate polygons ----------------------------------------------------------------------

// The unit cube of quads with vertex 3 moved to (1.2, 1, 0): the bottom quad (0, 3, 2, 1) and the
// side quad (2, 3, 7, 6) cross over themselves (edges 0-3 and 2-1 cross, as do 3-7 and 6-2), so
// no split of them faces their way. The mesh is closed and manifold as the faces stand.
PolygonSoup cube_with_crossed_quads() {
  PolygonSoup s = test::cube_quads();
  s.positions[3] = {1.2, 1, 0};
  return s;
}

// The unit cube of quads with the positions of vertices 2 and 3 swapped: the bottom quad becomes a
// symmetric bow tie (its halves cancel: no plane), the others stay valid.
PolygonSoup cube_with_bow_tie() {
  PolygonSoup s = test::cube_quads();
  std::swap(s.positions[2], s.positions[3]);
  return s;
}

// The faces of a soup with 4 corners.
std::int64_t quads(const PolygonSoup& s) {
  std::int64_t n = 0;
  for (std::int64_t f = 0; f < s.face_count(); ++f) n += s.face_size(f) == 4;
  return n;
}

TEST(RepairPolygons, BadPolygonNamesTheFlagsThatGetItThrough) {
  for (const bool crossed : {false, true}) {
    SCOPED_TRACE(crossed ? "crossed quads" : "bow tie");
    const PrepareResult r = prepare(crossed ? cube_with_crossed_quads() : cube_with_bow_tie());
    ASSERT_FALSE(r.after.problems.empty());
    EXPECT_EQ(r.after.problems.front().code, ErrorCode::BadPolygon);
    for (const char* flag : {"--split-degenerate-polygons", "--fill-holes", "repair --auto"}) {
      EXPECT_NE(r.after.problems.front().message.find(flag), std::string::npos)
          << r.after.problems.front().message;
    }
    ASSERT_FALSE(r.before.problems.empty());
    EXPECT_NE(r.before.problems.front().message.find("--split-degenerate-polygons"),
              std::string::npos);
  }
}

TEST(RepairPolygons, BowTieAndCrossedQuadsAreSplitIntoNonZeroTriangles) {
  for (const bool crossed : {false, true}) {
    SCOPED_TRACE(crossed ? "crossed quads" : "bow tie");
    const PolygonSoup s = crossed ? cube_with_crossed_quads() : cube_with_bow_tie();
    const std::int64_t bad = quads(prepare(s).soup);  // left untriangulated without the repair
    EXPECT_EQ(bad, 2);  // the bottom (face 0) and one side (face 4) cross over
    const PrepareResult r = prepare(s, {.split_degenerate_polygons = true});
    EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
    const FixNote split = note(r.fixes, "split_degenerate_polygons");
    EXPECT_EQ(split.count, bad);
    EXPECT_EQ(note(r.fixes, "drop_degenerate_polygons").count, -1);
    EXPECT_EQ(r.soup.face_count(), 12);
    EXPECT_EQ(quads(r.soup), 0);
    EXPECT_EQ(r.after.zero_area_faces.count, 0);
    EXPECT_TRUE(r.after.closed());
    EXPECT_TRUE(r.after.manifold());
    // The note names the polygons by their ids.
    EXPECT_NE(split.message.find("faces 0, 4"), std::string::npos) << split.message;
  }
}

TEST(RepairPolygons, APolygonWithNoNonZeroSplitIsDroppedThenFilled) {
  // A square pyramid whose base (face 0) has 4 collinear corners and whose apex lifts it off the
  // line: the base is no plane and every fan of it has a zero-area triangle.
  const PolygonSoup s =
      soup_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {1.5, 1, 1}, {1.5, -1, 1}},
              {{0, 1, 2, 3}, {1, 0, 4}, {2, 1, 4}, {3, 2, 4}, {0, 3, 4}});
  const PrepareResult r = prepare(s, {.split_degenerate_polygons = true});
  const FixNote dropped = note(r.fixes, "drop_degenerate_polygons");
  EXPECT_EQ(dropped.count, 1);
  EXPECT_NE(dropped.message.find("face 0"), std::string::npos) << dropped.message;
  EXPECT_NE(dropped.message.find("--fill-holes"), std::string::npos) << dropped.message;
  EXPECT_EQ(r.soup.face_count(), 4);
  EXPECT_EQ(r.after.boundary_edges, 4);
  // With --fill-holes the hole left is closed by the fill step (the apex side stays open here:
  // the fill of 4 collinear corners is reported, whatever it manages).
  const PrepareResult filled = prepare(s, {.fill_holes = true, .split_degenerate_polygons = true});
  EXPECT_EQ(note(filled.fixes, "drop_degenerate_polygons").count, 1);
  EXPECT_NE(note(filled.fixes, "fill_holes").count, -1);
}

TEST(RepairPolygons, ValidPolygonsAreLeftToTheLosslessTriangulation) {
  const PolygonSoup s = test::cube_quads();
  const PrepareResult plain = prepare(s);
  const PrepareResult r = prepare(s, {.split_degenerate_polygons = true});
  EXPECT_EQ(note(r.fixes, "split_degenerate_polygons").count, -1);
  EXPECT_EQ(r.soup.indices, plain.soup.indices);
  const PolygonSoup spot = read_soup(test::shared_mesh("spot_quads.obj"));
  EXPECT_EQ(prepare(spot, {.split_degenerate_polygons = true}).soup.indices,
            prepare(spot).soup.indices);
}

// ---- duplicate faces --------------------------------------------------------------------------

// Two unit cubes side by side sharing the 4 vertices of x = 1, each with its own face there
// (back to back): the edges of that square have four faces.
PolygonSoup glued_cubes() {
  return soup_of({{0, 0, 0},
                  {1, 0, 0},
                  {1, 1, 0},
                  {0, 1, 0},
                  {0, 0, 1},
                  {1, 0, 1},
                  {1, 1, 1},
                  {0, 1, 1},
                  {2, 0, 0},
                  {2, 1, 0},
                  {2, 0, 1},
                  {2, 1, 1}},
                 {// cube A
                  {0, 3, 2, 1},
                  {4, 5, 6, 7},
                  {0, 1, 5, 4},
                  {1, 2, 6, 5},
                  {2, 3, 7, 6},
                  {3, 0, 4, 7},
                  // cube B: bottom, top, front, back, far side, the shared side reversed
                  {1, 2, 9, 8},
                  {5, 10, 11, 6},
                  {1, 8, 10, 5},
                  {2, 6, 11, 9},
                  {8, 9, 11, 10},
                  {5, 6, 2, 1}});
}

TEST(RepairDuplicates, TheMessageNamesTheRepair) {
  PolygonSoup s = test::tetrahedron();
  s.add_face(s.face_begin(1), 3);  // an extra copy of face 1
  const PrepareResult r = prepare(s);
  ASSERT_TRUE(has_problem(r.after, ErrorCode::DuplicateFace));
  for (const auto& d : r.after.problems) {
    if (d.code == ErrorCode::DuplicateFace) {
      EXPECT_NE(d.message.find("--remove-duplicate-faces"), std::string::npos) << d.message;
    }
  }
}

TEST(RepairDuplicates, AnExtraCopyIsDroppedAndTheFirstKept) {
  PolygonSoup s = test::tetrahedron();
  s.add_face(s.face_begin(1), 3);
  s.add_face(s.face_begin(1), 3);
  const PrepareResult r = prepare(s, {.remove_duplicate_faces = true});
  EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
  const FixNote n = note(r.fixes, "remove_duplicate_faces");
  EXPECT_EQ(n.count, 2);
  EXPECT_NE(n.message.find("0 as back-to-back pairs, 2 extra copies): faces 4, 5"),
            std::string::npos)
      << n.message;
  EXPECT_EQ(faces_of(r.soup), faces_of(test::tetrahedron()));
}

TEST(RepairDuplicates, BothFacesOfABackToBackPairAreDropped) {
  const PolygonSoup s = glued_cubes();
  const PrepareResult plain = prepare(s);
  EXPECT_TRUE(has_problem(plain.before, ErrorCode::DuplicateFace));
  EXPECT_TRUE(has_problem(plain.after, ErrorCode::NonManifoldEdge));
  const PrepareResult r = prepare(s, {.remove_duplicate_faces = true});
  EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
  const FixNote n = note(r.fixes, "remove_duplicate_faces");
  EXPECT_EQ(n.count, 2);
  EXPECT_NE(n.message.find("2 as back-to-back pairs, 0 extra copies): faces 3, 11"),
            std::string::npos)
      << n.message;
  EXPECT_EQ(r.soup.face_count(), 20);  // the 10 outer quads of the 2 x 1 x 1 box
  EXPECT_NEAR(r.after.signed_volume, 2.0, 1e-12);
}

TEST(RepairDuplicates, APairAndACopyLeaveOneFace) {
  // Face 1 of the tetrahedron twice more: once reversed, once as it is. One pair goes, one stays.
  PolygonSoup s = test::tetrahedron();
  const std::int32_t a = s.face_begin(1)[0], b = s.face_begin(1)[1], c = s.face_begin(1)[2];
  const std::int32_t reversed[3] = {a, c, b};
  s.add_face(reversed, 3);
  s.add_face(s.face_begin(1), 3);
  const PrepareResult r = prepare(s, {.remove_duplicate_faces = true});
  EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
  EXPECT_EQ(r.soup.face_count(), 4);
  EXPECT_EQ(note(r.fixes, "remove_duplicate_faces").count, 2);
}

// ---- zero volume --------------------------------------------------------------------------------

TEST(RepairZeroVolume, TheMessageSaysWhyAndWhatToTry) {
  // An open square sheet closed by --fill-holes: the filling covers it from the other side.
  const PolygonSoup s = soup_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}},
                                {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  const PrepareResult r = prepare(s, {.fill_holes = true});
  ASSERT_TRUE(has_problem(r.after, ErrorCode::ZeroVolume));
  for (const auto& d : r.after.problems) {
    if (d.code != ErrorCode::ZeroVolume) continue;
    for (const char* what : {"two-sided sheet", "--fill-holes", "solidify"}) {
      EXPECT_NE(d.message.find(what), std::string::npos) << d.message;
    }
  }
}

// ---- repair --auto ------------------------------------------------------------------------------

TEST(RepairAuto, TheOptionsAreTheSafeRepairs) {
  const RepairOptions a = auto_repair_options();
  EXPECT_TRUE(a.remove_duplicate_faces && a.split_nonmanifold && a.remove_degenerate &&
              a.split_degenerate_polygons && a.largest_component && a.reorient && a.fill_holes);
  EXPECT_EQ(a.weld_epsilon, 0);
  EXPECT_FALSE(a.auto_repair);
  const RepairOptions e = effective_options({.weld_epsilon = 0.5, .auto_repair = true});
  EXPECT_EQ(e.weld_epsilon, 0.5);
  EXPECT_TRUE(e.fill_holes && e.reorient && e.remove_duplicate_faces);
  EXPECT_FALSE(effective_options({}).fill_holes);
}

TEST(RepairAuto, SeveralDefectsAtOnceAreRepaired) {
  // An icosphere with a hole (face 0 gone), a flipped face, an extra copy of a face, a separate
  // tetrahedron far away, and a crossed quad cube glued on nowhere: each needs its own repair.
  const Mesh m = test::icosphere(2);
  std::vector<std::array<double, 3>> P;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) P.push_back({m.V(v, 0), m.V(v, 1), m.V(v, 2)});
  Faces F;
  for (Eigen::Index f = 1; f < m.F.rows(); ++f) F.push_back({m.F(f, 0), m.F(f, 1), m.F(f, 2)});
  std::reverse(F[10].begin(), F[10].end());
  F.push_back(F[20]);
  const auto base = static_cast<std::int32_t>(P.size());
  for (const auto& p : test::tetrahedron().positions) P.push_back({p[0] + 10, p[1], p[2]});
  for (std::int64_t f = 0; f < 4; ++f) {
    const auto t = test::face(test::tetrahedron(), f);
    F.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const PolygonSoup s = soup_of(P, F);
  EXPECT_FALSE(prepare(s).usable());
  const PrepareResult r = prepare(s, {.auto_repair = true});
  EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
  for (const char* step :
       {"remove_duplicate_faces", "largest_component", "reorient", "fill_holes"}) {
    EXPECT_GT(note(r.fixes, step).count, 0) << step;
  }
  EXPECT_EQ(r.soup.face_count(), m.F.rows());
  EXPECT_EQ(r.soup.vertex_count(), m.V.rows());
}

TEST(RepairAuto, GenusOneIsRefusedWithTheReason) {
  const PrepareResult r = prepare_file("bob.ply", {.auto_repair = true});
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(first_problem(r), "GENUS");
  EXPECT_NE(r.after.problems.front().message.find("only genus 0 maps to a sphere"),
            std::string::npos);
}

TEST(RepairMeshes, HourglassNeedsOnlyTheLargestComponent) {
  EXPECT_EQ(first_problem(prepare_file("hourglass.obj")), "NONMANIFOLD_VERTEX");
  EXPECT_EQ(first_problem(prepare_file("hourglass.obj", {.fill_holes = true})),
            "NONMANIFOLD_VERTEX");
  EXPECT_EQ(first_problem(prepare_file("hourglass.obj", {.split_nonmanifold = true})),
            "COMPONENTS");
  const PrepareResult r = prepare_file("hourglass.obj", {.largest_component = true});
  EXPECT_TRUE(r.usable()) << first_problem(r);
  EXPECT_EQ(r.soup.vertex_count(), 12);
  EXPECT_EQ(r.soup.face_count(), 20);
  EXPECT_TRUE(prepare_file("hourglass.obj", {.split_nonmanifold = true, .largest_component = true})
                  .usable());
}

TEST(RepairMeshes, SuzanneNeedsTheLargestComponentAndFilledHoles) {
  for (const char* name : {"suzanne_open.obj", "suzanne_soup.ply"}) {
    SCOPED_TRACE(name);
    const PrepareResult plain = prepare_file(name);
    EXPECT_FALSE(plain.usable());
    EXPECT_EQ(first_problem(prepare_file(name, {.largest_component = true})), "NOT_CLOSED");
    // The eyes touch the head at two points; the weld leaves them apart there (one vertex would
    // pinch them to the head), so filling alone leaves three pieces, as does splitting.
    EXPECT_EQ(first_problem(prepare_file(name, {.fill_holes = true})), "COMPONENTS");
    EXPECT_EQ(note(prepare_file(name).fixes, "weld_left").count, 2);
    EXPECT_EQ(first_problem(prepare_file(name, {.split_nonmanifold = true, .fill_holes = true})),
              "COMPONENTS");
    const PrepareResult r = prepare_file(name, {.largest_component = true, .fill_holes = true});
    EXPECT_TRUE(r.usable()) << first_problem(r);
    EXPECT_EQ(r.soup.vertex_count(), 441);
    EXPECT_EQ(r.soup.face_count(), 878);
    EXPECT_EQ(note(r.fixes, "fill_holes").message,
              "filled 2 holes (26 boundary edges) with 22 triangles");
  }
  // 1461 equal positions; at the 2 where the eyes touch the head, one vertex per sheet.
  EXPECT_EQ(note(prepare_file("suzanne_soup.ply").fixes, "weld").message,
            "welded 1459 exactly equal positions");
}

TEST(RepairMeshes, TeapotNeedsTheLargestComponentAndFilledHoles) {
  const PrepareResult plain = prepare_file("teapot.obj");
  EXPECT_EQ(first_problem(plain), "COMPONENTS");
  EXPECT_EQ(note(plain.fixes, "weld").count, 403);
  EXPECT_EQ(first_problem(prepare_file("teapot.obj", {.largest_component = true})), "NOT_CLOSED");
  EXPECT_EQ(first_problem(prepare_file("teapot.obj", {.fill_holes = true})), "COMPONENTS");
  const PrepareResult r =
      prepare_file("teapot.obj", {.largest_component = true, .fill_holes = true});
  EXPECT_TRUE(r.usable()) << first_problem(r);
  EXPECT_EQ(note(r.fixes, "largest_component").message,
            "kept the largest of 4 edge-connected patches (3160 faces); dropped 3160 faces");
  EXPECT_EQ(note(r.fixes, "fill_holes").message,
            "filled 1 hole (40 boundary edges) with 38 triangles");
  EXPECT_EQ(r.soup.vertex_count(), 1601);
  EXPECT_EQ(r.soup.face_count(), 3198);
}

TEST(RepairMeshes, GenusAndNonOrientableStayUnusable) {
  const RepairOptions all{.split_nonmanifold = true,
                          .remove_degenerate = true,
                          .largest_component = true,
                          .reorient = true,
                          .fill_holes = true};
  EXPECT_EQ(first_problem(prepare_file("bob.ply", all)), "GENUS");
  EXPECT_EQ(first_problem(prepare_file("skull.obj", all)), "GENUS");
  EXPECT_TRUE(has_problem(prepare_file("moebius.obj", all).after, ErrorCode::NonOrientable));
}

TEST(RepairMeshes, UsableMeshesAreUnchanged) {
  for (const char* name : {"bunny.obj", "spot.obj", "fandisk.obj", "armadillo.obj"}) {
    SCOPED_TRACE(name);
    const PolygonSoup s = read_soup(test::shared_mesh(name));
    const PrepareResult r = prepare(s);
    EXPECT_TRUE(r.usable());
    EXPECT_TRUE(r.fixes.empty());
    EXPECT_EQ(r.soup.indices, s.indices);
    EXPECT_EQ(r.soup.positions, s.positions);
    EXPECT_EQ(r.soup.face_source, s.face_source);
  }
}

}  // namespace
}  // namespace spheremorph
