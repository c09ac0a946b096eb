// init_tutte.cpp: our initial map, `tutte`: the radial projection when it is already a bijection
// (it is then the optimum of the paper's objective), else a Tutte embedding lifted to the sphere.
//
// (Re-embedding only the folded regions of the radial projection, with their boundary fixed, was
// tried and measured: on the shared meshes the folded regions are large and not convex, and the
// local embeddings folded again on every mesh, so the global construction is used directly.)
//
// Why it cannot fold (in exact arithmetic): remove one vertex v0 and its faces; what is left is a
// triangulated disc whose boundary is v0's link. Tutte's theorem: for a 3-connected planar graph
// (every simplicial triangulation of the sphere is one) with the boundary fixed on a strictly
// convex polygon and every interior vertex at the average of its neighbours, every face is a
// non-degenerate triangle of the same orientation. Central (gnomonic) projection from the plane
// z = h onto the sphere maps straight segments to great-circle arcs and keeps orientations:
// det[(p0, h), (p1, h), (p2, h)] = h * orient2d(p0, p1, p2). v0 goes to the south pole, and its
// faces are positive because the polygon winds around the axis. Rounding in the solve and in the
// normalisation can still fold near-degenerate faces of very crowded regions (long limbs are
// shrunk exponentially by any harmonic map); they are counted in the detail line and left to the
// optimisation, which unfolds them while it spreads the crowded regions out.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/sparse_ldlt.h"
#include "sphere/radial.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

using detail::VertexRings;

/// The vertex to cut out: the one of highest degree (lowest id on ties), so that the fixed
/// polygon has many sides and the disc's boundary is as round as the mesh allows.
int cut_vertex(const VertexRings& rings) {
  int best = 0;
  for (int v = 1; v < rings.size(); ++v) {
    if (rings.offset[v + 1] - rings.offset[v] > rings.offset[best + 1] - rings.offset[best]) {
      best = v;
    }
  }
  return best;
}

/// v0's link as a cycle, in the order of its faces (v0, a, b): a then b.
std::vector<int> link_cycle(const VertexRings& rings, int v0) {
  const auto begin = rings.offset[v0], end = rings.offset[v0 + 1];
  std::vector<int> cycle;
  cycle.reserve(static_cast<std::size_t>(end - begin));
  int current = rings.pairs[static_cast<std::size_t>(begin)][0];
  for (auto step = begin; step < end; ++step) {
    cycle.push_back(current);
    int next = -1;
    for (auto s = begin; s < end; ++s) {
      if (rings.pairs[static_cast<std::size_t>(s)][0] == current) {
        next = rings.pairs[static_cast<std::size_t>(s)][1];
        break;
      }
    }
    if (next < 0) throw Error(ErrorCode::Internal, "tutte: the link of the cut vertex is open");
    current = next;
  }
  if (current != cycle.front()) {
    throw Error(ErrorCode::Internal, "tutte: the link of the cut vertex is not one cycle");
  }
  return cycle;
}

}  // namespace

InitResult tutte_init(const Mesh& centred, const TutteInitOptions& options) {
  const Eigen::Index n = centred.V.rows();
  InitResult result;
  const VertexRings rings = detail::vertex_rings(centred.F, n);
  if (options.try_radial) {
    std::vector<int> at_centre;
    Eigen::MatrixX3d radial = detail::radial_projection(centred.V, at_centre);
    if (at_centre.empty() && detail::is_bijective(centred.F, radial)) {
      result.S = std::move(radial);
      result.detail = "radial projection (already a bijection)";
      return result;
    }
  }
  const int v0 = cut_vertex(rings);
  const std::vector<int> link = link_cycle(rings, v0);
  const int k = static_cast<int>(link.size());

  // Unknowns: every vertex but v0 and its link.
  constexpr int kFixed = -1, kCut = -2;
  std::vector<int> unknown(static_cast<std::size_t>(n), 0);
  unknown[static_cast<std::size_t>(v0)] = kCut;
  Eigen::MatrixX2d planar = Eigen::MatrixX2d::Zero(n, 2);
  for (int j = 0; j < k; ++j) {
    // Clockwise in link order: then the disc's own boundary (b -> a) runs counter-clockwise and
    // its faces come out counter-clockwise, i.e. positive on the plane z = h seen from outside.
    const double angle = -2 * std::numbers::pi * j / k;
    planar.row(link[static_cast<std::size_t>(j)]) << std::cos(angle), std::sin(angle);
    unknown[static_cast<std::size_t>(link[static_cast<std::size_t>(j)])] = kFixed;
  }
  int m = 0;
  for (auto& u : unknown) {
    if (u == 0) u = m++;
  }
  if (options.progress)
    options.progress("init", 0.1, "Tutte system with " + std::to_string(m) + " unknowns");

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(rings.pairs.size() + static_cast<std::size_t>(m)));
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(m, 2);
  for (int v = 0; v < n; ++v) {
    const int row = unknown[static_cast<std::size_t>(v)];
    if (row < 0) continue;
    const auto begin = rings.offset[v], end = rings.offset[v + 1];
    triplets.emplace_back(row, row, static_cast<double>(end - begin));
    // In a closed oriented manifold every neighbour is the first of exactly one pair.
    for (auto s = begin; s < end; ++s) {
      const int u = rings.pairs[static_cast<std::size_t>(s)][0];
      const int col = unknown[static_cast<std::size_t>(u)];
      if (col >= 0) {
        triplets.emplace_back(row, col, -1.0);
      } else {
        rhs.row(row) += planar.row(u);
      }
    }
  }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(triplets.begin(), triplets.end());
  const detail::SparseLDLT solver(A);
  if (solver.info() != Eigen::Success) {
    throw Error(ErrorCode::MapFailed, "tutte: the Laplace system could not be factorised (" +
                                          std::to_string(m) + " unknowns)");
  }
  if (options.progress) options.progress("init", 0.6, "Tutte system factorised");
  const Eigen::MatrixX2d x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) {
    throw Error(ErrorCode::MapFailed, "tutte: the Laplace solve failed");
  }

  // Lift: the polygon (radius 1) sits on the plane z = h, 63 degrees from the north pole.
  constexpr double h = 0.5;
  result.S.resize(n, 3);
  for (int v = 0; v < n; ++v) {
    const int u = unknown[static_cast<std::size_t>(v)];
    if (u == kCut) {
      result.S.row(v) << 0, 0, -1;
      continue;
    }
    const Eigen::Vector2d p = u >= 0 ? Eigen::Vector2d(x.row(u)) : Eigen::Vector2d(planar.row(v));
    result.S.row(v) = Eigen::Vector3d(p.x(), p.y(), h).normalized().transpose();
  }
  const std::int64_t folded = count_folded_faces(centred.F, result.S);
  result.detail = "Tutte embedding of the disc left by cutting vertex " + std::to_string(v0) +
                  " (degree " + std::to_string(k) + "), inverse gnomonic lift" +
                  (folded ? "; " + std::to_string(folded) + " faces folded by rounding" : "");
  return result;
}

}  // namespace spheremorph
