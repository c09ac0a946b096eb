// morph.cpp: the morph of two usable meshes, end to end in the library: sphere map A, sphere map
// B, overlay, invariant checks (morph.h). Reading, preparing and writing stay with the caller.
#include "spheremorph/morph/morph.h"

#include <algorithm>
#include <chrono>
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

}  // namespace

MorphResult morph_meshes(const Mesh& A, const Mesh& B, const MorphOptions& options) {
  // The budget is the overlay's, checked from the vertex counts before the maps are made.
  run_stage(Stage::Overlay, [&] { check_budget(A, B, options.overlay.max_faces); });

  MorphResult result;
  Clock::time_point t0 = Clock::now();
  notify(options, Stage::MapA);
  // map_to_sphere certifies every map it returns: the overlay's walk is only correct on
  // bijective maps, and an uncertified one has already stopped the morph here.
  result.map_a =
      run_stage(Stage::MapA, [&] { return map_to_sphere(A, map_options_for(options, "map A")); });
  result.seconds.map_a = seconds_since(t0);

  t0 = Clock::now();
  notify(options, Stage::MapB);
  result.map_b =
      run_stage(Stage::MapB, [&] { return map_to_sphere(B, map_options_for(options, "map B")); });
  result.seconds.map_b = seconds_since(t0);

  // The feature stage remaps B so that paired points meet their partners on A's sphere.
  if (options.features != FeatureMode::Off || !options.feature_map.landmarks.empty()) {
    t0 = Clock::now();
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
  t0 = Clock::now();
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
