// sphere_map.cpp: the sphere-map stage end to end: normalise, initial map, optimisation,
// certificate. The only place that chooses between the initialisers and the objectives.
#include "spheremorph/sphere/sphere_map.h"

#include <chrono>
#include <vector>

#include "core/points.h"
#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph {
namespace {

using detail::seconds_since;

InitResult initial_map(const Mesh& centred, const SphereMapOptions& options) {
  switch (options.init) {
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
      return progressive_init(centred, o);
    }
    case SphereInit::Tutte:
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

}  // namespace

SphereMap map_to_sphere(const Mesh& mesh, const SphereMapOptions& options) {
  SphereMap map;
  SphereMapStats& stats = map.stats;
  stats.vertices = mesh.V.rows();
  stats.faces = mesh.F.rows();
  stats.constraints = stats.vertices + 3 * stats.faces;

  auto start = std::chrono::steady_clock::now();
  const Mesh centred = centred_mesh(mesh, &map.frame);
  stats.seconds_normalise = seconds_since(start);

  start = std::chrono::steady_clock::now();
  InitResult init = initial_map(centred, options);
  stats.seconds_init = seconds_since(start);
  stats.init_iterations = init.iterations;
  stats.init_detail = init.detail;
  map.S = std::move(init.S);
  std::int64_t folded_at_start = 0;
  const std::string start_ids = folded_faces_summary(mesh.F, map.S, &folded_at_start);
  stats.folded_at_start = folded_at_start;
  stats.objective_initial = paper_objective(centred, map.S, options.optimise.unit_targets);

  start = std::chrono::steady_clock::now();
  OptimiseOptions optimise = options.optimise;
  optimise.progress = options.progress;
  // A progressive start is not crowded: keep its faces from being thinned below the floor.
  if (options.init == SphereInit::Progressive) optimise.shrink = 1;
  if (options.objective == SphereObjective::Area) {
    const AreaOptimiseResult r = optimise_area(centred, map.S, optimise);
    stats.iterations = r.iterations;
    stats.converged = r.converged;
    stats.area_error_max = r.area_error_max;
  } else if (options.objective == SphereObjective::Equiareal) {
    const EquiarealResult r = optimise_equiareal(centred, map.S, optimise);
    stats.iterations = r.iterations;
    stats.converged = r.converged;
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
      throw Error(ErrorCode::MapFailed, std::string("the ") + sphere_init_name(options.init) +
                                            " initial map had " + std::to_string(folded_at_start) +
                                            " folded faces (" + start_ids +
                                            ") and the optimisation left " +
                                            std::to_string(map.certificate.flipped_faces) + ": " +
                                            map.certificate.failure);
    }
    throw Error(ErrorCode::NotCertified,
                "the sphere map failed its certificate: " + map.certificate.failure);
  }
  return map;
}

}  // namespace spheremorph
