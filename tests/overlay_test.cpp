// Tests of overlay_sphere_maps on constructed spherical meshes: identical meshes, a generic
// rotation (crossings everywhere), every degenerate configuration the overlay must handle
// exactly (a vertex on an edge, coincident vertices, overlapping edges, all at once), very
// unequal sizes, random meshes in both orders, a shape other than the sphere (central
// projection), and the face budget.
//
// Each case asserts the merged-mesh invariants (check_merged_mesh) and the counts that follow
// from the construction, and checks the crossings against a brute-force search over all pairs of
// edges with the exact predicates.
#include "spheremorph/overlay/overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include "overlay_cases.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/overlay/merged_check.h"

namespace spheremorph::test {
namespace {

Overlay run_overlay(const SphereCase& A, const SphereCase& B, const OverlayOptions& options = {}) {
  return overlay_sphere_maps(A.mesh, A.S, B.mesh, B.S, options);
}

std::int64_t count_origin(const MergedMesh& M, MergedOrigin origin) {
  return std::count(M.origin.begin(), M.origin.end(), origin);
}

double diagonal(const Eigen::MatrixX3d& V) {
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

/// Distance of p from the segment p0-p1.
double segment_distance(const Eigen::RowVector3d& p, const Eigen::RowVector3d& p0,
                        const Eigen::RowVector3d& p1) {
  const Eigen::RowVector3d d = p1 - p0;
  const double t = std::clamp((p - p0).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (p0 + t * d)).norm();
}

/// Everything that must hold for any overlay of A and B: the invariants, the counts that follow
/// from the stats (vertices, faces, cells from the edge pieces), the origins of the merged
/// vertices, and the crossings (each on an edge of A and an edge of B, in both input shapes, and
/// the same set as the brute-force search).
void expect_valid_overlay(const Overlay& o, const SphereCase& A, const SphereCase& B) {
  const MergedMesh& M = o.merged;
  const OverlayStats& s = o.stats;
  const MergedInvariants inv = check_merged_mesh(M, A.mesh, B.mesh);
  ASSERT_TRUE(inv.ok) << inv.failure;  // the rest indexes by the source ids it validated
  EXPECT_EQ(inv.negative_sphere_faces, 0);

  const std::int64_t na = A.S.rows(), nb = B.S.rows();
  const std::int64_t ea = static_cast<std::int64_t>(edges_of(A.mesh.F).size());
  const std::int64_t eb = static_cast<std::int64_t>(edges_of(B.mesh.F).size());
  const std::int64_t V = M.vertex_count(), F = M.face_count();
  const std::int64_t K = count_origin(M, MergedOrigin::Crossing);
  EXPECT_EQ(s.actual.vertices, V);
  EXPECT_EQ(s.actual.faces, F);
  EXPECT_EQ(s.actual.crossings, K);
  const OverlaySize predicted = predict_overlay_size(A.mesh.F, A.S, B.mesh.F, B.S);
  EXPECT_EQ(s.predicted.crossings, predicted.crossings);
  EXPECT_EQ(s.predicted.faces, predicted.faces);
  EXPECT_EQ(V, na + nb - s.coincident_vertices + K);
  EXPECT_EQ(F, 2 * V - 4);
  EXPECT_EQ(count_origin(M, MergedOrigin::VertexAB), s.coincident_vertices);
  // Edge pieces: each edge of A is cut by the crossings and the vertices of B inside it, each edge
  // of B likewise; shared pieces count once. The cells are the faces of that graph (Euler), so
  // their number follows; fanning a cell of c corners gives c - 2 triangles.
  const std::int64_t pieces =
      ea + eb + 2 * K + s.b_on_a_edges + s.a_on_b_edges - s.overlapping_pieces;
  EXPECT_EQ(s.cells, 2 - V + pieces);
  EXPECT_GE(s.max_cell_corners, 3);
  EXPECT_LE(s.max_cell_corners, 6);
  EXPECT_LE(s.cells, F);

  // Every vertex of A appears exactly once (as VertexA or VertexAB), every vertex of B too, with
  // its own sphere point.
  std::vector<int> seen_a(static_cast<std::size_t>(na), 0), seen_b(static_cast<std::size_t>(nb), 0);
  std::set<std::pair<Edge, Edge>> crossings;
  const std::vector<Edge> edges_a = edges_of(A.mesh.F), edges_b = edges_of(B.mesh.F);
  const double diag_a = diagonal(A.mesh.V), diag_b = diagonal(B.mesh.V);
  double worst_a = 0, worst_b = 0;
  for (Eigen::Index v = 0; v < V; ++v) {
    const auto src = M.source.row(v);
    switch (M.origin[static_cast<std::size_t>(v)]) {
      case MergedOrigin::VertexA:
        ++seen_a[static_cast<std::size_t>(src(0))];
        EXPECT_EQ(M.S.row(v), A.S.row(src(0))) << "merged vertex " << v;
        break;
      case MergedOrigin::VertexB:
        ++seen_b[static_cast<std::size_t>(src(2))];
        EXPECT_EQ(M.S.row(v), B.S.row(src(2))) << "merged vertex " << v;
        break;
      case MergedOrigin::VertexAB:
        ++seen_a[static_cast<std::size_t>(src(0))];
        ++seen_b[static_cast<std::size_t>(src(2))];
        break;
      case MergedOrigin::Crossing: {
        const Edge a = edge_key(src(0), src(1)), b = edge_key(src(2), src(3));
        EXPECT_TRUE(std::binary_search(edges_a.begin(), edges_a.end(), a)) << "merged vertex " << v;
        EXPECT_TRUE(std::binary_search(edges_b.begin(), edges_b.end(), b)) << "merged vertex " << v;
        EXPECT_TRUE(crossings.insert({a, b}).second) << "crossing listed twice: vertex " << v;
        // A crossing lies on its edge of A on surface A and on its edge of B on surface B.
        worst_a = std::max(
            worst_a,
            segment_distance(M.PA.row(v), A.mesh.V.row(src(0)), A.mesh.V.row(src(1))) / diag_a);
        worst_b = std::max(
            worst_b,
            segment_distance(M.PB.row(v), B.mesh.V.row(src(2)), B.mesh.V.row(src(3))) / diag_b);
        break;
      }
    }
  }
  EXPECT_LE(worst_a, 1e-9);
  EXPECT_LE(worst_b, 1e-9);
  EXPECT_EQ(std::count(seen_a.begin(), seen_a.end(), 1), na);
  EXPECT_EQ(std::count(seen_b.begin(), seen_b.end(), 1), nb);
  if (ea * eb <= 4'000'000) {
    const auto expected = brute_force_crossings(A, B);
    EXPECT_EQ(static_cast<std::int64_t>(expected.size()), K);
    EXPECT_TRUE(crossings == expected) << "the crossings differ from the brute-force search";
  }
}

/// The degenerate counts of a construction.
struct Degenerate {
  std::int64_t coincident = 0, b_on_a = 0, a_on_b = 0, overlapping = 0;
};

void expect_degenerate(const OverlayStats& s, const Degenerate& d) {
  EXPECT_EQ(s.coincident_vertices, d.coincident);
  EXPECT_EQ(s.b_on_a_edges, d.b_on_a);
  EXPECT_EQ(s.a_on_b_edges, d.a_on_b);
  EXPECT_EQ(s.overlapping_pieces, d.overlapping);
}

/// overlay(A, B) and overlay(B, A) describe the same subdivision of the sphere.
void expect_symmetric(const Overlay& ab, const Overlay& ba) {
  EXPECT_EQ(ab.merged.vertex_count(), ba.merged.vertex_count());
  EXPECT_EQ(ab.merged.face_count(), ba.merged.face_count());
  EXPECT_EQ(ab.stats.actual.crossings, ba.stats.actual.crossings);
  EXPECT_EQ(ab.stats.coincident_vertices, ba.stats.coincident_vertices);
  EXPECT_EQ(ab.stats.b_on_a_edges, ba.stats.a_on_b_edges);
  EXPECT_EQ(ab.stats.a_on_b_edges, ba.stats.b_on_a_edges);
  EXPECT_EQ(ab.stats.overlapping_pieces, ba.stats.overlapping_pieces);
  EXPECT_EQ(ab.stats.cells, ba.stats.cells);
}

/// Both orders, each valid, and symmetric; returns overlay(A, B).
Overlay expect_both_orders(const SphereCase& A, const SphereCase& B) {
  Overlay ab = run_overlay(A, B);
  expect_valid_overlay(ab, A, B);
  const Overlay ba = run_overlay(B, A);
  expect_valid_overlay(ba, B, A);
  expect_symmetric(ab, ba);
  return ab;
}

/// A = B: the merged mesh is A itself.
void expect_identity(const SphereCase& A) {
  const Overlay o = run_overlay(A, A);
  expect_valid_overlay(o, A, A);
  const MergedMesh& M = o.merged;
  ASSERT_EQ(M.vertex_count(), A.S.rows());
  ASSERT_EQ(M.face_count(), A.mesh.F.rows());
  EXPECT_EQ(count_origin(M, MergedOrigin::VertexAB), A.S.rows());
  EXPECT_EQ(o.stats.actual.crossings, 0);
  expect_degenerate(o.stats,
                    {A.S.rows(), 0, 0, static_cast<std::int64_t>(edges_of(A.mesh.F).size())});
  EXPECT_EQ(o.stats.cells, A.mesh.F.rows());
  EXPECT_EQ(o.stats.max_cell_corners, 3);
  // Every merged vertex is its input vertex, exactly, and the faces are A's faces.
  std::set<std::array<int, 3>> faces;
  auto canonical = [](int a, int b, int c) {
    // The rotation starting at the smallest id (orientation kept).
    if (b < a && b < c) return std::array<int, 3>{b, c, a};
    if (c < a && c < b) return std::array<int, 3>{c, a, b};
    return std::array<int, 3>{a, b, c};
  };
  for (Eigen::Index f = 0; f < A.mesh.F.rows(); ++f) {
    faces.insert(canonical(A.mesh.F(f, 0), A.mesh.F(f, 1), A.mesh.F(f, 2)));
  }
  for (Eigen::Index v = 0; v < M.vertex_count(); ++v) {
    EXPECT_EQ(M.source(v, 0), M.source(v, 2));
    EXPECT_EQ(M.PA.row(v), A.mesh.V.row(M.source(v, 0))) << "merged vertex " << v;
    EXPECT_EQ(M.PB.row(v), A.mesh.V.row(M.source(v, 2))) << "merged vertex " << v;
  }
  for (Eigen::Index f = 0; f < M.face_count(); ++f) {
    const auto id = [&](int k) { return M.source(M.F(f, k), 0); };
    EXPECT_EQ(faces.count(canonical(id(0), id(1), id(2))), 1u) << "merged face " << f;
  }
}

TEST(Overlay, IdenticalIcospheres) { expect_identity(icosphere_case(2)); }

TEST(Overlay, IdenticalIrregularMeshes) { expect_identity(perturbed_icosphere_case(2, 0.2, 7)); }

TEST(Overlay, IdenticalMapsOfDifferentShapes) {
  // Same faces and map, A on an ellipsoid and B on a moved, scaled sphere: still A's topology,
  // input positions carried over exactly.
  const SphereCase S = icosphere_case(2);
  const SphereCase A = with_shape(S, {2, 1, 0.5}, {0, 0, 0});
  const SphereCase B = with_shape(S, {3, 3, 3}, {1, 2, 3});
  const Overlay o = run_overlay(A, B);
  expect_valid_overlay(o, A, B);
  EXPECT_EQ(o.merged.vertex_count(), S.S.rows());
  EXPECT_EQ(o.stats.actual.crossings, 0);
  for (Eigen::Index v = 0; v < o.merged.vertex_count(); ++v) {
    EXPECT_EQ(o.merged.PB.row(v), B.mesh.V.row(o.merged.source(v, 2)));
  }
}

TEST(Overlay, RotatedCopyCrossesEverywhere) {
  const SphereCase A = icosphere_case(2);
  const SphereCase B = icosphere_case(2, generic_rotation());
  const Overlay o = expect_both_orders(A, B);
  const std::int64_t n = A.S.rows();
  EXPECT_GT(o.stats.actual.crossings, n);  // several crossings per vertex
  expect_degenerate(o.stats, {});
  EXPECT_EQ(o.merged.vertex_count(), 2 * n + o.stats.actual.crossings);
  // Crossings everywhere: every face of A is cut by some edge of B.
  std::vector<int> cells_per_face(static_cast<std::size_t>(A.mesh.F.rows()), 0);
  for (const std::int32_t f : o.merged.cell_face_a) ++cells_per_face[static_cast<std::size_t>(f)];
  for (std::size_t f = 0; f < cells_per_face.size(); ++f) {
    EXPECT_GT(cells_per_face[f], 1) << "face " << f << " of A is not cut";
  }
}

// Slivers (merged faces with a corner under 1 degree on the sphere) are counted as the test counts
// them: none when the maps coincide, many when B is A turned by a hair (every vertex of B sits
// next to one of A, so the cells there are thin).
TEST(Overlay, SliversAreCountedOnTheSphere) {
  const auto slivers = [](const MergedMesh& m) {
    std::int64_t n = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      double smallest = 180;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = m.S.row(m.F(f, k)), a = m.S.row(m.F(f, (k + 1) % 3)),
                              b = m.S.row(m.F(f, (k + 2) % 3));
        const Eigen::Vector3d u = (a - p).normalized(), w = (b - p).normalized();
        smallest =
            std::min(smallest, std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180 / std::numbers::pi);
      }
      n += smallest < 1;
    }
    return n;
  };
  const SphereCase A = icosphere_case(2);
  const Overlay same = run_overlay(A, A);
  EXPECT_EQ(same.stats.sliver_faces, 0);
  const Overlay turned = run_overlay(A, icosphere_case(2, rotation({0.3, -0.5, 0.81}, 1e-3)));
  EXPECT_GT(turned.stats.sliver_faces, turned.merged.face_count() / 10);
  EXPECT_EQ(turned.stats.sliver_faces, slivers(turned.merged));
  const Overlay generic = run_overlay(A, icosphere_case(2, generic_rotation()));
  EXPECT_EQ(generic.stats.sliver_faces, slivers(generic.merged));
  EXPECT_LT(generic.stats.sliver_faces, turned.stats.sliver_faces);
}

TEST(Overlay, RotatedCopyOnAnotherShape) {
  // The central projection: every merged vertex must land on A's ellipsoid and B's moved sphere
  // (check_merged_mesh measures both), crossings on the input edges.
  const SphereCase S = icosphere_case(2);
  const SphereCase A = with_shape(S, {2, 1, 0.5}, {0.3, -1, 0});
  const SphereCase B = with_shape(icosphere_case(2, generic_rotation()), {0.5, 0.5, 4}, {7, 7, 7});
  expect_both_orders(A, B);
}

TEST(Overlay, VertexOfBOnAnEdgeOfA) {
  const SphereCase A = octahedron_case();
  const Eigen::RowVector3d on_edge = Eigen::RowVector3d(1, 1, 0).normalized();
  ASSERT_EQ(on_edge(2), 0);
  const SphereCase B = with_vertex_at(perturbed_icosphere_case(1, 0.15, 3), 5, on_edge, 0.4);
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {0, 1, 0, 0});
  EXPECT_EQ(o.merged.vertex_count(), 6 + B.S.rows() + o.stats.actual.crossings);
}

TEST(Overlay, VertexOfBAtAVertexOfA) {
  const SphereCase A = octahedron_case();
  const SphereCase B =
      with_vertex_at(perturbed_icosphere_case(1, 0.15, 4), 2, Eigen::RowVector3d(1, 0, 0), 0.9);
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {1, 0, 0, 0});
  EXPECT_EQ(count_origin(o.merged, MergedOrigin::VertexAB), 1);
  EXPECT_EQ(o.merged.vertex_count(), 6 + B.S.rows() - 1 + o.stats.actual.crossings);
}

TEST(Overlay, EdgeOfBOverlapsPartOfAnEdgeOfA) {
  // Two adjacent vertices of B on the arc of A from (1,0,0) to (0,1,0), at about 27° and 63°:
  // their edge is one piece of A's edge, and both lie inside that edge.
  const SphereCase A = octahedron_case();
  const SphereCase base = perturbed_icosphere_case(1, 0.15, 5);
  const Eigen::Index v = base.mesh.F(0, 0), w = base.mesh.F(0, 1);
  const SphereCase B = with_edge_on_equator(base, v, w, std::atan(1.0));
  ASSERT_EQ(B.S(v, 2), 0);
  ASSERT_EQ(B.S(w, 2), 0);
  ASSERT_GT(B.S(v, 0), 0);
  ASSERT_GT(B.S(v, 1), 0);
  ASSERT_GT(B.S(w, 0), 0);
  ASSERT_GT(B.S(w, 1), 0);
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {0, 2, 0, 1});
}

TEST(Overlay, RefinementOnVerticesAndEdgesAtOnce) {
  // B = the octahedron subdivided once: all six vertices of A, a vertex inside each edge of A,
  // and each edge of A covered by two edges of B. The merged mesh is B.
  const SphereCase A = octahedron_case();
  const SphereCase B = subdivided_octahedron_case(1);
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {6, 12, 0, 24});
  EXPECT_EQ(o.stats.actual.crossings, 0);
  EXPECT_EQ(o.merged.vertex_count(), 18);
  EXPECT_EQ(o.merged.face_count(), 32);
  EXPECT_EQ(o.stats.max_cell_corners, 3);
  const Overlay ba = run_overlay(B, A);
  expect_degenerate(ba.stats, {6, 0, 12, 24});
}

TEST(Overlay, RefinementOnAnotherShape) {
  // The same refinement with A on a box-like octahedron: the central projection puts B's edge
  // vertices on A's edges (t = 0 is exactly surface A).
  const SphereCase A = with_shape(octahedron_case(), {3, 1, 0.5}, {10, 0, -2});
  const SphereCase B = subdivided_octahedron_case(2);
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {6, 36, 0, 48});
  EXPECT_EQ(o.merged.vertex_count(), B.S.rows());
  EXPECT_EQ(o.merged.face_count(), B.mesh.F.rows());
  // The hand-built merged mesh of the same pair: the same positions on A for the same B vertex.
  const MergedMesh expected = refinement_merged(A, B);
  std::map<int, Eigen::RowVector3d> pa;
  for (Eigen::Index v = 0; v < o.merged.vertex_count(); ++v)
    pa[o.merged.source(v, 2)] = o.merged.PA.row(v);
  const double diag = diagonal(A.mesh.V);
  for (Eigen::Index v = 0; v < expected.vertex_count(); ++v) {
    EXPECT_LE((pa.at(static_cast<int>(v)) - expected.PA.row(v)).norm() / diag, 1e-14)
        << "vertex " << v << " of B";
  }
}

TEST(Overlay, OctahedronAgainstOctahedronTurned45Degrees) {
  // The poles coincide, each equator vertex of one lies inside an equator edge of the other, the
  // equator is 8 overlapping pieces, and the meridians meet only at the poles: no crossing.
  const SphereCase A = octahedron_case();
  const SphereCase B = octahedron_45_case();
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {2, 4, 4, 8});
  EXPECT_EQ(o.stats.actual.crossings, 0);
  EXPECT_EQ(o.merged.vertex_count(), 10);
  EXPECT_EQ(o.merged.face_count(), 16);
  EXPECT_EQ(o.stats.cells, 16);
}

TEST(Overlay, TetrahedronAgainstFineIcosphere) {
  // Very unequal sizes: hundreds of vertices of B inside each face of A.
  const SphereCase A = tetrahedron_case();
  const SphereCase B = icosphere_case(4, generic_rotation());
  const Overlay o = expect_both_orders(A, B);
  expect_degenerate(o.stats, {});
  EXPECT_GT(o.stats.actual.crossings, 0);
  std::vector<int> b_in_face(4, 0);
  for (Eigen::Index v = 0; v < o.merged.vertex_count(); ++v) {
    if (o.merged.origin[static_cast<std::size_t>(v)] == MergedOrigin::VertexB) {
      ++b_in_face[static_cast<std::size_t>(o.merged.face_a[static_cast<std::size_t>(v)])];
    }
  }
  for (const int k : b_in_face) EXPECT_GT(k, 400);
}

TEST(Overlay, RandomMeshesBothOrders) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SphereCase A = perturbed_icosphere_case(1 + static_cast<int>(seed % 2), 0.2, seed);
    const SphereCase B =
        perturbed_icosphere_case(2, 0.2, 100 + seed);  // same icosphere, other perturbation
    const Overlay o = expect_both_orders(A, B);
    EXPECT_GT(o.stats.actual.crossings, 0);
  }
}

TEST(Overlay, CrossingCountNearThePrediction) {
  // Poincaré's formula is the mean over rotations of B: one generic rotation of two even maps
  // lands within a few percent of it (1.009 and 1.007 for levels 2 and 3, 2026-12-24);
  // within 10%.
  // The counts' estimate, 6.6 sqrt(nA nB), is that of such even maps: within a factor of 2.
  for (const int level : {2, 3}) {
    const SphereCase A = icosphere_case(level);
    const SphereCase B = icosphere_case(3, generic_rotation());
    const Overlay o = run_overlay(A, B);
    expect_valid_overlay(o, A, B);
    const auto actual = static_cast<double>(o.stats.actual.crossings);
    const double ratio = actual / static_cast<double>(o.stats.predicted.crossings);
    std::printf("level %d: K / expected %.4f\n", level, ratio);
    EXPECT_GT(ratio, 0.9) << "level " << level;
    EXPECT_LT(ratio, 1.1) << "level " << level;
    const double counts =
        actual / static_cast<double>(predict_overlay_size(A.S.rows(), B.S.rows()).crossings);
    EXPECT_GT(counts, 0.5) << "level " << level;
    EXPECT_LT(counts, 2.0) << "level " << level;
  }
}

TEST(Overlay, PredictionFollowsTheMapsNotTheCounts) {
  // The same meshes, one map projected again from the point (0, 0, -0.7) inside the sphere (its
  // faces crowd towards the north pole and spread in the south, its edges shorter in all): the
  // pair crosses less, by more than 8%; the maps' prediction follows (within 10%), the counts'
  // cannot.
  const Mesh ico = icosphere(3);
  Eigen::MatrixX3d crowded = ico.V;
  for (Eigen::Index v = 0; v < crowded.rows(); ++v) {
    crowded.row(v) = (ico.V.row(v) + Eigen::RowVector3d(0, 0, 0.7)).normalized();
  }
  const SphereCase A = sphere_case(ico.F, crowded);
  const SphereCase B = icosphere_case(3, generic_rotation());
  const Overlay even = run_overlay(icosphere_case(3), B);
  const Overlay o = run_overlay(A, B);
  expect_valid_overlay(o, A, B);
  ASSERT_LT(o.stats.actual.crossings, even.stats.actual.crossings * 92 / 100)
      << "the crowded map must cross less for this test";
  const double ratio = static_cast<double>(o.stats.actual.crossings) /
                       static_cast<double>(o.stats.predicted.crossings);
  EXPECT_GT(ratio, 0.9) << o.stats.predicted.crossings;
  EXPECT_LT(ratio, 1.1) << o.stats.predicted.crossings;
  EXPECT_LT(o.stats.predicted.crossings, even.stats.predicted.crossings * 92 / 100)
      << even.stats.predicted.crossings;
}

TEST(Overlay, FaceBudgetBelowThePredictionIsRefused) {
  const SphereCase A = icosphere_case(2);
  const SphereCase B = icosphere_case(2, generic_rotation());
  OverlayOptions options;
  options.max_faces = predict_overlay_size(A.S.rows(), B.S.rows()).faces - 1;
  try {
    run_overlay(A, B, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(options.max_faces)), std::string::npos)
        << e.what();
  }
  // A budget the merged mesh fits is accepted.
  options.max_faces = 100 * predict_overlay_size(A.S.rows(), B.S.rows()).faces;
  const Overlay o = run_overlay(A, B, options);
  EXPECT_LE(o.merged.face_count(), options.max_faces);
}

TEST(Overlay, FaceBudgetBelowTheExactCountIsRefusedAfterTheWalks) {
  // A budget between the prediction and the true size passes the check before the walks and
  // must be caught by the exact count after them (robustness.md R3). Two maps stretched along
  // two different axes (long thin faces across each other's) cross more often than the
  // prediction, made for even maps, expects.
  const Mesh ico = icosphere(3);
  auto stretched = [&ico](const Eigen::RowVector3d& axes) {
    Eigen::MatrixX3d S = ico.V;
    for (Eigen::Index v = 0; v < S.rows(); ++v) {
      S.row(v) = ico.V.row(v).cwiseProduct(axes).normalized();
    }
    return S;
  };
  const SphereCase A = sphere_case(ico.F, stretched({8, 1, 1}));
  const SphereCase B = sphere_case(ico.F, rotated(stretched({1, 8, 1}), generic_rotation()));
  const Overlay free = run_overlay(A, B);
  const std::int64_t predicted = predict_overlay_size(A.S.rows(), B.S.rows()).faces;
  const std::int64_t actual = free.stats.actual.faces;
  ASSERT_GT(actual, predicted) << "the pair must outgrow the counts' prediction for this test";
  OverlayOptions options;
  options.max_faces = actual - 1;
  try {
    run_overlay(A, B, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
    EXPECT_NE(std::string(e.what()).find("exactly " + std::to_string(actual) + " faces"),
              std::string::npos)
        << e.what();
  }
  options.max_faces = actual;
  EXPECT_EQ(run_overlay(A, B, options).merged.face_count(), actual);
}

TEST(Overlay, MismatchedSizesAreInvalidArguments) {
  const SphereCase A = icosphere_case(1);
  const Eigen::MatrixX3d short_map = A.S.topRows(A.S.rows() - 1);
  try {
    overlay_sphere_maps(A.mesh, short_map, A.mesh, A.S);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
  }
}

TEST(Overlay, ProgressNamesItsStagesInOrder) {
  // Small inputs may skip the walks' reports (they report every so many edges); whatever is
  // reported names a stage of the contract, with fractions in [0, 1] that never go back, and
  // the stages come in the order walk A, walk B, cells.
  const SphereCase A = icosphere_case(1);
  const SphereCase B = icosphere_case(1, generic_rotation());
  const std::vector<std::string> order = {"walk A", "walk B", "cells"};
  std::vector<std::pair<std::size_t, double>> seen;
  OverlayOptions options;
  options.progress = [&](const std::string& stage, double fraction, const std::string& note) {
    EXPECT_EQ(note, "") << "the overlay's notes are empty";
    const auto it = std::find(order.begin(), order.end(), stage);
    ASSERT_NE(it, order.end()) << "unknown stage " << stage;
    seen.emplace_back(static_cast<std::size_t>(it - order.begin()), fraction);
  };
  run_overlay(A, B, options);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), std::make_pair(std::size_t{2}, 1.0));
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].second, 0);
    EXPECT_LE(seen[i].second, 1);
    if (i > 0) {
      EXPECT_LE(seen[i - 1], seen[i]) << "report " << i;
    }
  }
}

}  // namespace
}  // namespace spheremorph::test
