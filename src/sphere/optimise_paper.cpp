// optimise_paper.cpp: the paper's constrained optimisation of a sphere map (§3.2, eqs. 1, 4, 5).
//
// Sign of the objective. The paper writes "minimise Σ Vs · M(Vs)", but Vs · M(Vs) is the cosine
// of the angle between a vertex's place on the sphere and its own direction from the centre (times
// |M|), and the stated intent is that mapped vertices stay close to their original directions; the
// minimum of that sum would send every vertex to its antipode. So we maximise it: the unconstrained
// optimum is the radial projection, and the constraints (eq. 4: every face positively oriented)
// decide how far each vertex may go towards it.
//
// Method: block-coordinate ascent that stays strictly feasible. One iteration is a sweep over the
// vertices, colour class by colour class (no two vertices of a class are neighbours, so a class
// moves in parallel and the result does not depend on the thread count). Each vertex moves along
// the chord towards its target as far as its incident faces allow (detail::move_towards keeps
// every face above a floor and checks the result with the exact predicate); when a face stops it,
// it slides once more along that face's constraint (the target direction with the component that
// would shrink that face removed), which is a projected-gradient step on the active constraint.
// Each vertex's own term v · M(v) has its maximum at the same point whatever |M(v)| is, so with
// this vertex-wise ascent unit and raw targets give the same map; `unit_targets` changes only the
// weights in the reported objective (we report the mean cosine, unit targets, by default).
// Only vertices whose neighbourhood changed in the last sweep are visited again.
// A start with folded faces (rounding in a crowded Tutte embedding, a paper initialiser that
// stopped early) is accepted: no move makes a folded face worse, and the moves towards the
// targets usually unfold them; the certificate of the caller has the last word.
#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "sphere/optimise_common.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

double mean_dot(const Eigen::MatrixX3d& S, const Eigen::MatrixX3d& T) {
  double sum = 0;
  for (Eigen::Index v = 0; v < S.rows(); ++v) sum += S.row(v).dot(T.row(v));
  return S.rows() > 0 ? sum / static_cast<double>(S.rows()) : 0;
}

}  // namespace

double paper_objective(const Mesh& centred, const Eigen::MatrixX3d& S, bool unit_targets) {
  return mean_dot(S, unit_targets ? detail::unit_rows(centred.V) : centred.V);
}

OptimiseResult optimise_paper(const Mesh& centred, Eigen::MatrixX3d& S,
                              const OptimiseOptions& options) {
  const Eigen::Index n = centred.V.rows();
  OptimiseResult result;
  result.constraints =
      static_cast<std::int64_t>(n) + 3 * static_cast<std::int64_t>(centred.F.rows());
  const Eigen::MatrixX3d targets = detail::unit_rows(centred.V);
  const Eigen::MatrixX3d weighted = options.unit_targets ? targets : centred.V;
  result.objective_initial = mean_dot(S, weighted);

  if (options.align_rotation) {
    const Eigen::Matrix3d R = detail::best_rotation(S, targets);
    Eigen::MatrixX3d rotated = detail::unit_rows(S * R.transpose());
    // Only a real gain: at the optimum the computed rotation is the identity up to rounding.
    if (mean_dot(rotated, targets) > mean_dot(S, targets) + 1e-9 &&
        count_folded_faces(centred.F, rotated) == 0) {
      S = std::move(rotated);
    }
  }

  const detail::VertexRings rings = detail::vertex_rings(centred.F, n);
  const detail::Colouring colouring = detail::colour_vertices(rings);
  const double floor = detail::orientation_floor(
      options.floor_fraction, static_cast<double>(std::max<Eigen::Index>(centred.F.rows(), 1)));
  std::vector<unsigned char> active(static_cast<std::size_t>(n), 1),
      moved(static_cast<std::size_t>(n));
  double objective = mean_dot(S, targets);
  const auto classes = static_cast<std::int64_t>(colouring.class_offset.size()) - 1;

  for (int sweep = 0; sweep < options.max_iterations; ++sweep) {
    std::fill(moved.begin(), moved.end(), 0);
    for (std::int64_t c = 0; c < classes; ++c) {
      const std::int64_t begin = colouring.class_offset[static_cast<std::size_t>(c)];
      const std::int64_t end = colouring.class_offset[static_cast<std::size_t>(c) + 1];
#pragma omp parallel for schedule(static) if (end - begin >= detail::kParallelPaperClass)
      for (std::int64_t i = begin; i < end; ++i) {
        const int v = colouring.vertices[static_cast<std::size_t>(i)];
        if (!active[static_cast<std::size_t>(v)]) continue;
        const Eigen::Vector3d target = targets.row(v).transpose();
        std::int64_t blocking = -1;
        const auto begin_v = rings.offset[static_cast<std::size_t>(v)];
        const auto* pairs = rings.pairs.data() + begin_v;
        const auto count =
            static_cast<std::size_t>(rings.offset[static_cast<std::size_t>(v) + 1] - begin_v);
        double t =
            detail::move_towards(v, target, S, pairs, count, floor, &blocking, options.shrink);
        bool any = t > 0;
        if (blocking >= 0) {
          // Slide along the blocking face's constraint plane.
          const auto& [a, b] = pairs[blocking];
          const Eigen::Vector3d normal = S.row(a).transpose().cross(S.row(b).transpose());
          const Eigen::Vector3d p = S.row(v).transpose();
          Eigen::Vector3d d = target - p;
          d -= (d.dot(normal) / normal.squaredNorm()) * normal;
          if (d.squaredNorm() > 1e-32) {
            t = detail::move_towards(v, (p + d).normalized(), S, pairs, count, floor, nullptr,
                                     options.shrink);
            any = any || t > 0;
          }
        }
        if (any) moved[static_cast<std::size_t>(v)] = 1;
      }
    }
    std::int64_t moved_count = 0;
    for (auto m : moved) moved_count += m;
    if (moved_count == 0) {
      result.converged = true;
      break;
    }
    ++result.iterations;
    result.moved_vertices += moved_count;
    // The stopping rule uses the mean cosine whatever the report's weights, so that unit and
    // raw targets stop at the same sweep and give the same map.
    const double next = mean_dot(S, targets);
    const double gain = next - objective;
    objective = next;
    if (options.progress) {
      options.progress("optimise", static_cast<double>(sweep + 1) / options.max_iterations,
                       "sweep " + std::to_string(sweep + 1) + ": objective " +
                           std::to_string(objective) + ", " + std::to_string(moved_count) +
                           " vertices moved");
    }
    if (gain < options.tolerance) {
      result.converged = true;
      break;
    }
    // Visit next time only the vertices that moved or have a neighbour that moved.
    std::fill(active.begin(), active.end(), 0);
    for (Eigen::Index v = 0; v < n; ++v) {
      if (!moved[static_cast<std::size_t>(v)]) continue;
      active[static_cast<std::size_t>(v)] = 1;
      for (auto s = rings.offset[v]; s < rings.offset[v + 1]; ++s) {
        active[static_cast<std::size_t>(rings.pairs[static_cast<std::size_t>(s)][0])] = 1;
      }
    }
  }
  result.objective_final = mean_dot(S, weighted);
  return result;
}

}  // namespace spheremorph
