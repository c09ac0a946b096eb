// init_thermal.cpp: the thermal initial map of Brechbühler, Gerig and Kübler (1995), paper §3.1.
//
// Poles: the farthest pair of vertices (mesh_diameter); the north pole is the one with the smaller
// vertex id. Latitude θ: the uniform-graph-Laplace solution with θ = 0 at the north pole and π at
// the south pole. Date line: from the north pole, repeatedly to the unvisited neighbour of largest
// θ (steepest ascent; ties to the smaller id), backtracking out of dead ends, until the south pole;
// a simple path. Longitude φ: the Laplace solution on the mesh without the poles in which each
// edge that meets the date line from its west side sees the date-line vertex's φ + 2π (and the
// date-line vertex sees that neighbour's φ - 2π), with φ = 0 at the first vertex of the date line
// after the north pole. Then S = (sin θ cos φ, sin θ sin φ, cos θ).
//
// Sides and signs. Seen from outside with the date line running down (north to south), the faces
// around a date-line vertex a are counter-clockwise; turning counter-clockwise from the edge to
// the previous path vertex (up) to the edge to the next one (down) sweeps the left side, which we
// call west. φ then increases to the right (east) and θ downwards (south), which is the positive
// orientation of (θ, φ) ↦ S: θ̂ × φ̂ = the outward normal. So a convex mesh maps without folds
// (tested).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/laplacian.h"
#include "core/sparse_ldlt.h"
#include "sphere/diameter.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

using detail::SparseMatrix;

void report(const ThermalInitOptions& options, double fraction, const std::string& note) {
  if (options.progress) options.progress("init", fraction, note);
}

// Solves A x = b by sparse LDLT; throws MapFailed naming the stage when the factorisation fails or
// the result is not finite or does not solve the system.
Eigen::VectorXd solve(const SparseMatrix& A, const Eigen::VectorXd& b, const char* stage) {
  const detail::SparseLDLT ldlt(A);
  if (ldlt.info() != Eigen::Success) {
    throw Error(ErrorCode::MapFailed, std::string("thermal: ") + stage + ": factorisation of the " +
                                          std::to_string(A.rows()) + "-unknown system failed");
  }
  Eigen::VectorXd x = ldlt.solve(b);
  if (ldlt.info() != Eigen::Success || !x.allFinite()) {
    throw Error(ErrorCode::MapFailed, std::string("thermal: ") + stage + ": the solve of the " +
                                          std::to_string(A.rows()) +
                                          "-unknown system gave a non-finite result");
  }
  // A (near-)singular system can factorise with a tiny pivot and return garbage: check.
  const double residual = (A * x - b).norm();
  if (!(residual <= 1e-8 * (b.norm() + 1) * std::max(1.0, x.norm()))) {
    std::ostringstream m;
    m << "thermal: " << stage << ": the " << A.rows() << "-unknown system is singular (residual "
      << residual << ")";
    throw Error(ErrorCode::MapFailed, m.str());
  }
  return x;
}

// Neighbours of v: the off-diagonal rows of column v of the (symmetric) Laplacian.
template <typename Fn>
void for_neighbours(const SparseMatrix& L, int v, Fn&& fn) {
  for (SparseMatrix::InnerIterator it(L, v); it; ++it) {
    if (it.row() != v) fn(static_cast<int>(it.row()));
  }
}

// The date line: a simple path from north to south by steepest ascent of θ with backtracking.
// From the north pole it steps to the south pole only if nothing else is left, so that the path
// has a vertex at which φ can jump even when the poles are neighbours.
std::vector<int> date_line(const SparseMatrix& L, const Eigen::VectorXd& theta, int north,
                           int south) {
  std::vector<char> visited(static_cast<std::size_t>(L.rows()), 0);
  std::vector<int> path = {north};
  visited[static_cast<std::size_t>(north)] = 1;
  while (path.back() != south) {
    const int v = path.back();
    int best = -1;
    for_neighbours(L, v, [&](int w) {
      if (visited[static_cast<std::size_t>(w)]) return;
      if (v == north && w == south) return;
      if (best < 0 || theta[w] > theta[best] || (theta[w] == theta[best] && w < best)) best = w;
    });
    if (best < 0 && v == north) {
      bool adjacent = false;
      for_neighbours(L, v, [&](int w) { adjacent = adjacent || w == south; });
      if (adjacent) best = south;
    }
    if (best < 0) {  // dead end: leave it marked and back up
      path.pop_back();
      if (path.empty()) {
        throw Error(ErrorCode::InvalidArgument,
                    "thermal: no path from vertex " + std::to_string(north) + " to vertex " +
                        std::to_string(south) + " (the mesh is not connected)");
      }
      continue;
    }
    visited[static_cast<std::size_t>(best)] = 1;
    path.push_back(best);
  }
  return path;
}

}  // namespace

InitResult thermal_init(const Mesh& centred, const ThermalInitOptions& options) {
  const Eigen::MatrixX3d& V = centred.V;
  const Eigen::MatrixX3i& F = centred.F;
  const Eigen::Index n = V.rows();
  if (n < 4 || F.rows() < 4) {
    throw Error(ErrorCode::InvalidArgument, "thermal: needs at least 4 vertices and 4 faces, got " +
                                                std::to_string(n) + " and " +
                                                std::to_string(F.rows()));
  }
  if (F.minCoeff() < 0 || F.maxCoeff() >= n) {
    throw Error(ErrorCode::InvalidArgument, "thermal: a face index is out of range");
  }

  report(options, 0.0, "thermal: poles (diameter)");
  const detail::Diameter diameter = detail::mesh_diameter(V);
  const int north = diameter.pair[0], south = diameter.pair[1];

  // Latitude: L θ = 0 at the free vertices, θ(north) = 0, θ(south) = π.
  report(options, 0.1, "thermal: latitude");
  const SparseMatrix L = detail::uniform_laplacian(F, n);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(n);
  theta[south] = std::numbers::pi;
  {
    std::vector<int> index(static_cast<std::size_t>(n), -1);
    int unknowns = 0;
    for (int v = 0; v < n; ++v) {
      if (v != north && v != south) index[static_cast<std::size_t>(v)] = unknowns++;
    }
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(L.nonZeros()));
    Eigen::VectorXd b = Eigen::VectorXd::Zero(unknowns);
    for (int j = 0; j < n; ++j) {
      const int cj = index[static_cast<std::size_t>(j)];
      if (cj < 0) continue;
      for (SparseMatrix::InnerIterator it(L, j); it; ++it) {
        const int ci = index[static_cast<std::size_t>(it.row())];
        if (ci >= 0) {
          t.emplace_back(ci, cj, it.value());
        } else {
          b[cj] -= it.value() * theta[it.row()];
        }
      }
    }
    SparseMatrix A(unknowns, unknowns);
    A.setFromTriplets(t.begin(), t.end());
    const Eigen::VectorXd x = solve(A, b, "latitude");
    for (int v = 0; v < n; ++v) {
      const int c = index[static_cast<std::size_t>(v)];
      if (c >= 0) theta[v] = std::clamp(x[c], 0.0, std::numbers::pi);  // in (0, π) up to rounding
    }
  }

  report(options, 0.4, "thermal: date line");
  const std::vector<int> path = date_line(L, theta, north, south);
  std::vector<char> on_path(static_cast<std::size_t>(n), 0);
  for (int v : path) on_path[static_cast<std::size_t>(v)] = 1;

  // Longitude right-hand side: the 2π jumps of the edges that reach the date line from the west.
  Eigen::VectorXd jump = Eigen::VectorXd::Zero(n);
  {
    const detail::VertexRings rings = detail::vertex_rings(F, n);
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
      const int a = path[k], up = path[k - 1], down = path[k + 1];
      const auto begin = rings.offset[static_cast<std::size_t>(a)];
      const auto end = rings.offset[static_cast<std::size_t>(a) + 1];
      // next(x) = y for each face (a, x, y): the counter-clockwise successor of x around a.
      auto next = [&](int x) {
        for (auto s = begin; s < end; ++s) {
          if (rings.pairs[static_cast<std::size_t>(s)][0] == x) {
            return rings.pairs[static_cast<std::size_t>(s)][1];
          }
        }
        return -1;
      };
      int w = next(up);
      for (std::int64_t steps = 0; w != down; ++steps) {
        if (w < 0 || steps > end - begin) {
          throw Error(ErrorCode::InvalidArgument,
                      "thermal: the faces around vertex " + std::to_string(a) +
                          " do not form one consistently oriented fan (the mesh is not usable)");
        }
        // Edges to the poles are not in the longitude problem; chords between date-line vertices
        // join two west copies and carry no jump.
        if (!on_path[static_cast<std::size_t>(w)]) {
          jump[w] += 2 * std::numbers::pi;
          jump[a] -= 2 * std::numbers::pi;
        }
        w = next(w);
      }
    }
  }

  // Longitude: the Laplacian of the mesh without the poles, φ = 0 at path[1].
  report(options, 0.5, "thermal: longitude");
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(n);
  const int fixed = path[1];
  {
    std::vector<int> index(static_cast<std::size_t>(n), -1);
    int unknowns = 0;
    for (int v = 0; v < n; ++v) {
      if (v != north && v != south && v != fixed) index[static_cast<std::size_t>(v)] = unknowns++;
    }
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(L.nonZeros()));
    Eigen::VectorXd b(unknowns);
    for (int j = 0; j < n; ++j) {
      const int cj = index[static_cast<std::size_t>(j)];
      if (cj < 0) continue;
      b[cj] = jump[j];
      int degree = 0;
      for_neighbours(L, j, [&](int i) {
        if (i == north || i == south) return;
        ++degree;
        const int ci = index[static_cast<std::size_t>(i)];
        if (ci >= 0) t.emplace_back(ci, cj, -1.0);
      });
      t.emplace_back(cj, cj, static_cast<double>(degree));
    }
    SparseMatrix A(unknowns, unknowns);
    A.setFromTriplets(t.begin(), t.end());
    const Eigen::VectorXd x = solve(A, b, "longitude");
    for (int v = 0; v < n; ++v) {
      const int c = index[static_cast<std::size_t>(v)];
      if (c >= 0) phi[v] = x[c];
    }
  }

  report(options, 0.9, "thermal: sphere");
  InitResult result;
  result.S.resize(n, 3);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d s(std::sin(theta[v]) * std::cos(phi[v]),
                            std::sin(theta[v]) * std::sin(phi[v]), std::cos(theta[v]));
    result.S.row(v) = s.normalized();
  }
  result.S.row(north) << 0, 0, 1;
  result.S.row(south) << 0, 0, -1;
  result.iterations = 0;

  std::ostringstream d;
  d << "thermal: north pole " << north << ", south pole " << south << " (diameter "
    << diameter.length;
  if (diameter.lower_bound_factor < 1) {
    d << ", at least " << diameter.lower_bound_factor << " of the largest";
  }
  d << "); date line of " << path.size() - 1 << " edges";
  result.detail = d.str();
  report(options, 1.0, "thermal: done");
  return result;
}

}  // namespace spheremorph
