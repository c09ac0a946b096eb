// The topology and geometry cases of the bad-input catalogue, one handwritten file each under
// tests/corpus/topology/: read, lossless fixes, validation; the exact code and where it points.
// (Parse-level cases — empty, truncated, bad numbers, bad indices, ... — are in io_*_test.cpp.)
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "helpers.h"
#include "prepare/hints.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"

using namespace spheremorph;
using spheremorph::test::corpus;

namespace {

PrepareResult prepare_file(const std::string& name) {
  return prepare(read_soup(corpus("topology/" + name)));
}

// The diagnostic with this code, or nullptr.
const Diagnostic* find(const std::vector<Diagnostic>& ds, ErrorCode code) {
  for (const auto& d : ds) {
    if (d.code == code) return &d;
  }
  return nullptr;
}

std::string codes(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (const auto& d : ds) s += std::string(error_code_name(d.code)) + ": " + d.message + "\n";
  return s;
}

}  // namespace

TEST(ErrorCatalogue, OctahedronIsUsable) {
  PrepareResult p = prepare_file("octahedron.obj");
  EXPECT_TRUE(p.usable()) << codes(p.after.problems);
  EXPECT_TRUE(p.fixes.empty());
}

TEST(ErrorCatalogue, Hole) {
  PrepareResult p = prepare_file("hole.obj");
  const Diagnostic* d = find(p.after.problems, ErrorCode::NotClosed);
  ASSERT_NE(d, nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.boundary_edges, 3);
  ASSERT_EQ(p.after.boundary_loop_lengths.size(), 1u);
  EXPECT_EQ(p.after.boundary_loop_lengths[0], 3);
  // The boundary is the triangle (0,3,5) of the removed face "f 1 4 6".
  std::set<std::int64_t> ends;
  for (const auto& e : p.after.boundary_edge_sample) ends.insert({e[0], e[1]});
  EXPECT_EQ(ends, (std::set<std::int64_t>{0, 3, 5}));
  EXPECT_EQ(p.after.problems.size(), 1u) << codes(p.after.problems);
}

TEST(ErrorCatalogue, NonManifoldEdge) {
  PrepareResult p = prepare_file("nonmanifold_edge.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::NonManifoldEdge), nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.nonmanifold_edges, 1);
  ASSERT_EQ(p.after.nonmanifold_edge_sample.size(), 1u);
  EXPECT_EQ(p.after.nonmanifold_edge_sample[0], (std::array<std::int64_t, 2>{0, 2}));
  EXPECT_FALSE(p.after.genus.has_value());
  // The edge and every face on it, with their lines (catalogue item 21).
  const Diagnostic* d = find(p.after.problems, ErrorCode::NonManifoldEdge);
  EXPECT_NE(d->message.find("(0,2) on 3 faces: 0 (line 9), 4 (line 13), 8 (line 17)"),
            std::string::npos)
      << d->message;
}

TEST(ErrorCatalogue, PinchedVertex) {
  PrepareResult p = prepare_file("pinched_vertex.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::NonManifoldVertex), nullptr)
      << codes(p.after.problems);
  EXPECT_EQ(p.after.nonmanifold_vertices.count, 1);
  EXPECT_EQ(p.after.nonmanifold_vertices.first, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(p.after.components, 1);
  EXPECT_EQ(p.after.patches.size(), 2u);
}

TEST(ErrorCatalogue, TwoComponents) {
  PrepareResult p = prepare_file("two_components.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::Components), nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.components, 2);
  EXPECT_EQ(p.after.component_faces, (std::vector<std::int64_t>{4, 4}));
}

TEST(ErrorCatalogue, GenusOne) {
  PrepareResult p = prepare_file("torus.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::Genus), nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.genus, 1);
  EXPECT_EQ(p.after.euler_characteristic, 0);
  EXPECT_EQ(p.after.problems.size(), 1u) << codes(p.after.problems);
}

TEST(ErrorCatalogue, NonOrientable) {
  PrepareResult p = prepare_file("projective_plane.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::NonOrientable), nullptr) << codes(p.after.problems);
  EXPECT_FALSE(p.after.orientable);
  EXPECT_FALSE(p.after.genus.has_value());
  EXPECT_TRUE(p.after.closed());
}

TEST(ErrorCatalogue, InconsistentOrientation) {
  PrepareResult p = prepare_file("flipped_face.obj");
  const Diagnostic* d = find(p.after.problems, ErrorCode::InconsistentOrientation);
  ASSERT_NE(d, nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.misoriented_edges, 3);
  EXPECT_TRUE(p.after.orientable);
  // Not flipped automatically: the whole mesh is not consistently inward.
  for (const auto& f : p.fixes) EXPECT_NE(f.step, "flip");
}

TEST(ErrorCatalogue, DuplicateFace) {
  PrepareResult p = prepare_file("duplicate_face.obj");
  const Diagnostic* d = find(p.after.problems, ErrorCode::DuplicateFace);
  ASSERT_NE(d, nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.duplicate_faces.count, 1);
  EXPECT_EQ(p.after.duplicate_faces.first, (std::vector<std::int64_t>{8}));
  EXPECT_NE(d->message.find("line 16"), std::string::npos) << d->message;
}

TEST(ErrorCatalogue, ZeroAreaFace) {
  PrepareResult p = prepare_file("zero_area.obj");
  const Diagnostic* d = find(p.after.problems, ErrorCode::ZeroArea);
  ASSERT_NE(d, nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.zero_area_faces.first, (std::vector<std::int64_t>{5}));
  EXPECT_NE(d->message.find("line 12"), std::string::npos) << d->message;
  EXPECT_EQ(p.after.problems.size(), 1u) << codes(p.after.problems);
  // The opt-in repair removes it (leaving a hole that it reports).
  PrepareResult r =
      prepare(read_soup(corpus("topology/zero_area.obj")), {.remove_degenerate = true});
  EXPECT_EQ(find(r.after.problems, ErrorCode::ZeroArea), nullptr) << codes(r.after.problems);
}

TEST(ErrorCatalogue, PolygonThatCannotBeTriangulated) {
  // Reported, not thrown: `check` gets the counts as read and the problem with its line.
  PrepareResult p = prepare_file("bad_polygon.obj");
  EXPECT_EQ(p.before.faces, 6);
  EXPECT_EQ(p.before.vertices, 8);
  EXPECT_EQ(p.before.polygons_without_fan.first, (std::vector<std::int64_t>{1}));
  ASSERT_FALSE(p.after.problems.empty());
  const Diagnostic& d = p.after.problems.front();
  EXPECT_EQ(d.code, ErrorCode::BadPolygon) << codes(p.after.problems);
  EXPECT_EQ(d.message,
            "face 1 (line 12), a polygon of 4 corners, cannot be split into triangles of "
            "non-zero area (left untriangulated): its corners are collinear or its shape "
            "cancels out (no plane)" +
                std::string(detail::kBadPolygonHint));
  EXPECT_EQ(p.after.faces, 11);  // 5 quads as 10 triangles, and the bow tie
  EXPECT_EQ(p.after.faces_by_size, (std::map<std::int64_t, std::int64_t>{{3, 10}, {4, 1}}));
  EXPECT_FALSE(p.usable());
}

TEST(ErrorCatalogue, FewerThanFourVertices) {
  PrepareResult p = prepare_file("too_few_vertices.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::TooFew), nullptr) << codes(p.after.problems);
}

TEST(ErrorCatalogue, FlatSheetOfZeroVolume) {
  PrepareResult p = prepare_file("flat_sheet.obj");
  ASSERT_NE(find(p.after.problems, ErrorCode::ZeroVolume), nullptr) << codes(p.after.problems);
  EXPECT_TRUE(p.after.closed());
  EXPECT_EQ(p.after.genus, 0);
  EXPECT_EQ(p.after.signed_volume, 0.0);
}

TEST(ErrorCatalogue, NonFiniteCoordinates) {
  PrepareResult p = prepare_file("nonfinite.obj");
  const Diagnostic* d = find(p.after.problems, ErrorCode::NonFinite);
  ASSERT_NE(d, nullptr) << codes(p.after.problems);
  EXPECT_EQ(p.after.nonfinite_vertices.first, (std::vector<std::int64_t>{1, 3}));
  EXPECT_NE(d->message.find("line 3"), std::string::npos) << d->message;
  EXPECT_NE(d->message.find("line 5"), std::string::npos) << d->message;
}

TEST(ErrorCatalogue, FaceRepeatingAnIndex) {
  PrepareResult p = prepare_file("repeated_index.obj");
  // As read: a face with fewer than 3 distinct indices, named with its line.
  const Diagnostic* d = find(p.before.problems, ErrorCode::FewIndices);
  ASSERT_NE(d, nullptr) << codes(p.before.problems);
  EXPECT_EQ(p.before.faces_repeating_index.first, (std::vector<std::int64_t>{7}));
  EXPECT_NE(d->message.find("line 15"), std::string::npos) << d->message;
  // The lossless fix drops it and says so; what is left has a hole.
  bool dropped = false;
  for (const auto& f : p.fixes)
    dropped |= f.count == 1 && f.step.find("repeat") != std::string::npos;
  EXPECT_TRUE(dropped);
  EXPECT_EQ(find(p.after.problems, ErrorCode::FewIndices), nullptr);
  ASSERT_NE(find(p.after.problems, ErrorCode::NotClosed), nullptr) << codes(p.after.problems);
}

TEST(ErrorCatalogue, PinchedPolygonIsDroppedNotSplit) {
  // Catalogue item 16 asks that --repair split a pinched polygon (one through a vertex twice);
  // today the lossless fix for faces that repeat an index drops it, leaving two triangular holes
  // that meet at that vertex (one boundary loop of 6 through it, and the vertex pinched). This
  // pins what happens now.
  PrepareResult p = prepare_file("pinched_polygon.obj");
  EXPECT_EQ(p.before.faces, 7);
  EXPECT_EQ(p.before.faces_repeating_index.first, (std::vector<std::int64_t>{0}));
  const Diagnostic* few = find(p.before.problems, ErrorCode::FewIndices);
  ASSERT_NE(few, nullptr) << codes(p.before.problems);
  EXPECT_NE(few->message.find("0 (line 8)"), std::string::npos) << few->message;
  std::vector<std::pair<std::string, std::int64_t>> notes;
  for (const auto& f : p.fixes) notes.emplace_back(f.step, f.count);
  EXPECT_EQ(notes, (std::vector<std::pair<std::string, std::int64_t>>{{"drop_repeating", 1}}));
  EXPECT_EQ(p.after.faces, 6);
  EXPECT_EQ(find(p.after.problems, ErrorCode::FewIndices), nullptr);
  ASSERT_FALSE(p.after.problems.empty());
  EXPECT_EQ(p.after.problems.front().code, ErrorCode::NotClosed) << codes(p.after.problems);
  EXPECT_EQ(p.after.boundary_edges, 6);
  EXPECT_EQ(p.after.boundary_loop_lengths, (std::vector<std::int64_t>{6}));
  EXPECT_EQ(p.after.nonmanifold_vertices.first, (std::vector<std::int64_t>{4}));
  EXPECT_FALSE(p.usable());
}
