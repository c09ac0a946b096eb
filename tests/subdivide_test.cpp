// Tests of subdivide_midpoint: counts, vertex and face order, orientation, usability, genus,
// area, determinism, and a million-vertex level of detail.
#include "spheremorph/core/subdivide.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <string>

#include "core/laplacian.h"
#include "helpers.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

using namespace spheremorph;
using spheremorph::test::shared_mesh;

namespace {

Mesh load(const std::string& name) { return prepare_usable_mesh(read_soup(shared_mesh(name))); }

Eigen::Vector3d face_normal(const Mesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return (b - a).cross(c - a);
}

double total_area(const Mesh& m) {
  double area = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) area += 0.5 * face_normal(m, f).norm();
  return area;
}

std::int64_t edge_count(const Mesh& m) {
  return static_cast<std::int64_t>(detail::unique_edges(m.F).size());
}

}  // namespace

TEST(Subdivide, CountsOfOneAndTwoLevels) {
  const Mesh tet = test::tetrahedron_mesh();
  const Mesh one = subdivide_midpoint(tet);
  EXPECT_EQ(one.V.rows(), 4 + 6);
  EXPECT_EQ(one.F.rows(), 16);
  const Mesh two = subdivide_midpoint(tet, 2);
  // V'' = V' + E', E' = 2E + 3F.
  EXPECT_EQ(two.V.rows(), 10 + (2 * 6 + 3 * 4));
  EXPECT_EQ(two.F.rows(), 64);
  EXPECT_EQ(two.V, subdivide_midpoint(one).V);
  EXPECT_EQ(two.F, subdivide_midpoint(one).F);
}

TEST(Subdivide, ZeroLevelsIsTheIdentityAndNegativeIsRefused) {
  const Mesh tet = test::tetrahedron_mesh();
  const Mesh same = subdivide_midpoint(tet, 0);
  EXPECT_EQ(same.V, tet.V);
  EXPECT_EQ(same.F, tet.F);
  try {
    subdivide_midpoint(tet, -1);
    ADD_FAILURE() << "no error for levels -1";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

TEST(Subdivide, BadIndexIsRefused) {
  Mesh m = test::tetrahedron_mesh();
  m.F(2, 1) = 4;
  try {
    subdivide_midpoint(m);
    ADD_FAILURE() << "no error for an index out of range";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("face 2"), std::string::npos) << e.what();
  }
}

// New vertices follow the old ones in unique_edges order, each at its edge's midpoint, and face
// f becomes 4f..4f+3: its corners a, b, c in order, then the middle triangle.
TEST(Subdivide, VertexAndFaceOrder) {
  const Mesh m = load("spot_small.obj");
  const Mesh s = subdivide_midpoint(m);
  const auto edges = detail::unique_edges(m.F);
  const Eigen::Index n = m.V.rows();
  ASSERT_EQ(s.V.rows(), n + static_cast<Eigen::Index>(edges.size()));
  EXPECT_EQ(s.V.topRows(n), m.V);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Eigen::RowVector3d mid = 0.5 * (m.V.row(edges[e][0]) + m.V.row(edges[e][1]));
    ASSERT_EQ(s.V.row(n + static_cast<Eigen::Index>(e)), mid) << "edge " << e;
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(s.F(4 * f + k, 0), m.F(f, k)) << "face " << f;
    // The middle triangle uses only new vertices.
    for (int k = 0; k < 3; ++k) ASSERT_GE(s.F(4 * f + 3, k), n) << "face " << f;
  }
}

// Every child is oriented as its parent (planar subdivision: the normals point the same way).
TEST(Subdivide, ChildrenOrientedAsTheParent) {
  const Mesh m = load("fish.obj");
  const Mesh s = subdivide_midpoint(m);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d parent = face_normal(m, f);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d child = face_normal(s, 4 * f + k);
      // Each child is the parent scaled by 1/2 about a corner (or rotated by π for the middle),
      // so its normal is a quarter of the parent's, up to rounding.
      ASSERT_GT(child.dot(parent), 0) << "face " << f << " child " << k;
      ASSERT_NEAR((4 * child - parent).norm(), 0, 1e-12 * parent.norm() + 1e-300)
          << "face " << f << " child " << k;
    }
  }
}

TEST(Subdivide, SharedMeshesStayUsableGenus0AndKeepTheirArea) {
  for (const char* name : {"spot_small.obj", "fish.obj", "goathead.obj", "bunny.obj"}) {
    SCOPED_TRACE(name);
    const Mesh m = load(name);
    const std::int64_t e = edge_count(m);
    const Mesh s = subdivide_midpoint(m, 2);
    const Mesh s1 = subdivide_midpoint(m);
    EXPECT_EQ(s1.V.rows(), m.V.rows() + e);
    EXPECT_EQ(s1.F.rows(), 4 * m.F.rows());
    EXPECT_EQ(s.F.rows(), 16 * m.F.rows());
    const ValidationReport r = validate(to_soup(s));
    EXPECT_TRUE(r.usable()) << (r.problems.empty() ? "" : r.problems[0].message);
    ASSERT_TRUE(r.genus.has_value());
    EXPECT_EQ(*r.genus, 0);
    EXPECT_EQ(r.orientation, Orientation::Outward);
    EXPECT_EQ(r.vertices - r.edges + r.faces, 2);
    EXPECT_NEAR(total_area(s), total_area(m), 1e-12 * total_area(m));
  }
}

TEST(Subdivide, Deterministic) {
  const Mesh m = load("bunny.obj");
  const Mesh a = subdivide_midpoint(m, 2);
  const Mesh b = subdivide_midpoint(m, 2);
  EXPECT_EQ(a.V, b.V);
  EXPECT_EQ(a.F, b.F);
}

// The benchmark's million-vertex level of detail: armadillo subdivided 3 times. Counts follow
// from Euler's formula for a closed genus-0 mesh (E = 3F/2, V' = V + E).
TEST(Subdivide, MillionVertexLevelOfDetail) {
  const Mesh m = load("armadillo.obj");
  ASSERT_EQ(m.V.rows(), 14587);
  const auto t0 = std::chrono::steady_clock::now();
  const Mesh s = subdivide_midpoint(m, 3);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("armadillo x3: %lld vertices, %lld faces in %.3f s\n",
              static_cast<long long>(s.V.rows()), static_cast<long long>(s.F.rows()), seconds);
  std::int64_t v = m.V.rows(), f = m.F.rows();
  for (int level = 0; level < 3; ++level) {
    v += 3 * f / 2;
    f *= 4;
  }
  EXPECT_EQ(s.V.rows(), v);
  EXPECT_EQ(s.F.rows(), f);
  EXPECT_GT(s.V.rows(), 900000);
  const ValidationReport r = validate(to_soup(s));
  EXPECT_TRUE(r.usable()) << (r.problems.empty() ? "" : r.problems[0].message);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
}
