// init_laplace.cpp: the paper's initial sphere map (§3.1): radial projection, then area-weighted
// centroid smoothing on the sphere while any face is folded.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

// Collapse: the smoothing has no force that spreads the vertices over the sphere, and its
// dominant mode gathers them all at one point. We call it collapse when |mean of S| exceeds
// 1 - kCollapse. With u the mean's direction, the average of 1 - cos(angle to u) over the vertices
// is then below kCollapse, so at least 90% of them lie within acos(0.99) = 8.1° of u (and all of
// them within r give |mean| >= cos r): a map whose vertices crowd like that has all but a few of
// its faces crushed into a small cap, however fold-free it may become. Checked only while folds
// remain.
constexpr double kCollapse = 1e-3;

// No progress: the folded count has not reached a new minimum in the last K iterations, K = a
// quarter of the iteration cap (5000 for the default 20000), at least 100. The count is far from
// monotone: on the shared meshes it rises again after a first minimum and needs long plateaus to
// fall below it (measured: cat 152 folds near iteration 1000, the next lower count ~2300
// iterations later; human_man ~2600; armadillo ~3800), and all three then end fold-free (about
// 9800, 7700 and 7100 iterations).
int stall_window(int max_iterations) { return std::max(100, max_iterations / 4); }

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

// Sign of det[a, b, c] for unit vectors, exactly. For |a| = |b| = |c| = 1 (up to a few ulps) the
// floating-point value of a · (b × c) evaluated below is off by at most about 5.1 ε P, where
// P = Σ_i |a_i| (|b_j c_k| + |b_k c_j|) ≤ √3 |a| |b| |c| < 1.733 is its permanent, so by less than
// 9 ε < 2e-15; outside ±kCertain the sign is that of the exact determinant. Inside, the
// filtered exact predicate decides. Every position this file creates is a normalised vector, so
// the bound holds; it saves the call for nearly all faces.
constexpr double kCertain = 1e-14;

bool folded(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = a.x() * (b.y() * c.z() - b.z() * c.y()) +
                     a.y() * (b.z() * c.x() - b.x() * c.z()) +
                     a.z() * (b.x() * c.y() - b.y() * c.x());
  if (det > kCertain) return false;
  if (det < -kCertain) return true;
  return orient_sphere({a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()}) <= 0;
}

std::string folded_faces(const std::vector<Vec3>& P, const std::vector<Face>& F) {
  std::vector<std::int64_t> ids;
  for (std::size_t f = 0; f < F.size(); ++f)
    if (folded(P[F[f][0]], P[F[f][1]], P[F[f][2]])) ids.push_back(static_cast<std::int64_t>(f));
  return std::to_string(ids.size()) + " folded faces left (" +
         format_ids(ids, static_cast<std::int64_t>(ids.size()), 10) + ")";
}

// The faces around each vertex in CSR form, each vertex's faces in increasing face order (which
// fixes the order of its sums, hence the result, for any thread count).
struct VertexFaces {
  std::vector<std::int64_t> offset;
  std::vector<int> faces;
};

VertexFaces vertex_faces(const Eigen::MatrixX3i& F, Eigen::Index vertex_count) {
  VertexFaces vf;
  vf.offset.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++vf.offset[static_cast<std::size_t>(F(f, k)) + 1];
  for (std::size_t v = 0; v + 1 < vf.offset.size(); ++v) vf.offset[v + 1] += vf.offset[v];
  vf.faces.resize(static_cast<std::size_t>(F.rows()) * 3);
  std::vector<std::int64_t> next(vf.offset.begin(), vf.offset.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      vf.faces[static_cast<std::size_t>(next[static_cast<std::size_t>(F(f, k))]++)] =
          static_cast<int>(f);
  return vf;
}

// S(V) = V / |V|. Vertices are pairwise distinct in a usable mesh (exactly equal positions are
// welded), so at most one vertex sits exactly at the centre; it has no direction of its own and
// takes the normalised mean of its neighbours' directions, the middle of its ring on the sphere
// (close to where the smoothing's centroid rule would pull it). Should those cancel exactly (a
// symmetric ring), it takes the direction of its outward area-weighted vertex normal, and failing
// that +x; the smoothing then unfolds whatever this leaves.
Eigen::MatrixX3d radial_projection(const Mesh& mesh) {
  const Eigen::MatrixX3d& V = mesh.V;
  Eigen::MatrixX3d S(V.rows(), 3);
  std::vector<int> at_centre;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::RowVector3d p = V.row(v);
    if (p.squaredNorm() > 0) {
      S.row(v) = p.normalized();
    } else {
      S.row(v).setZero();
      at_centre.push_back(static_cast<int>(v));
    }
  }
  for (const int c : at_centre) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero(), normal = Eigen::RowVector3d::Zero();
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        if (mesh.F(f, k) != c) continue;
        // Every neighbour lies on two of v's faces and so counts twice, which does not change
        // the direction of the mean.
        mean += S.row(mesh.F(f, (k + 1) % 3)) + S.row(mesh.F(f, (k + 2) % 3));
        const Eigen::RowVector3d a = V.row(mesh.F(f, 0)), b = V.row(mesh.F(f, 1)),
                                 d = V.row(mesh.F(f, 2));
        normal += (b - a).cross(d - a);
      }
    }
    if (mean.squaredNorm() > 0) {
      S.row(c) = mean.normalized();
    } else if (normal.squaredNorm() > 0) {
      S.row(c) = normal.normalized();
    } else {
      S.row(c) = Eigen::RowVector3d::UnitX();
    }
  }
  return S;
}

void check_input(const Mesh& mesh) {
  if (mesh.V.rows() < 4 || mesh.F.rows() < 4)
    throw Error(ErrorCode::InvalidArgument,
                "laplace: the mesh needs at least 4 vertices and 4 faces (has " +
                    std::to_string(mesh.V.rows()) + " and " + std::to_string(mesh.F.rows()) + ")");
  if (!mesh.V.allFinite())
    throw Error(ErrorCode::InvalidArgument, "laplace: the mesh has non-finite coordinates");
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows())
    throw Error(ErrorCode::InvalidArgument, "laplace: a face index is out of range");
}

}  // namespace

InitResult laplace_init(const Mesh& centred, const LaplaceInitOptions& options) {
  check_input(centred);
  if (options.max_iterations < 0)
    throw Error(ErrorCode::InvalidArgument, "laplace: max_iterations is negative (" +
                                                std::to_string(options.max_iterations) + ")");
  const std::size_t nv = static_cast<std::size_t>(centred.V.rows());
  const std::size_t nf = static_cast<std::size_t>(centred.F.rows());
  const bool parallel = nf >= detail::kParallelLaplaceFaces;  // the same bits either way

  // Row storage for the loop: each vertex's and face's three numbers side by side.
  std::vector<Face> F(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) F[f][k] = centred.F(static_cast<Eigen::Index>(f), k);
  const Eigen::MatrixX3d radial = radial_projection(centred);
  std::vector<Vec3> P(nv), next(nv), weighted(nf);
  for (std::size_t v = 0; v < nv; ++v) P[v] = radial.row(static_cast<Eigen::Index>(v));
  const VertexFaces vf = vertex_faces(centred.F, centred.V.rows());

  // One pass over the faces of P: counts the folded ones (exactly) and stores each face's
  // area-weighted centroid for the update. Jacobi: every new position comes from the old ones
  // only, so neither the vertex order nor the number of threads can change the result. The
  // weights are the areas of the current chordal (flat) triangles, and the centroids theirs,
  // (a + b + c) / 3: that is the centroid the paper's formula names, it costs a cross product (a
  // spherical area needs an atan2 too), and for the small faces of a fine mesh the two areas
  // agree to O(edge^2). Above all the chordal area is unsigned: a folded face keeps a positive
  // weight and so keeps pulling its corners together over it, which is what unfolds it (the
  // paper: "each individual folding is not stable and is forced to unfold according to the area
  // weighted centroid attraction rule"); a signed spherical area would push them apart instead.
  auto face_pass = [&]() {
    std::int64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count) if (parallel)
    for (std::size_t f = 0; f < nf; ++f) {
      const Vec3& a = P[F[f][0]];
      const Vec3& b = P[F[f][1]];
      const Vec3& c = P[F[f][2]];
      count += folded(a, b, c) ? 1 : 0;  // an integer sum: the same for any thread count
      weighted[f] = (0.5 * (b - a).cross(c - a).norm() / 3.0) * (a + b + c);
    }
    return count;
  };
  auto vertex_pass = [&]() {
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t v = 0; v < nv; ++v) {
      // Each vertex's faces in increasing order: a fixed order of summation.
      Vec3 sum = Vec3::Zero();
      for (std::int64_t k = vf.offset[v]; k < vf.offset[v + 1]; ++k)
        sum += weighted[static_cast<std::size_t>(vf.faces[static_cast<std::size_t>(k)])];
      // All incident faces of zero area (their corners coincide): nowhere to go; stay.
      const double norm = sum.norm();
      next[v] = norm > 0 && std::isfinite(norm) ? Vec3(sum / norm) : P[v];
    }
    P.swap(next);
  };

  InitResult result;
  const std::int64_t initial = face_pass();
  if (initial == 0) {
    result.S = radial;
    result.detail = "radial projection had no folded faces; no smoothing needed";
    return result;
  }

  const int stall = stall_window(options.max_iterations);
  const int report_every = std::max(1, options.max_iterations / 100);
  auto fail = [&](int iteration, const std::string& why) {
    throw Error(ErrorCode::MapFailed, "laplace: " + why + " at smoothing iteration " +
                                          std::to_string(iteration) + "; " + folded_faces(P, F) +
                                          " (radial projection had " + std::to_string(initial) +
                                          ")");
  };
  std::int64_t folds = initial, best = initial;
  int iteration = 0, best_iteration = 0;
  while (folds > 0) {
    if (iteration >= options.max_iterations)
      fail(iteration, "iteration cap " + std::to_string(options.max_iterations) + " reached");
    if (options.progress && iteration % report_every == 0)
      options.progress("init", static_cast<double>(iteration) / std::max(1, options.max_iterations),
                       "laplace: iteration " + std::to_string(iteration) + ", " +
                           std::to_string(folds) + " folded faces");
    vertex_pass();
    ++iteration;
    folds = face_pass();
    if (folds == 0) break;

    // Serial on purpose: a floating-point reduction would depend on the thread count, and the
    // decision below must not. O(#V), small next to the passes.
    Vec3 sum = Vec3::Zero();
    for (const Vec3& p : P) sum += p;
    const double mean_norm = sum.norm() / static_cast<double>(nv);
    if (mean_norm > 1 - kCollapse) {
      std::ostringstream why;
      why << "collapse (the vertices gather in a small cap: |mean of S| = " << mean_norm << " > "
          << 1 - kCollapse << ")";
      fail(iteration, why.str());
    }
    if (folds < best) {
      best = folds;
      best_iteration = iteration;
    } else if (iteration - best_iteration >= stall) {
      fail(iteration, "no progress (the folded count has not gone below " + std::to_string(best) +
                          ", reached at iteration " + std::to_string(best_iteration) + ", for " +
                          std::to_string(stall) + " iterations)");
    }
  }
  if (options.progress)
    options.progress("init", 1.0,
                     "laplace: no folded faces after " + std::to_string(iteration) + " iterations");
  result.S.resize(static_cast<Eigen::Index>(nv), 3);
  for (std::size_t v = 0; v < nv; ++v) result.S.row(static_cast<Eigen::Index>(v)) = P[v];
  result.iterations = iteration;
  result.detail = "radial projection had " + std::to_string(initial) + " folded faces; " +
                  std::to_string(iteration) + " smoothing iterations";
  return result;
}

}  // namespace spheremorph
