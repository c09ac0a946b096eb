// Tests of check_merged_mesh: merged meshes built by hand pass, and each kind of corruption
// fails with the check that catches it named first.
#include "spheremorph/overlay/merged_check.h"

#include <gtest/gtest.h>

#include <string>

#include "overlay_cases.h"

namespace spheremorph::test {
namespace {

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// An icosphere as both A and B (B in another frame: scaled and moved), merged with itself.
struct IdentityCase {
  SphereCase A = icosphere_case(2);
  SphereCase B = with_shape(A, {2, 2, 2}, {1, -3, 0.5});
  MergedMesh M = identity_merged(A, B);
};

/// Drops face f (and its cell ids).
void remove_face(MergedMesh& M, Eigen::Index f) {
  const Eigen::Index m = M.F.rows();
  M.F.row(f) = M.F.row(m - 1);
  M.F.conservativeResize(m - 1, 3);
  M.cell_face_a[static_cast<std::size_t>(f)] = M.cell_face_a.back();
  M.cell_face_b[static_cast<std::size_t>(f)] = M.cell_face_b.back();
  M.cell_face_a.pop_back();
  M.cell_face_b.pop_back();
}

/// Appends a copy of face f (and its cell ids).
void duplicate_face(MergedMesh& M, Eigen::Index f) {
  const Eigen::Index m = M.F.rows();
  M.F.conservativeResize(m + 1, 3);
  M.F.row(m) = M.F.row(f);
  M.cell_face_a.push_back(M.cell_face_a[static_cast<std::size_t>(f)]);
  M.cell_face_b.push_back(M.cell_face_b[static_cast<std::size_t>(f)]);
}

/// Two copies of M side by side (vertex ids of the second shifted): two spheres.
MergedMesh doubled(const MergedMesh& M, bool share_vertex_0 = false) {
  const Eigen::Index n = M.PA.rows(), m = M.F.rows();
  MergedMesh D;
  auto stack = [](const Eigen::MatrixX3d& X) {
    Eigen::MatrixX3d Y(2 * X.rows(), 3);
    Y << X, X;
    return Y;
  };
  D.PA = stack(M.PA);
  D.PB = stack(M.PB);
  D.S = stack(M.S);
  D.bary_a = stack(M.bary_a);
  D.bary_b = stack(M.bary_b);
  D.source.resize(2 * n, 4);
  D.source << M.source, M.source;
  D.F.resize(2 * m, 3);
  Eigen::MatrixX3i second = M.F.array() + static_cast<int>(n);
  if (share_vertex_0) second = (second.array() == static_cast<int>(n)).select(0, second);
  D.F << M.F, second;
  for (auto* v : {&D.face_a, &D.face_b, &D.cell_face_a, &D.cell_face_b}) v->clear();
  for (int copy = 0; copy < 2; ++copy) {
    D.origin.insert(D.origin.end(), M.origin.begin(), M.origin.end());
    D.face_a.insert(D.face_a.end(), M.face_a.begin(), M.face_a.end());
    D.face_b.insert(D.face_b.end(), M.face_b.begin(), M.face_b.end());
    D.cell_face_a.insert(D.cell_face_a.end(), M.cell_face_a.begin(), M.cell_face_a.end());
    D.cell_face_b.insert(D.cell_face_b.end(), M.cell_face_b.begin(), M.cell_face_b.end());
  }
  return D;
}

void expect_all_topology(const MergedInvariants& r) {
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(r.connected);
  EXPECT_EQ(r.euler, 2);
  EXPECT_TRUE(r.genus0);
}

TEST(MergedCheck, IdentityMergePasses) {
  const IdentityCase c;
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.failure, "");
  expect_all_topology(r);
  EXPECT_EQ(r.bary_min_a, 0);
  EXPECT_EQ(r.bary_min_b, 0);
  EXPECT_EQ(r.bary_sum_error, 0);
  EXPECT_LE(r.surface_distance_a, 1e-15);
  EXPECT_LE(r.surface_distance_b, 1e-15);
  EXPECT_NEAR(r.sphere_area_sum_over_4pi, 1, 1e-12);
  EXPECT_EQ(r.negative_sphere_faces, 0);
  EXPECT_EQ(r.inexact_input_vertices, 0);
}

TEST(MergedCheck, RefinementWithCentralProjectionPasses) {
  // A: the octahedron with input positions on an ellipsoid-like octahedron in another frame;
  // B: the octahedron subdivided twice, so most merged vertices are inside faces or on edges of A
  // and their PA come from the central projection.
  const SphereCase A = with_shape(octahedron_case(), {3, 1, 0.5}, {10, 0, -2});
  const SphereCase B = subdivided_octahedron_case(2);
  const MergedMesh M = refinement_merged(A, B);
  const MergedInvariants r = check_merged_mesh(M, A.mesh, B.mesh);
  EXPECT_TRUE(r.ok) << r.failure;
  expect_all_topology(r);
  EXPECT_GE(r.bary_min_a, -1e-15);
  EXPECT_LE(r.surface_distance_a, 1e-14);
  EXPECT_EQ(r.inexact_input_vertices, 0);
  EXPECT_EQ(M.PA.rows(), 66);
}

TEST(MergedCheck, FlippedFaceIsNotOriented) {
  IdentityCase c;
  std::swap(c.M.F(7, 1), c.M.F(7, 2));
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.oriented);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(starts_with(r.failure, "oriented:")) << r.failure;
  EXPECT_NE(r.failure.find("3 edges"), std::string::npos) << r.failure;
  EXPECT_EQ(r.negative_sphere_faces, 1);
}

TEST(MergedCheck, RemovedFaceIsNotClosed) {
  IdentityCase c;
  remove_face(c.M, 11);
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.genus0);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.euler, 1);
  EXPECT_TRUE(starts_with(r.failure, "closed: 3 edges in only one face")) << r.failure;
}

TEST(MergedCheck, DuplicatedFaceIsNotManifold) {
  IdentityCase c;
  duplicate_face(c.M, 5);
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.genus0);
  EXPECT_TRUE(starts_with(r.failure, "manifold: 3 edges in more than two faces")) << r.failure;
}

TEST(MergedCheck, PinchedSpheresAreNotManifoldAtTheVertex) {
  const IdentityCase c;
  const MergedMesh D = doubled(c.M, /*share_vertex_0=*/true);
  const MergedInvariants r = check_merged_mesh(D, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.manifold);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(starts_with(r.failure, "manifold: vertices 0 have more than one fan")) << r.failure;
}

TEST(MergedCheck, TwoSpheresAreNotConnected) {
  const IdentityCase c;
  const MergedMesh D = doubled(c.M);
  const MergedInvariants r = check_merged_mesh(D, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.connected);
  EXPECT_FALSE(r.genus0);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.euler, 4);
  EXPECT_NEAR(r.sphere_area_sum_over_4pi, 2, 1e-12);
  EXPECT_TRUE(starts_with(r.failure, "connected: 2 components")) << r.failure;
  EXPECT_NE(r.failure.find(std::to_string(c.M.PA.rows())), std::string::npos) << r.failure;
}

TEST(MergedCheck, NegativeBarycentricCoordinateFails) {
  IdentityCase c;
  const Eigen::Index v = 9;
  // Within the tolerance: passes.
  c.M.bary_a.row(v) = c.M.bary_a.row(v) * (1 + 0.5e-12);
  for (int k = 0; k < 3; ++k) {
    if (c.M.bary_a(v, k) == 0) {
      c.M.bary_a(v, k) = -0.5e-12;
      break;
    }
  }
  MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.bary_min_a, -0.5e-12);
  // Beyond it: fails, naming the vertex.
  for (int k = 0; k < 3; ++k) {
    if (c.M.bary_a(v, k) < 0) c.M.bary_a(v, k) = -3e-12;
    if (c.M.bary_a(v, k) > 0.5) c.M.bary_a(v, k) = 1 + 3e-12;
  }
  r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.bary_min_a, -3e-12);
  EXPECT_TRUE(starts_with(r.failure, "containment: merged vertices 9 have a barycentric"))
      << r.failure;
}

TEST(MergedCheck, BarycentricSumOffOneFails) {
  IdentityCase c;
  c.M.bary_b(4, 0) += 1e-11;
  c.M.bary_b(4, 1) += 1e-11;
  c.M.bary_b(4, 2) += 1e-11;
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_NEAR(r.bary_sum_error, 3e-11, 1e-15);
  EXPECT_TRUE(starts_with(r.failure, "containment: merged vertices 4 have barycentric"))
      << r.failure;
}

TEST(MergedCheck, FaceIdOutOfRangeFails) {
  IdentityCase c;
  c.M.face_a[3] = static_cast<std::int32_t>(c.A.mesh.F.rows());
  MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(starts_with(r.failure, "containment: merged vertices 3 name a face")) << r.failure;
  c = IdentityCase();
  c.M.cell_face_b[2] = -1;
  r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(starts_with(r.failure, "containment: merged faces 2 name a cell face")) << r.failure;
}

TEST(MergedCheck, PositionOffSurfaceAFails) {
  IdentityCase c;
  const Eigen::Index v = 17;
  const double diagonal =
      (c.A.mesh.V.colwise().maxCoeff() - c.A.mesh.V.colwise().minCoeff()).norm();
  // The icosphere is the unit sphere: the radial direction is the vertex's normal.
  c.M.PA.row(v) += 1e-6 * diagonal * c.A.S.row(v);
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.surface_distance_a, 0.9e-6);
  EXPECT_LT(r.surface_distance_a, 1.01e-6);
  EXPECT_LE(r.surface_distance_b, 1e-15);
  EXPECT_TRUE(starts_with(r.failure, "surface distance A:")) << r.failure;
  EXPECT_EQ(r.inexact_input_vertices, 1);
}

TEST(MergedCheck, PositionOffSurfaceBFails) {
  IdentityCase c;
  const double diagonal =
      (c.B.mesh.V.colwise().maxCoeff() - c.B.mesh.V.colwise().minCoeff()).norm();
  c.M.PB.row(30) -= 1e-6 * diagonal * c.B.S.row(30);
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.surface_distance_b, 0.9e-6);
  EXPECT_TRUE(starts_with(r.failure, "surface distance B:")) << r.failure;
}

TEST(MergedCheck, PositionMustMatchItsCoordinates) {
  // PA stays the vertex (on the surface, exact) but its coordinates say the middle of an edge.
  IdentityCase c;
  const Eigen::Index v = 20;
  const std::int32_t f = c.M.face_a[v];
  for (int k = 0; k < 3; ++k) c.M.bary_a(v, k) = c.A.mesh.F(f, k) == v ? 0.5 : 0;
  c.M.bary_a(v, c.A.mesh.F(f, 0) == v ? 1 : 0) = 0.5;
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_LE(r.surface_distance_a, 1e-15);
  EXPECT_EQ(r.inexact_input_vertices, 0);
  EXPECT_TRUE(starts_with(r.failure, "positions: PA of merged vertex 20")) << r.failure;
}

TEST(MergedCheck, InputVertexMovedByRoundingIsInexact) {
  IdentityCase c;
  c.M.PB(12, 0) = std::nextafter(c.M.PB(12, 0), 10.0);
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.inexact_input_vertices, 1);
  EXPECT_LE(r.surface_distance_b, 1e-9);
  EXPECT_TRUE(starts_with(r.failure, "inexact input vertices: merged vertices 12")) << r.failure;
}

TEST(MergedCheck, SphereAreaOffFourPiFails) {
  // The southern hemisphere of the sphere positions mirrored onto the northern: the faces there
  // turn clockwise, the map covers the sphere zero times and the signed areas sum to 0.
  IdentityCase c;
  for (Eigen::Index v = 0; v < c.M.S.rows(); ++v) c.M.S(v, 2) = std::fabs(c.M.S(v, 2));
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  expect_all_topology(r);
  EXPECT_GT(r.negative_sphere_faces, 0);
  EXPECT_NEAR(r.sphere_area_sum_over_4pi, 0, 1e-9);
  EXPECT_TRUE(starts_with(r.failure, "sphere area:")) << r.failure;
}

TEST(MergedCheck, SourceIdsMustFitTheOrigin) {
  IdentityCase c;
  c.M.origin[6] = MergedOrigin::Crossing;  // (6, -1, 6, -1) is not a pair of edges
  const MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(starts_with(r.failure, "origins: merged vertices 6")) << r.failure;
}

TEST(MergedCheck, SizesAndIndicesAreCheckedFirst) {
  IdentityCase c;
  c.M.face_b.pop_back();
  MergedInvariants r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(starts_with(r.failure, "sizes: face_b has")) << r.failure;
  c = IdentityCase();
  c.M.F(3, 1) = static_cast<int>(c.M.PA.rows());
  r = check_merged_mesh(c.M, c.A.mesh, c.B.mesh);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(starts_with(r.failure, "face indices: faces 3")) << r.failure;
}

TEST(MergedCheck, ManyBlocks) {
  // A 327,680-face identity merge: the blocked passes over several blocks, end to end.
  const SphereCase A = icosphere_case(7);
  const MergedMesh M = identity_merged(A, A);
  ASSERT_EQ(M.F.rows(), 20 * 16384);
  const MergedInvariants r = check_merged_mesh(M, A.mesh, A.mesh);
  EXPECT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.euler, 2);
}

}  // namespace
}  // namespace spheremorph::test
