// The lossless weld of exactly equal positions keeps a usable mesh usable: it welds a seam of
// duplicated vertices, but not two vertices of one closed surface that only touch (one vertex
// would be pinched, or on an edge of four faces), nor two surfaces that touch at a point; and
// `check` agrees with ../shared/tools/meshcheck.py on such files.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/prepare/repair.h"

namespace spheremorph {
namespace {

using test::q;
using test::run_cli;
using test::run_shell;
using test::shared_dir;
using test::soup_of;
using Faces = std::vector<std::vector<std::int32_t>>;

// The first note of a step, or an empty note with count -1.
FixNote note(const std::vector<FixNote>& fixes, const std::string& step) {
  for (const auto& n : fixes) {
    if (n.step == step) return n;
  }
  return FixNote{"", -1, ""};
}

PolygonSoup soup_of_mesh(const Mesh& m) {
  std::vector<std::array<double, 3>> P;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) P.push_back({m.V(v, 0), m.V(v, 1), m.V(v, 2)});
  Faces F;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) F.push_back({m.F(f, 0), m.F(f, 1), m.F(f, 2)});
  return soup_of(P, F);
}

// Every face with vertices of its own (an STL-like soup): the same surface, seams everywhere.
PolygonSoup unshared(const PolygonSoup& s) {
  std::vector<std::array<double, 3>> P;
  Faces F;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    std::vector<std::int32_t> face;
    for (std::int64_t k = 0; k < s.face_size(f); ++k) {
      face.push_back(static_cast<std::int32_t>(P.size()));
      P.push_back(s.positions[s.face_begin(f)[k]]);
    }
    F.push_back(face);
  }
  return soup_of(P, F);
}

// The neighbours of vertex v.
std::set<std::int32_t> neighbours(const PolygonSoup& s, std::int32_t v) {
  std::set<std::int32_t> out;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    const std::int32_t* c = s.face_begin(f);
    for (int k = 0; k < 3; ++k) {
      if (c[k] == v) {
        out.insert(c[(k + 1) % 3]);
        out.insert(c[(k + 2) % 3]);
      }
    }
  }
  return out;
}

// An icosphere with vertex 3 (the antipode of vertex 0) moved onto vertex 0: one closed surface
// folded so that two vertices touch; welding them would pinch the surface there.
PolygonSoup folded_sphere() {
  PolygonSoup s = soup_of_mesh(test::icosphere(2));
  s.positions[3] = s.positions[0];
  return s;
}

// An icosphere with a vertex b two edges from vertex 0 moved onto vertex 0: welding them would
// give the edges to their common neighbours four faces.
PolygonSoup folded_sphere_near() {
  PolygonSoup s = soup_of_mesh(test::icosphere(2));
  const std::set<std::int32_t> n0 = neighbours(s, 0);
  std::int32_t b = -1;
  for (const std::int32_t y : n0) {
    for (const std::int32_t z : neighbours(s, y)) {
      if (b < 0 && z != 0 && !n0.count(z)) b = z;
    }
  }
  EXPECT_GE(b, 0);
  s.positions[b] = s.positions[0];
  return s;
}

// Writes the soup as an OBJ file in the test's temp folder.
std::string write_obj(const std::string& name, const PolygonSoup& s) {
  std::string text;
  char line[200];
  for (const auto& p : s.positions) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    text += line;
  }
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    text += "f";
    for (std::int64_t k = 0; k < s.face_size(f); ++k) {
      text += " " + std::to_string(s.face_begin(f)[k] + 1);
    }
    text += "\n";
  }
  return test::write_temp(name, text);
}

// `check --json` and meshcheck.py's verdicts on a file.
std::pair<bool, bool> verdicts(const std::string& path) {
  const auto ours = nlohmann::json::parse(run_cli("check --json " + q(path)).out);
  const auto ref = nlohmann::json::parse(run_shell("/usr/bin/python3 " +
                                                   q(shared_dir() + "/tools/meshcheck.py") +
                                                   " --json " + q(path) + " 2>/dev/null")
                                             .out);
  return {ours["usable"].get<bool>(), ref["usable"].get<bool>()};
}

TEST(WeldGuard, TouchingVerticesOfOneSurfaceStayApart) {
  for (const bool near : {false, true}) {
    SCOPED_TRACE(near ? "two edges apart" : "antipodes");
    const PolygonSoup s = near ? folded_sphere_near() : folded_sphere();
    const PrepareResult r = prepare(s);
    EXPECT_TRUE(r.before.usable()) << r.before.problems.front().message;
    EXPECT_EQ(r.before.duplicate_positions.count, 1);
    EXPECT_TRUE(r.input_usable()) << r.after.problems.front().message;
    EXPECT_EQ(r.soup.positions, s.positions);
    EXPECT_EQ(r.soup.indices, s.indices);
    EXPECT_EQ(note(r.fixes, "weld").count, -1);  // nothing welded
    const FixNote left = note(r.fixes, "weld_left");
    EXPECT_EQ(left.count, 1);
    EXPECT_NE(left.message.find("kept apart"), std::string::npos) << left.message;
    EXPECT_NE(left.message.find(near ? "on an edge of more than two faces at 1" : "pinched at 1"),
              std::string::npos)
        << left.message;
  }
}

TEST(WeldGuard, CheckAgreesWithMeshcheckOnTouchingVertices) {
  for (const bool near : {false, true}) {
    SCOPED_TRACE(near ? "two edges apart" : "antipodes");
    const std::string path = write_obj(near ? "folded_near.obj" : "folded.obj",
                                       near ? folded_sphere_near() : folded_sphere());
    const auto [ours, ref] = verdicts(path);
    EXPECT_TRUE(ours);
    EXPECT_TRUE(ref);
    EXPECT_EQ(run_cli("check " + q(path)).code, 0);
  }
}

TEST(WeldGuard, TwoSurfacesTouchingAtAPointAreNotPinched) {
  // Two tetrahedra with vertices of their own; vertex 4 of the second sits on vertex 0.
  const PolygonSoup s = soup_of(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {4, 6, 5}, {4, 5, 7}, {4, 7, 6}, {5, 6, 7}});
  const PrepareResult r = prepare(s);
  EXPECT_EQ(r.after.nonmanifold_vertices.count, 0);
  EXPECT_EQ(r.after.components, 2);
  EXPECT_EQ(r.after.problems.front().code, ErrorCode::Components);
  EXPECT_EQ(note(r.fixes, "weld_left").count, 1);
  const PrepareResult kept = prepare(s, {.largest_component = true});
  EXPECT_TRUE(kept.usable());
  EXPECT_EQ(kept.soup.face_count(), 4);
}

TEST(WeldGuard, ASeamOfDuplicatedVerticesIsWelded) {
  const PolygonSoup closed = soup_of_mesh(test::icosphere(2));
  const PolygonSoup soup = unshared(closed);
  const PrepareResult r = prepare(soup);
  EXPECT_FALSE(r.before.usable());
  EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
  EXPECT_EQ(r.soup.vertex_count(), closed.vertex_count());
  EXPECT_EQ(note(r.fixes, "weld").count, soup.vertex_count() - closed.vertex_count());
  EXPECT_EQ(note(r.fixes, "weld_left").count, -1);
}

TEST(WeldGuard, ASoupOfAFoldedSurfaceIsWeldedOneVertexPerSheet) {
  // The seams close, but the point where the surface touches itself keeps one vertex per sheet.
  // (Not so where the two vertices also share neighbours, folded_sphere_near(): the seams there
  // run along edges of four faces, which no rule on positions alone pairs up; docs/repair.md.)
  {
    const PolygonSoup folded = folded_sphere();
    const PrepareResult r = prepare(unshared(folded));
    EXPECT_TRUE(r.usable()) << r.after.problems.front().message;
    EXPECT_EQ(r.soup.vertex_count(), folded.vertex_count());
    EXPECT_EQ(r.soup.face_count(), folded.face_count());
    const FixNote left = note(r.fixes, "weld_left");
    EXPECT_EQ(left.count, 1);
    EXPECT_NE(left.message.find("one vertex per sheet"), std::string::npos) << left.message;
  }
}

TEST(WeldGuard, AMeshNonManifoldAsReadIsWeldedAsBefore) {
  // Vertex 0 is pinched before any weld (two tetrahedra sharing it); vertex 7 duplicates it.
  // Welding 7 into 0 adds a third fan: not the weld's doing, so it welds, and the pinch is left
  // to --split-nonmanifold.
  const PolygonSoup s = soup_of({{0, 0, 0},
                                 {1, 0, 0},
                                 {0, 1, 0},
                                 {0, 0, 1},
                                 {-1, 0, 0},
                                 {0, -1, 0},
                                 {0, 0, -1},
                                 {0, 0, 0},
                                 {2, 2, 2},
                                 {2, 3, 2}},
                                {{0, 2, 1},
                                 {0, 1, 3},
                                 {0, 3, 2},
                                 {1, 2, 3},
                                 {0, 5, 4},
                                 {0, 4, 6},
                                 {0, 6, 5},
                                 {4, 5, 6},
                                 {7, 8, 9},
                                 {7, 9, 8}});
  const PrepareResult r = prepare(s);
  EXPECT_EQ(note(r.fixes, "weld").count, 1);
  EXPECT_EQ(note(r.fixes, "weld_left").count, -1);
}

}  // namespace
}  // namespace spheremorph
