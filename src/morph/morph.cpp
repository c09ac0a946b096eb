// morph.cpp: the morph of two usable meshes, end to end in the library: sphere map A, sphere map
// B, overlay, invariant checks (morph.h). Reading, preparing and writing stay with the caller.
#include "spheremorph/morph/morph.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/progress.h"

namespace spheremorph {
namespace {

using detail::Clock;
using detail::seconds_since;

/// The map options for one mesh: the caller's, with progress reported as stage "map A" (or B)
/// to the morph's callback (the map's own stage leads the note) and, prefixed the same way
/// ("map A init"), to the map options' own callback.
SphereMapOptions map_options_for(const MorphOptions& options, const std::string& stage) {
  SphereMapOptions o = options.map;
  if (!options.progress && !options.map.progress) return o;
  o.progress = [&options, stage, nested = nested_progress(options.progress, stage)](
                   const std::string& map_stage, double fraction, const std::string& note) {
    if (nested) nested(map_stage, fraction, note);
    if (options.map.progress) options.map.progress(stage + " " + map_stage, fraction, note);
  };
  return o;
}

/// Runs one stage of the morph; an Error it throws leaves marked with that stage, so the caller
/// can tell which stage failed without following the progress.
template <class Step>
auto run_stage(Stage stage, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const Error& e) {
    throw e.in_stage(stage);
  }
}

void notify(const MorphOptions& options, Stage stage) {
  report_progress(options.progress, stage_name(stage), -1);
}

/// Refuses, before any map is made, a pair whose merged mesh cannot fit the budget: the
/// overlay refuses the same prediction before it allocates, and mapping two large meshes first
/// would only waste their time. Every face of either input is at least one merged face.
void check_budget(const Mesh& A, const Mesh& B, std::int64_t max_faces) {
  if (max_faces <= 0) return;
  const OverlaySize predicted = predict_overlay_size(A.V.rows(), B.V.rows());
  const std::int64_t at_least = std::max<std::int64_t>(A.F.rows(), B.F.rows());
  if (predicted.faces > max_faces || at_least > max_faces) {
    throw Error(ErrorCode::TooLarge,
                "the merged mesh would have about " + std::to_string(predicted.faces) + " faces (" +
                    std::to_string(predicted.crossings) + " predicted crossings of " +
                    std::to_string(A.V.rows()) + " and " + std::to_string(B.V.rows()) +
                    " vertices), over the budget of " + std::to_string(max_faces) +
                    " faces (--max-faces)");
  }
}

/// Whether the two maps run at the same time, each on half the threads: when OpenMP may use two
/// threads or more and the smaller mesh has at least half the larger's vertices. A map on two
/// threads is only about 1.35 times as fast as on one (the human pair, 6,890 vertices each:
/// 0.79 s against 1.06 s on 2 cores), so two maps side by side on one thread each finish sooner
/// than one after the other on two; with meshes of very different sizes the larger would run on
/// half the threads for most of the time.
bool maps_together(const Mesh& A, const Mesh& B) {
  const Eigen::Index small = std::min(A.V.rows(), B.V.rows());
  const Eigen::Index large = std::max(A.V.rows(), B.V.rows());
  return omp_get_max_threads() > 1 && 2 * small >= large;
}

/// Sphere maps of A and B into result (maps and seconds), side by side when maps_together. Each
/// map gives the same bits on any number of threads, so running them together changes only the
/// time. A failure of A's map is reported before one of B's, whichever happened first.
void map_both(const Mesh& A, const Mesh& B, const MorphOptions& options, MorphResult& result) {
  std::exception_ptr error[2];
  auto map_one = [&](int k) {
    const Clock::time_point t0 = Clock::now();
    const Stage stage = k == 0 ? Stage::MapA : Stage::MapB;
    try {
      // map_to_sphere certifies every map it returns: the overlay's walk is only correct on
      // bijective maps, and an uncertified one has already stopped the morph here.
      SphereMap map = run_stage(stage, [&] {
        return map_to_sphere(k == 0 ? A : B, map_options_for(options, k == 0 ? "map A" : "map B"));
      });
      (k == 0 ? result.map_a : result.map_b) = std::move(map);
    } catch (...) {
      error[k] = std::current_exception();
    }
    (k == 0 ? result.seconds.map_a : result.seconds.map_b) = seconds_since(t0);
  };
  if (!maps_together(A, B)) {
    notify(options, Stage::MapA);
    map_one(0);
    if (error[0]) std::rethrow_exception(error[0]);
    notify(options, Stage::MapB);
    map_one(1);
    if (error[1]) std::rethrow_exception(error[1]);
    return;
  }
  notify(options, Stage::MapA);
  notify(options, Stage::MapB);
  const int threads = omp_get_max_threads();
  const int inner = std::max(1, threads / 2);
  // Each map's own parallel loops get half the threads; they nest inside the two sections.
  const int levels = omp_get_max_active_levels();
  if (inner > 1 && levels < 2) omp_set_max_active_levels(2);
#pragma omp parallel sections num_threads(2)
  {
#pragma omp section
    {
      omp_set_num_threads(inner);
      map_one(0);
    }
#pragma omp section
    {
      omp_set_num_threads(inner);
      map_one(1);
    }
  }
  if (inner > 1 && levels < 2) omp_set_max_active_levels(levels);
  for (const std::exception_ptr& e : error) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

MorphResult morph_meshes(const Mesh& A, const Mesh& B, const MorphOptions& options) {
  // The budget is the overlay's, checked from the vertex counts before the maps are made.
  run_stage(Stage::Overlay, [&] { check_budget(A, B, options.overlay.max_faces); });

  MorphResult result;
  map_both(A, B, options, result);

  // The feature stage remaps B so that paired points meet their partners on A's sphere.
  if (options.features != FeatureMode::Off || !options.feature_map.landmarks.empty()) {
    const Clock::time_point t0 = Clock::now();
    notify(options, Stage::Features);
    FeatureMapOptions fm = options.feature_map;
    fm.automatic = options.features != FeatureMode::Off;
    fm.refine = options.features == FeatureMode::Auto;
    fm.progress = nested_progress(options.progress, "features");
    result.features = run_stage(Stage::Features,
                                [&] { return feature_map(A, result.map_a, B, result.map_b, fm); });
    result.map_b = result.features.remap.map;
    result.seconds.features = seconds_since(t0);
  }

  // The maps were made on normalised copies; the overlay takes the input positions (the merged
  // mesh's PA, PB are in the input frames) and the unit vectors, which do not depend on the frame.
  Clock::time_point t0 = Clock::now();
  notify(options, Stage::Overlay);
  OverlayOptions overlay = options.overlay;
  if (options.progress || options.overlay.progress) {
    overlay.progress = [&options, nested = nested_progress(options.progress, "overlay")](
                           const std::string& stage, double fraction, const std::string& note) {
      if (nested) nested(stage, fraction, note);
      if (options.overlay.progress) options.overlay.progress(stage, fraction, note);
    };
  }
  result.overlay = run_stage(Stage::Overlay, [&] {
    return overlay_sphere_maps(A, result.map_a.S, B, result.map_b.S, overlay);
  });
  result.seconds.overlay = seconds_since(t0);

  t0 = Clock::now();
  notify(options, Stage::Check);
  result.invariants = check_merged_mesh(result.overlay.merged, A, B);
  result.seconds.check = seconds_since(t0);
  if (!result.invariants.ok) {
    throw Error(ErrorCode::OverlayFailed,
                result.invariants.failure.empty()
                    ? std::string("the merged mesh failed an invariant check")
                    : result.invariants.failure)
        .in_stage(Stage::Check);
  }
  return result;
}

}  // namespace spheremorph
