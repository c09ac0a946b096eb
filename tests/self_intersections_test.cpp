// Tests of the intersecting face pairs (spheremorph/morph/self_intersections.h): the cases of the
// definition one by one on hand-made faces, closed meshes that have none, meshes made to have
// some, degenerate faces, the hierarchy against every pair, symmetries the exact decision must
// have, and thread counts.
#include "spheremorph/morph/self_intersections.h"

#include <gmpxx.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/morph.h"

namespace spheremorph::test {
namespace {

using Pair = std::array<std::int32_t, 2>;

Eigen::MatrixX3d positions(const std::vector<std::array<double, 3>>& p) {
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    P.row(static_cast<Eigen::Index>(i)) << p[i][0], p[i][1], p[i][2];
  }
  return P;
}

Eigen::MatrixX3i faces(const std::vector<std::array<int, 3>>& f) {
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  }
  return F;
}

/// Every intersecting pair, by testing all pairs.
std::vector<Pair> all_pairs(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P) {
  std::vector<Pair> out;
  for (std::int32_t f = 0; f < F.rows(); ++f) {
    for (std::int32_t g = f + 1; g < F.rows(); ++g) {
      if (faces_intersect(F, P, f, g)) out.push_back({f, g});
    }
  }
  return out;
}

/// Whether the two faces (given by corners) intersect, as a two-face mesh.
bool meet(const std::vector<std::array<double, 3>>& p, std::array<int, 3> f, std::array<int, 3> g) {
  const Eigen::MatrixX3i F = faces({f, g});
  const Eigen::MatrixX3d P = positions(p);
  const bool r = faces_intersect(F, P, 0, 1);
  EXPECT_EQ(self_intersections(F, P).pairs, r ? 1 : 0);
  return r;
}

// --- the cases of the definition -----------------------------------------------------------

TEST(SelfIntersections, CrossingTrianglesWithoutCommonCornersCount) {
  // Two triangles through each other, then the second moved up out of the first's reach.
  const std::vector<std::array<double, 3>> p = {{0, 0, 0},  {4, 0, 0}, {0, 4, 0},
                                                {1, 1, -1}, {1, 1, 1}, {3, 3, 0.5}};
  EXPECT_TRUE(meet(p, {0, 1, 2}, {3, 4, 5}));
  auto q = p;
  for (int i = 3; i < 6; ++i) q[static_cast<std::size_t>(i)][2] += 2.0;
  EXPECT_FALSE(meet(q, {0, 1, 2}, {3, 4, 5}));
}

TEST(SelfIntersections, TouchingWithoutCommonCornersCounts) {
  // A corner of one triangle exactly on the other's interior, on its edge, at its corner's
  // position of another index: all meet, nothing shared explains it.
  const std::vector<std::array<double, 3>> p = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 1, 0},
                                                {1, 1, 3}, {2, 1, 3}, {2, 0, 0}};
  EXPECT_TRUE(meet(p, {0, 1, 2}, {3, 4, 5}));  // corner 3 inside the triangle 0 1 2
  EXPECT_TRUE(meet(p, {0, 1, 2}, {6, 4, 5}));  // corner 6 on the edge 0 1
  auto q = p;
  q[3] = {1, 1, 1e-300};  // just above: no contact (exact, no tolerance)
  EXPECT_FALSE(meet(q, {0, 1, 2}, {3, 4, 5}));
}

TEST(SelfIntersections, FacesSharingAnEdgeCountOnlyWhenTheyFold) {
  const std::vector<std::array<double, 3>> p = {{0, 0, 0},  {2, 0, 0}, {1, 1, 0},
                                                {1, -1, 0}, {1, 2, 0}, {1, 1, 1}};
  EXPECT_FALSE(meet(p, {0, 1, 2}, {1, 0, 3}));  // flat, on both sides of the edge
  EXPECT_TRUE(meet(p, {0, 1, 2}, {1, 0, 4}));   // coplanar, same side: folded over
  EXPECT_TRUE(meet(p, {0, 1, 2}, {0, 1, 2}));   // the same triangle twice
  EXPECT_FALSE(meet(p, {0, 1, 2}, {1, 0, 5}));  // a dihedral angle, however sharp
  auto q = p;
  q[5] = {1, 1, 1e-300};  // almost folded but not quite: not counted
  EXPECT_FALSE(meet(q, {0, 1, 2}, {1, 0, 5}));
}

TEST(SelfIntersections, FacesSharingACornerCountOnlyWhenTheyMeetElsewhere) {
  const std::vector<std::array<double, 3>> p = {
      {0, 0, 0},     {2, 0, 0},      {0, 2, 0}, {-2, 0, 0}, {0, -2, 0},  // wedges in z = 0
      {0.5, 0.5, 1}, {0.5, 0.5, -1}, {2, 2, 0}, {1, 0, 0},  {-1, -1, 1}};
  EXPECT_FALSE(meet(p, {0, 1, 2}, {0, 3, 4}));  // opposite wedges of one plane
  EXPECT_FALSE(meet(p, {0, 1, 2}, {0, 2, 3}));  // (sharing the edge 0 2, flat)
  EXPECT_FALSE(meet(p, {0, 1, 2}, {0, 9, 3}));  // another plane, touching at the corner
  EXPECT_TRUE(meet(p, {0, 1, 2}, {0, 5, 6}));   // its far edge pierces the triangle
  EXPECT_TRUE(meet(p, {0, 1, 2}, {0, 7, 4}));   // coplanar wedges overlapping
  EXPECT_TRUE(meet(p, {0, 1, 2}, {0, 8, 9}));   // touching along the edge 0 1 from 0 on
}

TEST(SelfIntersections, CoincidentVerticesCountAsSharedCorners) {
  // The same pairs as above, with the second face using a second index at the common position.
  const std::vector<std::array<double, 3>> p = {{0, 0, 0},  {2, 0, 0}, {0, 2, 0},  {-2, 0, 0},
                                                {0, -2, 0}, {1, 1, 1}, {1, 1, -1}, {0, 0, 0},
                                                {2, 0, 0},  {1, 2, 0}, {1, -1, 0}};
  EXPECT_FALSE(meet(p, {0, 1, 2}, {7, 3, 4}));   // touching at one position
  EXPECT_TRUE(meet(p, {0, 1, 2}, {7, 5, 6}));    // and crossing elsewhere
  EXPECT_FALSE(meet(p, {0, 1, 2}, {8, 7, 10}));  // an edge at two positions, flat
  EXPECT_TRUE(meet(p, {0, 1, 2}, {8, 7, 9}));    // the same edge folded
  // A closed mesh whose every vertex is duplicated (each face its own three indices) has none.
  const Mesh s = icosphere(2);
  Eigen::MatrixX3d P(3 * s.F.rows(), 3);
  Eigen::MatrixX3i F(s.F.rows(), 3);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      P.row(3 * f + k) = s.V.row(s.F(f, k));
      F(f, k) = static_cast<int>(3 * f + k);
    }
  }
  EXPECT_EQ(self_intersections(F, P).pairs, 0);
  EXPECT_EQ(self_intersections(s.F, s.V).pairs, 0);
}

// --- degenerate faces ------------------------------------------------------------------------

TEST(SelfIntersections, DegenerateFacesAreTheirSegmentsAndPoints) {
  const std::vector<std::array<double, 3>> p = {{0, 0, 0}, {4, 0, 0},  {0, 4, 0}, {1, 1, 0},
                                                {2, 1, 0}, {3, 1, 0},  {1, 1, 5}, {2, 0, 0},
                                                {6, 0, 0}, {-1, 0, 0}, {9, 9, 9}};
  EXPECT_TRUE(meet(p, {0, 1, 2}, {3, 4, 5}));      // a segment lying in the triangle
  EXPECT_TRUE(meet(p, {0, 1, 2}, {3, 3, 3}));      // a point in it
  EXPECT_TRUE(meet(p, {0, 1, 2}, {6, 3, 6}));      // a segment ending in it
  EXPECT_FALSE(meet(p, {0, 1, 2}, {10, 10, 10}));  // a point away from it
  // A zero-area face on an edge of its neighbour, sharing that edge: nothing beyond it.
  EXPECT_FALSE(meet(p, {0, 1, 2}, {0, 7, 1}));
  // Sharing the corner 0 and running along the edge 0 1 from there: they meet beyond 0.
  EXPECT_TRUE(meet(p, {0, 1, 2}, {0, 7, 7}));
  // Sharing the corner 0 and leaving the triangle at once (0 between the segment's ends).
  EXPECT_FALSE(meet(p, {0, 3, 2}, {9, 0, 8}));
  // Two collinear segments sharing 0 and 7: overlapping past 7, or reaching out on both sides.
  EXPECT_TRUE(meet(p, {0, 7, 1}, {0, 7, 8}));
  EXPECT_FALSE(meet(p, {0, 7, 1}, {0, 7, 9}));
  EXPECT_FALSE(meet(p, {0, 7, 9}, {0, 7, 8}));
  // The same segment twice: all of it lies between common corners.
  EXPECT_FALSE(meet(p, {0, 1, 8}, {0, 1, 8}));
  // A face with all three corners at one point and one repeating an index never crash.
  const Eigen::MatrixX3i F = faces({{0, 0, 0}, {1, 1, 2}, {0, 1, 2}, {3, 4, 5}, {4, 4, 4}});
  const Eigen::MatrixX3d P = positions(p);
  EXPECT_EQ(self_intersections(F, P).pairs, static_cast<std::int64_t>(all_pairs(F, P).size()));
}

// --- meshes ---------------------------------------------------------------------------------

TEST(SelfIntersections, ClosedMeshesHaveNone) {
  for (int levels : {0, 1, 3}) {
    const Mesh s = icosphere(levels);
    EXPECT_EQ(self_intersections(s.F, s.V).pairs, 0) << levels;
  }
  for (const char* name : {"spot.obj", "bunny.obj"}) {
    const Mesh m = usable_mesh(name);
    const SelfIntersections r = self_intersections(m.F, m.V);
    EXPECT_EQ(r.pairs, 0) << name;
    EXPECT_TRUE(r.sample.empty());
  }
}

TEST(SelfIntersections, APokedTetrahedronHasExactlyItsThreeCrossings) {
  // Tetrahedron A (the corner x, y >= 0, z <= 0 cut by x + y - z = 6) and tetrahedron B inside it
  // whose apex pokes up through A's top face (z = 0): B's three side faces cross that face, and
  // nothing else meets.
  const Eigen::MatrixX3d P = positions({{0, 0, 0},
                                        {6, 0, 0},
                                        {0, 6, 0},
                                        {0, 0, -6},
                                        {1, 1, 2},
                                        {0.5, 0.5, -1},
                                        {2, 0.5, -1},
                                        {0.5, 2, -1}});
  const Eigen::MatrixX3i F = faces({{0, 1, 2},  // A's top face, z = 0 (outward +z)
                                    {0, 3, 1},
                                    {0, 2, 3},
                                    {1, 3, 2},
                                    {4, 5, 6},  // B's side faces
                                    {4, 6, 7},
                                    {4, 7, 5},
                                    {5, 7, 6}});  // B's base
  const SelfIntersections r = self_intersections(F, P);
  EXPECT_EQ(r.pairs, 3);
  EXPECT_EQ(r.sample, (std::vector<Pair>{{0, 4}, {0, 5}, {0, 6}}));
  // Lowering the apex below z = 0 removes them all.
  Eigen::MatrixX3d lower = P;
  lower(4, 2) = -0.5;
  EXPECT_EQ(self_intersections(F, lower).pairs, 0);
}

TEST(SelfIntersections, AVertexPushedThroughTheOppositeSideCrossesThere) {
  const Mesh s = icosphere(2);
  const Eigen::Index v = 0;
  Eigen::MatrixX3d P = s.V;
  P.row(v) = -1.5 * s.V.row(v);  // through the centre and out of the far side
  const SelfIntersections r = self_intersections(s.F, P);
  EXPECT_GT(r.pairs, 0);
  const auto touches_v = [&](std::int32_t f) {
    return s.F(f, 0) == v || s.F(f, 1) == v || s.F(f, 2) == v;
  };
  // Every crossing is between a face of v's fan and a face that is not in it.
  const std::vector<Pair> all = all_pairs(s.F, P);
  EXPECT_EQ(static_cast<std::int64_t>(all.size()), r.pairs);
  for (const Pair& pr : all) EXPECT_NE(touches_v(pr[0]), touches_v(pr[1])) << pr[0] << " " << pr[1];
  // The spikes leave the sphere close to the antipode (a vertex: the icosphere is symmetric), well
  // inside its fan: every face they cross is one of its, and each spike crosses one.
  Eigen::Index antipode = 0;
  (s.V * s.V.row(v).transpose()).minCoeff(&antipode);
  std::set<std::int32_t> spikes;
  for (const Pair& pr : all) {
    const std::int32_t far = touches_v(pr[0]) ? pr[1] : pr[0];
    EXPECT_TRUE(s.F(far, 0) == antipode || s.F(far, 1) == antipode || s.F(far, 2) == antipode);
    spikes.insert(touches_v(pr[0]) ? pr[0] : pr[1]);
  }
  EXPECT_EQ(spikes.size(), 5u);  // v is an icosahedron vertex: five faces around it
}

// --- the hierarchy and the exact decision -----------------------------------------------------

/// A soup of `faces` triangles with corners on a small integer grid (so that touching, coplanar
/// and collinear cases are frequent), some corners shared by index, some positions repeated.
std::pair<Eigen::MatrixX3i, Eigen::MatrixX3d> grid_soup(std::uint64_t seed, int n_faces) {
  const int n_vertices = 2 * n_faces;
  Eigen::MatrixX3d P(n_vertices, 3);
  for (int v = 0; v < n_vertices; ++v) {
    for (int k = 0; k < 3; ++k) {
      P(v, k) = std::round(3 * noise(seed * 1000003 + 3 * static_cast<std::uint64_t>(v) + k));
    }
  }
  Eigen::MatrixX3i F(n_faces, 3);
  for (int f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const double r = noise(seed * 7919 + 3 * static_cast<std::uint64_t>(f) + k + 99991);
      F(f, k) = std::min(n_vertices - 1, static_cast<int>((r + 1) / 2 * n_vertices));
    }
  }
  return {F, P};
}

TEST(SelfIntersections, TheHierarchyFindsEveryPairThatAllPairsFind) {
  std::int64_t total = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    auto [F, P] = grid_soup(seed, 12);
    if (seed % 2 == 0) P *= 0.1;  // not dyadic: orientations are rounded near zero
    const std::vector<Pair> all = all_pairs(F, P);
    const SelfIntersections r = self_intersections(F, P);
    EXPECT_EQ(r.pairs, static_cast<std::int64_t>(all.size())) << seed;
    const std::size_t n = std::min(all.size(), SelfIntersections::kSampleSize);
    EXPECT_EQ(r.sample, std::vector<Pair>(all.begin(), all.begin() + static_cast<long>(n))) << seed;
    total += r.pairs;
  }
  EXPECT_GT(total, 100);  // the soups do intersect
}

// A reference decision written another way, in exact rationals: the intersection Q of the two
// faces is computed (the first face's corners clipped, Sutherland-Hodgman, by the half-spaces that
// make up the second face), and the pair counts when a corner of Q lies outside the hull of the
// common corners (with three common corners: when their triangle has area).
using Q3 = std::array<mpq_class, 3>;

Q3 rational(const Eigen::MatrixX3d& P, Eigen::Index v) { return {P(v, 0), P(v, 1), P(v, 2)}; }
Q3 minus(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
mpq_class dot(const Q3& a, const Q3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Q3 cross(const Q3& a, const Q3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
bool is_zero(const Q3& a) { return a[0] == 0 && a[1] == 0 && a[2] == 0; }

/// The half-space w · x <= c.
struct HalfSpace {
  Q3 w;
  mpq_class c;
};

/// The closed convex set of the points `pts` (1 to 3 distinct) as half-spaces.
std::vector<HalfSpace> half_spaces(const std::vector<Q3>& pts) {
  std::vector<HalfSpace> out;
  const auto equal = [&](const Q3& w, const Q3& on) {
    out.push_back({w, dot(w, on)});
    out.push_back({{-w[0], -w[1], -w[2]}, -dot(w, on)});
  };
  if (pts.size() == 3) {
    const Q3 n = cross(minus(pts[1], pts[0]), minus(pts[2], pts[0]));
    if (!is_zero(n)) {
      equal(n, pts[0]);
      for (int i = 0; i < 3; ++i) {
        const Q3& a = pts[static_cast<std::size_t>(i)];
        const Q3 w = cross(minus(pts[static_cast<std::size_t>((i + 1) % 3)], a), n);
        out.push_back({w, dot(w, a)});
      }
      return out;
    }
  }
  if (pts.size() == 1) {
    for (int k = 0; k < 3; ++k) equal(Q3{k == 0, k == 1, k == 2}, pts[0]);
    return out;
  }
  // A segment: the two points farthest apart.
  Q3 u = pts[0], v = pts[1];
  for (const Q3& a : pts) {
    for (const Q3& b : pts) {
      if (dot(minus(a, b), minus(a, b)) > dot(minus(u, v), minus(u, v))) u = a, v = b;
    }
  }
  const Q3 d = minus(v, u);
  out.push_back({{-d[0], -d[1], -d[2]}, -dot(d, u)});
  out.push_back({d, dot(d, v)});
  for (int k = 0; k < 3; ++k) {
    const Q3 m = cross(d, Q3{k == 0, k == 1, k == 2});
    if (!is_zero(m)) equal(m, u);
  }
  return out;
}

/// The ring of points clipped by h (Sutherland-Hodgman; degenerate rings included).
std::vector<Q3> clip(const std::vector<Q3>& ring, const HalfSpace& h) {
  std::vector<Q3> out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Q3 &a = ring[i], &b = ring[(i + 1) % ring.size()];
    const mpq_class ha = dot(h.w, a) - h.c, hb = dot(h.w, b) - h.c;
    if (ha <= 0) out.push_back(a);
    if ((ha < 0 && hb > 0) || (ha > 0 && hb < 0)) {
      const mpq_class t = ha / (ha - hb);
      out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
  }
  return out;
}

bool reference_meet(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P, Eigen::Index f,
                    Eigen::Index g) {
  const auto distinct = [&](Eigen::Index h) {
    std::vector<Q3> d;
    for (int k = 0; k < 3; ++k) {
      const Q3 x = rational(P, F(h, k));
      if (std::find(d.begin(), d.end(), x) == d.end()) d.push_back(x);
    }
    return d;
  };
  const std::vector<Q3> df = distinct(f), dg = distinct(g);
  std::vector<Q3> common;
  for (const Q3& x : df) {
    if (std::find(dg.begin(), dg.end(), x) != dg.end()) common.push_back(x);
  }
  if (common.size() == 3) {
    return !is_zero(cross(minus(common[1], common[0]), minus(common[2], common[0])));
  }
  std::vector<Q3> q = {rational(P, F(f, 0)), rational(P, F(f, 1)), rational(P, F(f, 2))};
  for (const HalfSpace& h : half_spaces(dg)) q = clip(q, h);
  const auto in_hull_of_common = [&](const Q3& x) {
    if (common.empty()) return false;
    if (common.size() == 1) return x == common[0];
    const Q3 d = minus(common[1], common[0]), e = minus(x, common[0]);
    return is_zero(cross(d, e)) && dot(e, d) >= 0 && dot(minus(x, common[1]), d) <= 0;
  };
  return std::any_of(q.begin(), q.end(), [&](const Q3& x) { return !in_hull_of_common(x); });
}

TEST(SelfIntersections, TheDecisionAgreesWithAnExactClippingReference) {
  std::int64_t meeting = 0, checked = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    auto [F, P] = grid_soup(seed, 10);
    if (seed % 3 == 0) P *= 0.1;  // not dyadic: the filters see rounded near-zero values
    for (std::int32_t f = 0; f < F.rows(); ++f) {
      for (std::int32_t g = f + 1; g < F.rows(); ++g) {
        const bool r = faces_intersect(F, P, f, g);
        EXPECT_EQ(r, reference_meet(F, P, f, g))
            << "seed " << seed << ": faces " << f << " " << g << "\n"
            << F.row(f) << " / " << F.row(g) << "\n"
            << P.row(F(f, 0)) << " | " << P.row(F(f, 1)) << " | " << P.row(F(f, 2)) << "\n"
            << P.row(F(g, 0)) << " | " << P.row(F(g, 1)) << " | " << P.row(F(g, 2));
        meeting += r;
        ++checked;
      }
    }
  }
  // Both answers are frequent, so both are checked.
  EXPECT_GT(meeting, checked / 20);
  EXPECT_LT(meeting, checked - checked / 20);
}

TEST(SelfIntersections, TheDecisionIsSymmetricAndIgnoresCornerOrderAndAxes) {
  // Swapping the faces, rotating and mirroring their corners, permuting and mirroring the axes:
  // each takes a different path through the decision (which face is first, which corner is the
  // common one, which projection is used), and none may change it.
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const auto [F, P] = grid_soup(seed, 10);
    for (std::int32_t f = 0; f < F.rows(); ++f) {
      for (std::int32_t g = f + 1; g < F.rows(); ++g) {
        const bool r = faces_intersect(F, P, f, g);
        EXPECT_EQ(faces_intersect(F, P, g, f), r);
        Eigen::MatrixX3i G = F;
        G.row(f) << F(f, 1), F(f, 2), F(f, 0);
        G.row(g) << F(g, 2), F(g, 1), F(g, 0);
        EXPECT_EQ(faces_intersect(G, P, f, g), r) << seed << ": " << f << " " << g;
        Eigen::MatrixX3d Q(P.rows(), 3);
        Q.col(0) = -P.col(2);
        Q.col(1) = P.col(0);
        Q.col(2) = P.col(1) + Eigen::VectorXd::Constant(P.rows(), 5.0);
        EXPECT_EQ(faces_intersect(F, Q, f, g), r) << seed << ": " << f << " " << g;
      }
    }
  }
}

TEST(SelfIntersections, TheResultDoesNotDependOnTheThreadCount) {
  // A sphere of 20480 faces (three blocks) whose vertices moved by about an edge length in any
  // direction: many crossings. (Moving them along the radius only would keep it embedded.)
  const Mesh s = icosphere(5);
  Eigen::MatrixX3d P = s.V;
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    for (int k = 0; k < 3; ++k) P(v, k) += 0.03 * noise(3 * static_cast<std::uint64_t>(v) + k);
  }
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const SelfIntersections one = self_intersections(s.F, P);
  omp_set_num_threads(2);
  const SelfIntersections two = self_intersections(s.F, P);
  omp_set_num_threads(saved);
  EXPECT_GT(one.pairs, 100);
  EXPECT_EQ(one.pairs, two.pairs);
  EXPECT_EQ(one.sample, two.sample);
  EXPECT_EQ(one.sample.size(), SelfIntersections::kSampleSize);
  EXPECT_TRUE(std::is_sorted(one.sample.begin(), one.sample.end()));
}

TEST(SelfIntersections, InBetweenShapesOfAMorphAreCounted) {
  // A real merged mesh (slivers, zero-area faces, vertices of A and B at one position): its ends
  // lie on two closed meshes without self-intersections.
  const Mesh a = usable_mesh("spot_small.obj");
  const Mesh b = usable_mesh("bunny_small.obj");
  const MorphResult m = morph_meshes(a, b);
  const MergedMesh& merged = m.overlay.merged;
  const LinearInterpolator lerp(merged);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const Eigen::MatrixX3d P = lerp.positions(t);
    const SelfIntersections r = self_intersections(merged.F, P);
    // Every pair whose boxes overlap, decided one by one, without the hierarchy.
    const Eigen::Index n = merged.F.rows();
    Eigen::MatrixX3d lo(n, 3), hi(n, 3);
    for (Eigen::Index f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) {
        lo(f, k) = std::min({P(merged.F(f, 0), k), P(merged.F(f, 1), k), P(merged.F(f, 2), k)});
        hi(f, k) = std::max({P(merged.F(f, 0), k), P(merged.F(f, 1), k), P(merged.F(f, 2), k)});
      }
    }
    std::int64_t pairs = 0;
    for (std::int32_t f = 0; f < n; ++f) {
      for (std::int32_t g = f + 1; g < n; ++g) {
        if ((lo.row(f).array() <= hi.row(g).array()).all() &&
            (lo.row(g).array() <= hi.row(f).array()).all() && faces_intersect(merged.F, P, f, g)) {
          ++pairs;
        }
      }
    }
    EXPECT_EQ(r.pairs, pairs) << t;
    for (const Pair& pr : r.sample) EXPECT_TRUE(faces_intersect(merged.F, P, pr[0], pr[1]));
  }
}

TEST(SelfIntersections, BadInputIsRejected) {
  const Mesh s = icosphere(0);
  Eigen::MatrixX3i F = s.F;
  F(3, 1) = static_cast<int>(s.V.rows());
  EXPECT_EQ(thrown_error([&] { self_intersections(F, s.V); }).code(), ErrorCode::InvalidArgument);
  Eigen::MatrixX3d P = s.V;
  P(2, 0) = std::nan("");
  EXPECT_EQ(thrown_error([&] { self_intersections(s.F, P); }).code(), ErrorCode::InvalidArgument);
  EXPECT_EQ(thrown_error([&] { faces_intersect(s.F, s.V, 0, 20); }).code(),
            ErrorCode::InvalidArgument);
  EXPECT_FALSE(faces_intersect(s.F, s.V, 4, 4));
  EXPECT_EQ(self_intersections(Eigen::MatrixX3i(0, 3), Eigen::MatrixX3d(0, 3)).pairs, 0);
}

}  // namespace
}  // namespace spheremorph::test
