// Constructed spherical meshes for the overlay and merged-check tests: exact octahedra, rotated
// and perturbed icospheres, meshes placed so that a vertex or an edge falls exactly on an edge or
// a vertex of another, and merged meshes built by hand (identity and refinement) for the checker.
//
// A case is a mesh (faces and input positions V) with its sphere map S; every constructor checks
// with the exact predicate that each face of S is positive, so a case is a certified map by
// construction (the overlay's precondition), not by luck.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph::test {

struct SphereCase {
  Mesh mesh;           ///< faces and input positions
  Eigen::MatrixX3d S;  ///< the sphere map: one unit vector per vertex
};

inline Point3 point_of(const Eigen::MatrixX3d& P, Eigen::Index v) {
  return {P(v, 0), P(v, 1), P(v, 2)};
}

/// The number of faces of F that are not exactly positive on S.
inline std::int64_t nonpositive_faces(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  std::int64_t bad = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    bad += orient_sphere(point_of(S, F(f, 0)), point_of(S, F(f, 1)), point_of(S, F(f, 2))) <= 0;
  }
  return bad;
}

/// Every row scaled to unit length (a row with an exact zero coordinate keeps it).
inline Eigen::MatrixX3d unit_rows(const Eigen::MatrixX3d& P) {
  Eigen::MatrixX3d S = P;
  for (Eigen::Index v = 0; v < S.rows(); ++v) S.row(v).normalize();
  return S;
}

/// A case whose input positions are its sphere points; a test failure if a face is not positive.
inline SphereCase sphere_case(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  SphereCase c;
  c.mesh.F = F;
  c.mesh.V = S;
  c.S = S;
  EXPECT_EQ(nonpositive_faces(F, S), 0) << "a constructed case has a face that is not positive";
  return c;
}

/// The octahedron with vertices exactly ±e_i (0: +x, 1: -x, 2: +y, 3: -y, 4: +z, 5: -z).
inline SphereCase octahedron_case() {
  const Mesh m = to_mesh(octahedron());
  return sphere_case(m.F, m.V);
}

/// The octahedron subdivided once, normalised: it holds the six octahedron vertices (same
/// doubles) and a vertex exactly on each octahedron edge (one coordinate exactly 0), and each of
/// its boundary edges runs along an octahedron edge.
inline SphereCase subdivided_octahedron_case(int levels = 1) {
  const Mesh m = subdivide_midpoint(to_mesh(octahedron()), levels);
  return sphere_case(m.F, unit_rows(m.V));
}

/// The octahedron turned 45° about z, with its equator vertices exactly on the octahedron's
/// edges: (c, c, 0), (-c, c, 0), (-c, -c, 0), (c, -c, 0) with the same c in every coordinate, and
/// the poles exactly (0, 0, ±1).
inline SphereCase octahedron_45_case() {
  SphereCase c = octahedron_case();
  const double h = Eigen::RowVector3d(1, 1, 0).normalized()(0);
  c.S.row(0) << h, h, 0;
  c.S.row(1) << -h, -h, 0;
  c.S.row(2) << -h, h, 0;
  c.S.row(3) << h, -h, 0;
  return sphere_case(c.mesh.F, c.S);
}

/// The regular tetrahedron on the unit sphere.
inline SphereCase tetrahedron_case() {
  const Mesh m = tetrahedron_mesh();
  return sphere_case(m.F, unit_rows(m.V));
}

/// Rotation by `angle` about `axis` (need not be unit).
inline Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// A rotation with no special relation to the coordinate axes or the icosahedron.
inline Eigen::Matrix3d generic_rotation() { return rotation({0.3, -0.5, 0.81}, 0.7123); }

/// S rotated by R (rows renormalised).
inline Eigen::MatrixX3d rotated(const Eigen::MatrixX3d& S, const Eigen::Matrix3d& R) {
  return unit_rows(S * R.transpose());
}

/// The icosphere of `levels` on the unit sphere, optionally rotated.
inline SphereCase icosphere_case(int levels,
                                 const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  const Mesh m = icosphere(levels);
  return sphere_case(m.F, rotated(m.V, R));
}

/// An irregular sphere mesh: the icosphere of `levels` with every vertex moved by up to
/// `amplitude` times the typical edge length in a pseudo-random direction (seeded), then
/// projected radially back onto the sphere.
inline SphereCase perturbed_icosphere_case(int levels, double amplitude, std::uint64_t seed) {
  const Mesh m = icosphere(levels);
  const double edge = (m.V.row(m.F(0, 0)) - m.V.row(m.F(0, 1))).norm();
  Eigen::MatrixX3d P = m.V;
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    const std::uint64_t k = (seed * 1000003u + static_cast<std::uint64_t>(v)) * 3u;
    P.row(v) += amplitude * edge * Eigen::RowVector3d(noise(k), noise(k + 1), noise(k + 2));
  }
  return sphere_case(m.F, unit_rows(P));
}

/// The rotation taking unit vector p to unit vector target, followed by a turn of `twist` about
/// target (so the rest of the mesh lands in a generic position).
inline Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& p, const Eigen::Vector3d& target,
                                     double twist) {
  const Eigen::Matrix3d onto = Eigen::Quaterniond::FromTwoVectors(p, target).toRotationMatrix();
  return rotation(target, twist) * onto;
}

/// `c` turned so that its vertex v lands on `target` (a unit vector given exactly: the row is
/// overwritten with it after the rotation).
inline SphereCase with_vertex_at(const SphereCase& c, Eigen::Index v,
                                 const Eigen::RowVector3d& target, double twist) {
  const Eigen::Matrix3d R = rotation_onto(c.S.row(v).transpose(), target.transpose(), twist);
  Eigen::MatrixX3d S = rotated(c.S, R);
  S.row(v) = target;
  return sphere_case(c.mesh.F, S);
}

/// `c` turned so that its edge v-w lies on the equator z = 0 (both rows then get z exactly 0)
/// with the two vertices at longitudes centred on `centre` (radians), v first counter-clockwise.
inline SphereCase with_edge_on_equator(const SphereCase& c, Eigen::Index v, Eigen::Index w,
                                       double centre) {
  const Eigen::Vector3d p = c.S.row(v).transpose(), q = c.S.row(w).transpose();
  const double half = std::acos(std::clamp(p.dot(q), -1.0, 1.0)) / 2;
  // Frame of the edge (p, in-plane normal, plane normal) onto the equator's frame at
  // longitude centre - half.
  const Eigen::Vector3d e3 = p.cross(q).normalized(), e2 = e3.cross(p);
  const Eigen::Vector3d E1(std::cos(centre - half), std::sin(centre - half), 0), E3(0, 0, 1);
  const Eigen::Vector3d E2 = E3.cross(E1);
  Eigen::Matrix3d from, to;
  from << p, e2, e3;
  to << E1, E2, E3;
  Eigen::MatrixX3d S = rotated(c.S, to * from.transpose());
  for (const Eigen::Index u : {v, w}) {
    S(u, 2) = 0;
    S.row(u).normalize();
  }
  return sphere_case(c.mesh.F, S);
}

/// The same case with input positions changed to another shape (same faces, same map):
/// V = S scaled per axis, then translated. The overlay's central projection must put every
/// merged vertex on this surface, not on the sphere.
inline SphereCase with_shape(const SphereCase& c, const Eigen::RowVector3d& axes,
                             const Eigen::RowVector3d& shift) {
  SphereCase out = c;
  out.mesh.V = (c.S.array().rowwise() * axes.array()).rowwise() + shift.array();
  return out;
}

using Edge = std::pair<std::int32_t, std::int32_t>;

inline Edge edge_key(std::int32_t a, std::int32_t b) { return std::minmax(a, b); }

/// The undirected edges of F, sorted.
inline std::vector<Edge> edges_of(const Eigen::MatrixX3i& F) {
  std::vector<Edge> e;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) e.push_back(edge_key(F(f, k), F(f, (k + 1) % 3)));
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

/// Whether the arcs a0-a1 and b0-b1 (each shorter than a half circle) cross at one point inside
/// both: b0 and b1 strictly on opposite sides of a's great circle, a0 and a1 strictly on
/// opposite sides of b's, and the two crossings of the circles the same point (not antipodes).
inline bool arcs_cross(const Point3& a0, const Point3& a1, const Point3& b0, const Point3& b1) {
  const int s0 = orient_sphere(a0, a1, b0), s1 = orient_sphere(a0, a1, b1);
  const int t0 = orient_sphere(b0, b1, a0), t1 = orient_sphere(b0, b1, a1);
  return s0 != 0 && s0 == -s1 && t0 != 0 && t0 == -t1 && s1 == t0;
}

/// Every pair (edge of A, edge of B) whose interiors cross, by brute force over all pairs.
inline std::set<std::pair<Edge, Edge>> brute_force_crossings(const SphereCase& A,
                                                             const SphereCase& B) {
  std::set<std::pair<Edge, Edge>> out;
  const std::vector<Edge> ea = edges_of(A.mesh.F), eb = edges_of(B.mesh.F);
  for (const Edge& a : ea) {
    const Point3 a0 = point_of(A.S, a.first), a1 = point_of(A.S, a.second);
    for (const Edge& b : eb) {
      if (arcs_cross(a0, a1, point_of(B.S, b.first), point_of(B.S, b.second))) {
        out.insert({a, b});
      }
    }
  }
  return out;
}

/// Barycentric coordinates of the central projection of p onto the plane of s0, s1, s2 (the
/// ray from the centre through p meets the plane at sum_i w_i s_i): w_i is proportional to the
/// determinant with p in place of s_i.
inline Eigen::RowVector3d central_bary(const Eigen::RowVector3d& p, const Eigen::RowVector3d& s0,
                                       const Eigen::RowVector3d& s1, const Eigen::RowVector3d& s2) {
  const Eigen::RowVector3d w(p.dot(s1.cross(s2)), p.dot(s2.cross(s0)), p.dot(s0.cross(s1)));
  return w / w.sum();
}

/// The first face of `c` whose spherical triangle holds p (exact predicates; on its boundary
/// included); -1 when none.
inline std::int32_t locate(const SphereCase& c, const Eigen::RowVector3d& p) {
  const Point3 q{p(0), p(1), p(2)};
  for (Eigen::Index f = 0; f < c.mesh.F.rows(); ++f) {
    const Point3 s0 = point_of(c.S, c.mesh.F(f, 0)), s1 = point_of(c.S, c.mesh.F(f, 1)),
                 s2 = point_of(c.S, c.mesh.F(f, 2));
    if (orient_sphere(s0, s1, q) >= 0 && orient_sphere(s1, s2, q) >= 0 &&
        orient_sphere(s2, s0, q) >= 0) {
      return static_cast<std::int32_t>(f);
    }
  }
  return -1;
}

/// Records merged vertex v as lying in face f of c at sphere point p (central projection).
inline void place(const SphereCase& c, std::int32_t f, const Eigen::RowVector3d& p,
                  std::vector<std::int32_t>& face, Eigen::MatrixX3d& bary, Eigen::MatrixX3d& P,
                  Eigen::Index v) {
  face[static_cast<std::size_t>(v)] = f;
  bary.row(v) =
      central_bary(p, c.S.row(c.mesh.F(f, 0)), c.S.row(c.mesh.F(f, 1)), c.S.row(c.mesh.F(f, 2)));
  P.row(v).setZero();
  for (int k = 0; k < 3; ++k) P.row(v) += bary(v, k) * c.mesh.V.row(c.mesh.F(f, k));
}

/// The merged mesh of A and a B that refines it, built by hand: every vertex of A is a vertex of
/// B (same doubles) and every face of B lies inside one face of A, so the merged mesh is B.
/// Input vertices are carried over exactly; the other vertices of B are centrally projected
/// onto A.
inline MergedMesh refinement_merged(const SphereCase& A, const SphereCase& B) {
  const Eigen::Index n = B.S.rows(), m = B.mesh.F.rows();
  MergedMesh M;
  M.F = B.mesh.F;
  M.S = B.S;
  M.PB = B.mesh.V;
  M.PA.resize(n, 3);
  M.origin.assign(static_cast<std::size_t>(n), MergedOrigin::VertexB);
  M.source.setConstant(n, 4, -1);
  M.face_a.assign(static_cast<std::size_t>(n), -1);
  M.face_b.assign(static_cast<std::size_t>(n), -1);
  M.bary_a.resize(n, 3);
  M.bary_b.setZero(n, 3);
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      M.face_b[static_cast<std::size_t>(B.mesh.F(f, k))] = static_cast<std::int32_t>(f);
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) {
    // v is a corner of its face of B: coordinates 1 there, 0 elsewhere.
    const int f = M.face_b[static_cast<std::size_t>(v)];
    for (int k = 0; k < 3; ++k) M.bary_b(v, k) = B.mesh.F(f, k) == v ? 1 : 0;
    M.source(v, 2) = static_cast<std::int32_t>(v);
    place(A, locate(A, B.S.row(v)), B.S.row(v), M.face_a, M.bary_a, M.PA, v);
    for (Eigen::Index a = 0; a < A.S.rows(); ++a) {
      if (A.S.row(a) == B.S.row(v)) {
        M.origin[static_cast<std::size_t>(v)] = MergedOrigin::VertexAB;
        M.source(v, 0) = static_cast<std::int32_t>(a);
        M.PA.row(v) = A.mesh.V.row(a);
      }
    }
  }
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::RowVector3d centre =
        (B.S.row(B.mesh.F(f, 0)) + B.S.row(B.mesh.F(f, 1)) + B.S.row(B.mesh.F(f, 2))).normalized();
    M.cell_face_a.push_back(locate(A, centre));
    M.cell_face_b.push_back(static_cast<std::int32_t>(f));
  }
  return M;
}

/// The merged mesh of a case with itself (A and B share faces and map, positions may differ):
/// every vertex is a VertexAB at a corner of its faces, every face its own cell. Linear time.
inline MergedMesh identity_merged(const SphereCase& A, const SphereCase& B) {
  const Eigen::Index n = A.S.rows(), m = A.mesh.F.rows();
  MergedMesh M;
  M.F = A.mesh.F;
  M.S = A.S;
  M.PA = A.mesh.V;
  M.PB = B.mesh.V;
  M.origin.assign(static_cast<std::size_t>(n), MergedOrigin::VertexAB);
  M.source.setConstant(n, 4, -1);
  M.face_a.assign(static_cast<std::size_t>(n), -1);
  M.bary_a.setZero(n, 3);
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index v = A.mesh.F(f, k);
      if (M.face_a[static_cast<std::size_t>(v)] >= 0) continue;
      M.face_a[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(f);
      M.bary_a(v, k) = 1;
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) M.source.row(v) << v, -1, v, -1;
  M.face_b = M.face_a;
  M.bary_b = M.bary_a;
  M.cell_face_a.resize(static_cast<std::size_t>(m));
  for (Eigen::Index f = 0; f < m; ++f) M.cell_face_a[static_cast<std::size_t>(f)] = f;
  M.cell_face_b = M.cell_face_a;
  return M;
}

}  // namespace spheremorph::test
