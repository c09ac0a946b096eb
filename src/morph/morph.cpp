// morph.cpp: the morph of two usable meshes, end to end in the library: sphere map A, sphere map
// B, overlay, invariant checks (morph.h). Reading, preparing and writing stay with the caller.
#include "spheremorph/morph/morph.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

using detail::Clock;
using detail::seconds_since;

/// The map options for one mesh: the caller's, with progress reported as stage "map A" (or B)
/// to the morph's callback and, prefixed the same way, to the map options' own callback.
SphereMapOptions map_options_for(const MorphOptions& options, const std::string& stage) {
  SphereMapOptions o = options.map;
  if (!options.progress && !options.map.progress) return o;
  o.progress = [&options, stage](const std::string& map_stage, double fraction,
                                 const std::string& note) {
    const std::string what = note.empty() ? map_stage : map_stage + ": " + note;
    if (options.progress) options.progress(stage, fraction, what);
    if (options.map.progress) options.map.progress(stage + " " + map_stage, fraction, note);
  };
  return o;
}

/// Maps one mesh and insists on a certified map: the overlay's walk is only correct on
/// bijective maps, so an uncertified one stops the morph here, with the certificate's reason.
SphereMap certified_map(const Mesh& mesh, const MorphOptions& options, const std::string& stage,
                        const char* which) {
  SphereMap map = map_to_sphere(mesh, map_options_for(options, stage));
  if (!map.certificate.certified) {
    throw Error(ErrorCode::NotCertified,
                std::string("the sphere map of ") + which + " failed its certificate" +
                    (map.certificate.failure.empty() ? "" : ": " + map.certificate.failure));
  }
  return map;
}

void notify(const MorphOptions& options, const std::string& stage) {
  if (options.progress) options.progress(stage, -1, "");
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

const char* feature_mode_name(FeatureMode mode) {
  switch (mode) {
    case FeatureMode::Off:
      return "off";
    case FeatureMode::Auto:
      return "auto";
  }
  return "unknown";
}

std::optional<FeatureMode> parse_feature_mode(std::string_view name) {
  if (name == "off") return FeatureMode::Off;
  if (name == "auto") return FeatureMode::Auto;
  return std::nullopt;
}

MorphResult morph_meshes(const Mesh& A, const Mesh& B, const MorphOptions& options) {
  if (options.features == FeatureMode::Auto) {
    throw Error(ErrorCode::InvalidArgument,
                "feature detection is not built yet (use --features off)");
  }
  check_budget(A, B, options.overlay.max_faces);

  MorphResult result;
  Clock::time_point t0 = Clock::now();
  notify(options, "map A");
  result.map_a = certified_map(A, options, "map A", "A");
  result.seconds.map_a = seconds_since(t0);

  t0 = Clock::now();
  notify(options, "map B");
  result.map_b = certified_map(B, options, "map B", "B");
  result.seconds.map_b = seconds_since(t0);

  // The maps were made on normalised copies; the overlay takes the input positions (the merged
  // mesh's PA, PB are in the input frames) and the unit vectors, which do not depend on the frame.
  t0 = Clock::now();
  notify(options, "overlay");
  OverlayOptions overlay = options.overlay;
  if (options.progress || options.overlay.progress) {
    overlay.progress = [&options](const std::string& stage, double fraction,
                                  const std::string& note) {
      if (options.progress) options.progress("overlay", fraction, stage);
      if (options.overlay.progress) options.overlay.progress(stage, fraction, note);
    };
  }
  result.overlay = overlay_sphere_maps(A, result.map_a.S, B, result.map_b.S, overlay);
  result.seconds.overlay = seconds_since(t0);

  t0 = Clock::now();
  notify(options, "check");
  result.invariants = check_merged_mesh(result.overlay.merged, A, B);
  result.seconds.check = seconds_since(t0);
  if (!result.invariants.ok) {
    throw Error(ErrorCode::OverlayFailed,
                result.invariants.failure.empty()
                    ? std::string("the merged mesh failed an invariant check")
                    : result.invariants.failure);
  }
  return result;
}

}  // namespace spheremorph
