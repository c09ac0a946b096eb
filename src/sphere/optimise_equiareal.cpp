// optimise_equiareal.cpp: the equiareal objective: every face's share of the sphere driven towards
// its share of the surface, with the angles kept reasonable by a MIPS (isometric) regulariser.
//
// Energy: see sphere/equiareal_energy.h. Per face ln(A_f / T_f)² + λ (MIPS_f - 2), T_f the face's
// share of the surface times 4π; per target a pull w |S(v) - q|² / ℓ². The log term alone drifts
// into heavy shear (issue 10's prototype: 52° of angle error on the body), so λ is lowered in
// stages 0.3 → 0.1 → 0.04: the first stages spread the area with the angles held, the last
// sharpens the areas (0.03 until the whole-mesh step learned to hold back only the corners of the
// faces it would fold: its maps then came out less distorted in area and a little more in angle,
// and 0.04 gives some of that back to the angles; sphere_map.cpp).
// The faces' terms are kept (equiareal_energy.h, FaceTerms) and read by the local models, the
// pressure and the totals, so that each face's logarithm is evaluated where it changes only.
//
// Each iteration is one whole-mesh step (sphere/equiareal_global.h: the pressure of the faces
// smoothed by a Laplacian, for regions crowded as a whole) followed by one sweep of vertex steps
// (for the detail). The whole-mesh step is what makes large meshes converge: on the 48k horse the
// sweeps alone reach a median |log2| of 0.75 after 300 iterations and 0.45 after 1500, both
// together 0.48 after 300 and 0.057 after 1000.
//
// The sweep visits every vertex, colour class by colour class (as optimise_area: no two
// vertices of a class share a face, so a class moves in parallel and the result does not depend
// on the thread count). For vertex v at p the local energy Σ_{f ∋ v} E_f gets one damped
// Newton-type step on the tangent plane: the gradient is analytic; the 2×2 Hessian is
// Gauss-Newton for the log terms (2 J Jᵀ, J = ∇A_f / A_f) plus, for the MIPS terms, λ times the
// Hessian of their numerators over their current denominators, Σ_f 2 (w_a + w_b) / (2 C_f) I
// (positive: w_a + w_b = cot α + cot β > 0 in any triangle). Against the symmetrised central
// difference of the analytic MIPS gradient (eigenvalues clamped at zero; two more passes over the
// ring) this scalar stand-in ends lower (median |log2| of the sphere_check tool) on spot at 300
// sweeps (0.100 against 0.125), human_man at 1000 (0.198 / 0.216) and the horse at 1500
// (0.45 / 0.54), at about the same angle error and in 65-80% of the time, but higher on human_man
// at 3000 (0.135 / 0.106).
// The step -H⁻¹g is capped at the longest chord at v; it is taken through detail::move_towards,
// which stops short where an incident face would get too thin and accepts a position only if every
// incident face is positively oriented under the exact predicate. The move is kept only if the
// local energy at the position actually reached dropped; otherwise v goes back and the step is
// halved (a few times). Every sweep therefore keeps every face positive and lowers the total.
// Hard targets: each iteration, a hard target's vertex is put exactly at its position where all
// its faces stay positive (exact predicate); from then on it is pinned (it no longer moves, its
// pull is zero). Until then it pulls with weight 1e3; a target that cannot be met without folding
// stays where the energy puts it, and the result says how far it remains.
// Stages: the next λ once a sweep lowers the total by less than options.tolerance relative, or
// once the stage has used its share of options.max_iterations (a quarter each for the first two);
// the run stops at options.max_iterations sweeps or when the last stage converges. A warm start
// (options.warm_start: a finer level of the coarse-to-fine hierarchy, whose coarser level went
// through every stage) runs the last stage only: starting it again at λ = 0.3 spent the first
// sweeps of each level undoing the areas the level below had reached.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "core/points.h"
#include "sphere/equiareal_energy.h"
#include "sphere/equiareal_global.h"
#include "sphere/optimise_common.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

using detail::EquiarealProblem;
using detail::EquiarealTotals;
using Vec3 = Eigen::Vector3d;

constexpr std::array<double, 3> kLambda = {0.3, 0.1, 0.04};  // the MIPS weight, stage by stage
/// The share of options.max_iterations after which a stage ends at the latest (the last: all).
constexpr std::array<double, 3> kStageEnd = {0.25, 0.5, 1.0};
constexpr int kBacktracks = 6;  // step halvings before v stays where it is this sweep

Vec3 row(const Eigen::MatrixX3d& S, int v) { return S.row(v).transpose(); }

bool pinned(const EquiarealProblem& pr, int v) {
  const int t = pr.target_of[static_cast<std::size_t>(v)];
  return t >= 0 && pr.pinned[static_cast<std::size_t>(t)];
}

/// One damped step for vertex v; true when v moved (its faces' terms then written to `terms`).
bool relax_vertex(const EquiarealProblem& pr, detail::FaceTerms& terms, Eigen::MatrixX3d& S, int v,
                  double lambda, double floor) {
  if (pinned(pr, v)) return false;
  const detail::LocalModel m = detail::local_model(pr, terms, S, v, lambda);
  const Vec3& p = m.p;
  const Eigen::Vector2d g(m.gradient.dot(m.t1), m.gradient.dot(m.t2));
  if (!(g.squaredNorm() > 0) || !g.allFinite()) return false;
  // A tiny ridge keeps H invertible where the log terms span one direction only.
  const Eigen::Vector2d d = detail::newton_step(m.H, g, 1e-9, m.longest);

  double alpha = 1;
  for (int k = 0; k < kBacktracks; ++k, alpha *= 0.5) {
    const Vec3 q = (p + alpha * (d(0) * m.t1 + d(1) * m.t2)).normalized();
    if (detail::move_towards(v, q, S, pr.rings, floor) <= 0) continue;
    thread_local std::vector<std::array<double, 2>> reached;  // the terms of v's faces there
    if (detail::local_energy(pr, S, v, row(S, v), lambda, &reached) < m.energy) {
      // v's faces are no other vertex's of its colour class: no other thread writes them.
      const std::int64_t first = pr.rings.offset[v];
      for (std::size_t j = 0; j < reached.size(); ++j) {
        const auto f =
            static_cast<std::size_t>(pr.rings.faces[static_cast<std::size_t>(first) + j]);
        terms.log[f] = reached[j][0];
        terms.mips[f] = reached[j][1];
      }
      return true;
    }
    S.row(v) = p.transpose();  // the position reached is no better: back, and a shorter step
  }
  return false;
}

/// Puts each hard target's vertex exactly at its position where every incident face stays
/// positive under the exact predicate; pinned from then on. Returns how many were pinned now.
int pin_hard_targets(EquiarealProblem& pr, Eigen::MatrixX3d& S) {
  int count = 0;
  for (std::size_t t = 0; t < pr.targets.size(); ++t) {
    const SphereTarget& x = pr.targets[t];
    if (!x.hard || pr.pinned[t]) continue;
    const Eigen::RowVector3d before = S.row(x.vertex);
    S.row(x.vertex) = x.position.transpose();
    bool ok = true;
    for (auto s = pr.rings.offset[x.vertex]; ok && s < pr.rings.offset[x.vertex + 1]; ++s) {
      const auto& [a, b] = pr.rings.pairs[static_cast<std::size_t>(s)];
      ok = orient_sphere(detail::point_of(S, x.vertex), detail::point_of(S, a),
                         detail::point_of(S, b)) > 0;
    }
    if (ok) {
      pr.pinned[t] = 1;
      ++count;
    } else {
      S.row(x.vertex) = before;
    }
  }
  return count;
}

}  // namespace

EquiarealResult optimise_equiareal(const Mesh& centred, Eigen::MatrixX3d& S,
                                   const OptimiseOptions& options) {
  const detail::VertexSweep sweeps =
      detail::vertex_sweep("optimise_equiareal", centred, S, options);
  detail::check_targets(options.targets, S.rows());
  EquiarealProblem pr = detail::make_equiareal_problem(centred, sweeps.rings, options.targets);
  const auto faces = static_cast<double>(centred.F.rows());
  const double floor = detail::orientation_floor(options.floor_fraction, faces);
  detail::GlobalStep global;  // factored at the first iteration, if there is one
  bool prepared = false;

  EquiarealResult result;
  result.constraints = sweeps.constraints;
  pin_hard_targets(pr, S);
  detail::FaceTerms terms;  // those of S, kept up to date
  EquiarealTotals t = detail::evaluate_faces(pr, centred.F, S, terms);
  result.objective_initial = t.log2_abs / faces;
  result.energy_initial = t.value(kLambda[0]);

  const int report_every = std::max(1, options.max_iterations / 100);
  // A warm start is near the optimum already: the first stages would only loosen its areas.
  std::size_t stage = options.warm_start ? kLambda.size() - 1 : 0;
  for (int sweep = 0; sweep < options.max_iterations; ++sweep) {
    const double lambda = kLambda[stage];
    const double before = t.value(lambda);
    if (!prepared) {
      detail::prepare_global_step(centred, pr, global);
      prepared = true;
    }
    if (detail::take_global_step(pr, centred.F, S, lambda, global, terms, t)) ++result.global_steps;
    const std::int64_t moved = detail::sweep_colour_classes(
        sweeps.colouring, detail::kParallelEquiarealClass,
        [&](int v) { return relax_vertex(pr, terms, S, v, lambda, floor); });
    // A target pinned now moved its vertex: its faces' terms are evaluated again (all of them:
    // it happens once per target).
    const bool pinned_now = pin_hard_targets(pr, S) > 0;
    t = pinned_now ? detail::evaluate_faces(pr, centred.F, S, terms)
                   : detail::equiareal_totals(pr, terms, S);
    if (moved > 0) ++result.iterations;
    result.moved_vertices += moved;
    const double after = t.value(lambda);
    if (options.progress && (sweep + 1) % report_every == 0)
      options.progress("optimise", static_cast<double>(sweep + 1) / options.max_iterations,
                       "equiareal sweep " + std::to_string(sweep + 1) + ": lambda " +
                           std::to_string(lambda) + ", energy " + std::to_string(after) +
                           ", mean |log2 area ratio| " + std::to_string(t.log2_abs / faces) + ", " +
                           std::to_string(moved) + " vertices moved");
    // A sweep that pinned a target changed the energy (its term is gone): not a sign of rest.
    const bool flat =
        !pinned_now && (moved == 0 || !(before - after > options.tolerance * std::abs(before)));
    const bool spent = sweep + 1 >= kStageEnd[stage] * options.max_iterations;
    if (flat || spent) {
      if (stage + 1 == kLambda.size()) {
        result.converged = flat;
        break;
      }
      ++stage;
    }
  }
  if (options.align_rotation && pr.targets.empty()) {
    // The energy does not change under rotations: turn the map to the one closest to the radial
    // directions (as the paper objective's maps are), so that the maps of similar shapes agree.
    const Eigen::Matrix3d R = detail::best_rotation(S, detail::unit_rows(centred.V));
    Eigen::MatrixX3d rotated = detail::unit_rows(S * R.transpose());
    if (count_folded_faces(centred.F, rotated) == 0) {
      S = std::move(rotated);
      t = detail::evaluate_faces(pr, centred.F, S, terms);
    }
  }
  result.objective_final = t.log2_abs / faces;
  result.lambda_final = kLambda[stage];
  result.energy_final = t.value(kLambda[stage]);
  result.stages = static_cast<int>(stage) + 1;
  for (std::size_t k = 0; k < pr.targets.size(); ++k) {
    const Vec3 p = row(S, pr.targets[k].vertex), q = pr.targets[k].position;
    const double angle = std::atan2(p.cross(q).norm(), p.dot(q));
    result.target_angle.push_back(angle);
    result.target_angle_max = std::max(result.target_angle_max, angle);
    if (pr.pinned[k]) ++result.targets_pinned;
  }
  return result;
}

}  // namespace spheremorph
