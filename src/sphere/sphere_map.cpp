// sphere_map.cpp: the sphere-map stage end to end: normalise, initial map, optimisation,
// certificate. The only place that chooses between the initialisers and the objectives, and the
// one that runs the fallback order of SphereInit::Auto.
#include "spheremorph/sphere/sphere_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/nearest.h"
#include "core/points.h"
#include "core/rotation_fit.h"
#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph {
namespace {

using detail::seconds_since;

// Coarse to fine for the equiareal objective from the progressive start: the hierarchy's levels
// of kCoarsestLevel vertices or more, each kLevelFactor times the last, below #V. With N =
// optimise.max_iterations, the coarsest level gets N iterations through every stage of λ; each
// finer level N / 30 and the whole mesh (attempt) kWholeMeshWork / #V, between N / 30 and N / 3,
// both as warm starts (the last stage of λ only). Measured (issue 10, one thread, N = 300): the
// horse 0.099 median |log2 area ratio| in 24 s against 0.475 in 40 s on the whole mesh alone,
// human_man 0.146 in 1.9 s against 0.158 in 6 s, wingnut 0.047 against 0.324; a coarsest level of
// 1000 vertices left human_man at 0.49 (its limbs are a few vertices wide there). The warm starts
// with these shorter runs then took the horse from 12.7 s to 5.2 s (median 0.099 -> 0.112, one
// thread) and human_man from 1.66 s to 0.99 s (two threads; 0.165); with 300,000 vertex steps
// for the whole mesh human_man ended at 0.204, and penguin needs its 100 (0.24 after 30). The
// floor N / 15 rather than N / 6 (2026-12-24) changes only meshes of more than 12,000 vertices,
// whose whole-mesh energy falls most in its first ten sweeps: the horse 3.61 -> 2.33 s (median
// 0.113 -> 0.125, angle error 34.0 -> 34.3 degrees, area's 34.8), armadillo 1.06 -> 0.96 s (0.104
// -> 0.113), the 933k armadillo x3 116 -> 87 s (0.156) and the 966k fish x5 139 -> 107 s (0.144).
// Once the whole-mesh step held back only the corners of the faces it would fold
// (equiareal_global.h), every level reached lower areas in the same iterations, which paid for
// N / 30 on the finer levels and the floor, 4.8e5 vertex steps rather than 6e5 and a last λ of
// 0.04 rather than 0.03 (its angles: with 0.03 the horse's angle error was 35.0 degrees, area's
// 34.8): the horse's map 2.33 -> 1.32 s (median 0.125 -> 0.113, angle 34.3 unchanged), all 18
// usable meshes at medians 0.02-0.17 (bench_equiareal, docs/sphere_map.md).
constexpr int kCoarsestLevel = 250;
constexpr int kLevelFactor = 2;
constexpr int kLevelShare = 30;           ///< a finer level's iterations: N / kLevelShare
constexpr double kWholeMeshWork = 4.8e5;  ///< vertex steps the whole mesh gets, in [N/30, N/3]
constexpr std::size_t kCarryShare = 8;    ///< level_targets carries targets this sparse

/// The targets of a level of the hierarchy (`ids`: each of its vertices' id in the whole mesh,
/// `at` their positions, `whole` the whole mesh's positions), renumbered. A target on one of the
/// level's vertices stays on it. A soft target whose vertex is not on the level is carried to the
/// level's vertex nearest its vertex, unless that one has a target already (its own, or one carried
/// there earlier in the targets' order), when the targets are sparse: at most one per kCarryShare
/// vertices of the level. Without that, sparse targets (the paper's few feature pairs) were on none
/// of the coarse levels' vertices, and a fresh map with them left them 25-60 degrees from their
/// positions. Dense targets (the dense refinement's thousands of pairs) have their own on every
/// level; carried as well they piled up pulls there (the human pair's refinement 0.87% -> 0.95%).
/// Hard targets stay on their own vertices only.
std::vector<SphereTarget> level_targets(const std::vector<SphereTarget>& targets,
                                        const std::vector<int>& ids, const Eigen::MatrixX3d& at,
                                        const Eigen::MatrixX3d& whole) {
  if (targets.empty()) return {};
  const Eigen::Index n_whole = whole.rows();
  std::vector<int> index(static_cast<std::size_t>(n_whole), -1);
  for (std::size_t k = 0; k < ids.size(); ++k)
    index[static_cast<std::size_t>(ids[k])] = static_cast<int>(k);
  std::vector<char> taken(ids.size(), 0);
  std::vector<SphereTarget> out;
  std::vector<const SphereTarget*> absent;
  for (const SphereTarget& t : targets) {
    if (t.vertex < 0 || t.vertex >= n_whole) continue;  // optimise_equiareal refuses it later
    const int k = index[static_cast<std::size_t>(t.vertex)];
    if (k < 0) {
      if (!t.hard) absent.push_back(&t);
      continue;
    }
    SphereTarget r = t;
    r.vertex = k;
    taken[static_cast<std::size_t>(k)] = 1;
    out.push_back(r);
  }
  if (absent.empty() || targets.size() * kCarryShare > ids.size()) return out;
  const detail::NearestRows near(at);
  for (const SphereTarget* t : absent) {
    const auto k = static_cast<std::size_t>(near.nearest(whole.row(t->vertex)));
    if (taken[k]) continue;
    taken[k] = 1;
    SphereTarget r = *t;
    r.vertex = static_cast<int>(k);
    out.push_back(r);
  }
  return out;
}

/// S turned by the rotation that brings the targets' vertices closest to their positions
/// (Kabsch, by weight; hard targets weigh as 1e3), when there are three or more. A target that
/// optimise_equiareal will refuse (a vertex out of range, a position or weight that is not
/// finite) is left out here.
void turn_onto_targets(const std::vector<SphereTarget>& targets, Eigen::MatrixX3d& S) {
  if (targets.size() < 3) return;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (const SphereTarget& t : targets) {
    const double w = t.hard ? 1e3 : t.weight;
    if (t.vertex < 0 || t.vertex >= S.rows() || !t.position.allFinite() || !std::isfinite(w))
      continue;
    H += w * t.position * S.row(t.vertex);
  }
  S = (S * detail::rotation_from_correlation(H).transpose()).eval();
  S.rowwise().normalize();
}

/// Sets up `o` to optimise each level of the progressive hierarchy; `levels` counts those run.
void equiareal_levels(const Mesh& centred, const SphereMapOptions& options,
                      ProgressiveInitOptions& o, int& levels) {
  if (options.optimise.max_iterations <= 0) return;
  for (Eigen::Index level = centred.V.rows() / kLevelFactor; level >= kCoarsestLevel;
       level /= kLevelFactor)
    o.levels.insert(o.levels.begin(), static_cast<int>(level));
  o.towards_directions = false;
  o.at_level = [&options, &levels, &centred, count = o.levels.size()](
                   const Mesh& partial, const std::vector<int>& ids, Eigen::MatrixX3d& S) {
    OptimiseOptions level = options.optimise;
    level.targets = level_targets(options.optimise.targets, ids, partial.V, centred.V);
    // The coarsest level is placed however the hierarchy left it: turn it onto the targets first.
    if (levels == 0) turn_onto_targets(level.targets, S);
    level.progress = nullptr;
    const int n = options.optimise.max_iterations;
    level.max_iterations = levels == 0 ? n : std::max(1, n / kLevelShare);  // the coarsest: all
    level.warm_start = levels > 0;
    report_progress(options.progress, "init", -1,
                    "equiareal on level " + std::to_string(levels + 1) + " of " +
                        std::to_string(count) + ": " + std::to_string(partial.V.rows()) +
                        " vertices, " + std::to_string(level.max_iterations) + " iterations");
    optimise_equiareal(partial, S, level);
    ++levels;
  };
}

InitResult initial_map(const Mesh& centred, SphereInit init, const SphereMapOptions& options,
                       int& levels) {
  switch (init) {
    case SphereInit::Laplace: {
      LaplaceInitOptions o;
      o.max_iterations = options.laplace_max_iterations;
      o.progress = options.progress;
      return laplace_init(centred, o);
    }
    case SphereInit::Thermal: {
      ThermalInitOptions o;
      o.progress = options.progress;
      return thermal_init(centred, o);
    }
    case SphereInit::Progressive: {
      ProgressiveInitOptions o;
      o.progress = options.progress;
      if (options.objective == SphereObjective::Equiareal)
        equiareal_levels(centred, options, o, levels);
      return progressive_init(centred, o);
    }
    case SphereInit::Tutte:
    case SphereInit::Auto:  // resolved by map_to_sphere before it gets here
      break;
  }
  TutteInitOptions o;
  o.progress = options.progress;
  return tutte_init(centred, o);
}

/// The folded faces of a start map: their count and the first ids, for the error message.
std::string folded_faces_summary(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S,
                                 std::int64_t* count) {
  std::vector<std::int64_t> ids;
  std::int64_t total = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto p = [&](int k) { return detail::point_of(S, F(f, k)); };
    if (orient_sphere(p(0), p(1), p(2)) <= 0) {
      if (ids.size() < 20) ids.push_back(f);
      ++total;
    }
  }
  *count = total;
  return format_ids(ids, total);
}

/// One attempt: the initial map of `init`, the optimisation, the certificate. Fills everything of
/// `map` but the frame and the counts and normalisation time, which the caller owns.
/// \throw Error as map_to_sphere does for an explicit init.
void attempt(const Mesh& mesh, const Mesh& centred, SphereInit init,
             const SphereMapOptions& options, SphereMap& map) {
  SphereMapStats& stats = map.stats;
  auto start = std::chrono::steady_clock::now();
  int levels = 0;  // coarse-to-fine levels optimised (equiareal from the progressive start)
  InitResult initial = initial_map(centred, init, options, levels);
  stats.seconds_init = seconds_since(start);
  stats.init_iterations = initial.iterations;
  stats.init_detail = initial.detail;
  stats.init_used = init;
  map.S = std::move(initial.S);
  std::int64_t folded_at_start = 0;
  const std::string start_ids = folded_faces_summary(mesh.F, map.S, &folded_at_start);
  stats.folded_at_start = folded_at_start;
  stats.objective_initial = paper_objective(centred, map.S, options.optimise.unit_targets);

  start = std::chrono::steady_clock::now();
  OptimiseOptions optimise = options.optimise;
  optimise.progress = options.progress;
  // A progressive start is not crowded: keep its faces from being thinned below the floor.
  if (init == SphereInit::Progressive) optimise.shrink = 1;
  if (options.objective == SphereObjective::Area) {
    const AreaOptimiseResult r = optimise_area(centred, map.S, optimise);
    stats.iterations = r.iterations;
    stats.converged = r.converged;
    stats.area_error_max = r.area_error_max;
  } else if (options.objective == SphereObjective::Equiareal) {
    if (levels > 0) {  // the coarse-to-fine hierarchy ran: the whole mesh is a warm start
      const int n = optimise.max_iterations;
      const double work = kWholeMeshWork / static_cast<double>(centred.V.rows());
      optimise.max_iterations =
          std::max(1, static_cast<int>(std::clamp(work, static_cast<double>(n / kLevelShare),
                                                  static_cast<double>(n / 3))));
      optimise.warm_start = true;
    } else {
      turn_onto_targets(optimise.targets, map.S);  // no level took them first
    }
    const EquiarealResult r = optimise_equiareal(centred, map.S, optimise);
    stats.equiareal_levels = levels;
    stats.iterations = r.iterations;
    stats.converged = r.converged;
    stats.global_steps = r.global_steps;
    stats.target_angle = r.target_angle;
    stats.targets_pinned = r.targets_pinned;
  } else {
    const OptimiseResult r = optimise_paper(centred, map.S, optimise);
    stats.iterations = r.iterations;
    stats.converged = r.converged;
  }
  stats.seconds_optimise = seconds_since(start);
  stats.objective_final = paper_objective(centred, map.S, options.optimise.unit_targets);

  start = std::chrono::steady_clock::now();
  report_progress(options.progress, "certify", -1, "exact orientation of every face");
  map.certificate = certify_sphere_map(mesh.F, map.S);
  map.distortion = map_distortion(centred, map.S);
  stats.seconds_certify = seconds_since(start);
  if (!map.certificate.certified) {
    if (folded_at_start > 0 && map.certificate.flipped_faces > 0) {
      throw Error(ErrorCode::MapFailed, std::string("the ") + sphere_init_name(init) +
                                            " initial map had " + std::to_string(folded_at_start) +
                                            " folded faces (" + start_ids +
                                            ") and the optimisation left " +
                                            std::to_string(map.certificate.flipped_faces) + ": " +
                                            map.certificate.failure);
    }
    throw Error(ErrorCode::NotCertified,
                "the sphere map failed its certificate: " + map.certificate.failure);
  }
}

/// Refuses, before any work, a fallback order that no attempt could get past.
void check_fallback_order(const SphereMapOptions& options) {
  if (options.fallback_order.empty()) {
    throw Error(ErrorCode::InvalidArgument, "sphere map: the fallback order of auto is empty");
  }
  for (const SphereInit init : options.fallback_order) {
    if (init == SphereInit::Auto) {
      throw Error(ErrorCode::InvalidArgument, "sphere map: the fallback order names auto");
    }
    // The laplace initialiser refuses this too, but only once the attempts before it have run.
    if (init == SphereInit::Laplace && options.laplace_max_iterations < 0) {
      throw Error(ErrorCode::InvalidArgument, "laplace: max_iterations is negative (" +
                                                  std::to_string(options.laplace_max_iterations) +
                                                  ")");
    }
  }
}

/// Only a map that could not be made or certified is worth another initialiser: every other error
/// is about the input or the options (the same for every initialiser) or a bug.
bool another_init_may_serve(ErrorCode code) {
  return code == ErrorCode::MapFailed || code == ErrorCode::NotCertified;
}

/// "every initial map failed (auto tried 2): progressive: MAP_FAILED: ...; tutte: ...".
std::string all_failed_message(const std::vector<SphereInitFailure>& failures) {
  std::string m = "every initial map failed (auto tried " + std::to_string(failures.size()) + ")";
  for (std::size_t i = 0; i < failures.size(); ++i) {
    const SphereInitFailure& f = failures[i];
    m += std::string(i == 0 ? ": " : "; ") + sphere_init_name(f.init) + ": " +
         error_code_name(f.code) + ": " + f.message;
  }
  return m;
}

}  // namespace

SphereMap map_to_sphere(const Mesh& mesh, const SphereMapOptions& options) {
  if (options.init == SphereInit::Auto) check_fallback_order(options);
  if (!options.optimise.targets.empty() && options.objective != SphereObjective::Equiareal)
    throw Error(ErrorCode::InvalidArgument,
                std::string("map_to_sphere: targets are for the equiareal objective only, not ") +
                    sphere_objective_name(options.objective));
  SphereMap blank;
  SphereMapStats& counts = blank.stats;
  counts.vertices = mesh.V.rows();
  counts.faces = mesh.F.rows();
  counts.constraints = counts.vertices + 3 * counts.faces;
  const auto start = std::chrono::steady_clock::now();
  const Mesh centred = centred_mesh(mesh, &blank.frame);
  counts.seconds_normalise = seconds_since(start);

  if (options.init != SphereInit::Auto) {
    SphereMap map = std::move(blank);
    attempt(mesh, centred, options.init, options, map);
    return map;
  }
  const std::vector<SphereInit>& inits = options.fallback_order;
  std::vector<SphereInitFailure> failures;
  for (std::size_t i = 0; i < inits.size(); ++i) {
    report_progress(options.progress, "init", -1,
                    std::string("auto: ") + sphere_init_name(inits[i]) + ", attempt " +
                        std::to_string(i + 1) + " of " + std::to_string(inits.size()));
    SphereMap map = blank;
    const auto attempt_start = std::chrono::steady_clock::now();
    try {
      attempt(mesh, centred, inits[i], options, map);
    } catch (const Error& e) {
      if (!another_init_may_serve(e.code())) throw;
      failures.push_back({inits[i], e.code(), e.message(), seconds_since(attempt_start)});
      continue;
    }
    map.stats.init_failures = std::move(failures);
    return map;
  }
  throw Error(ErrorCode::MapFailed, all_failed_message(failures));
}

}  // namespace spheremorph
