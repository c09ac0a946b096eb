// morph.h: the whole morph of two usable meshes: sphere map A, sphere map B, overlay, merged
// mesh, invariant checks. Reading, validation and export stay with the caller (the CLI's
// `morph` command reads, prepares, calls morph_meshes, and writes).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/names.h"
#include "spheremorph/overlay/merged_check.h"
#include "spheremorph/overlay/overlay.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {

/// How the two sphere maps are brought into correspondence before the overlay.
/// Off: none — both meshes are mapped in their own normalised frames and overlaid as they are
/// (the paper's "no alignment" baseline; kept forever). Auto: feature detection, alignment and
/// pairing (not built yet: asking for it is Error(InvalidArgument)).
enum class FeatureMode { Off, Auto };

inline constexpr auto kFeatureModeNames = make_name_table<FeatureMode>({
    {FeatureMode::Off, "off"},
    {FeatureMode::Auto, "auto"},
});
/// "off", "auto".
inline const char* feature_mode_name(FeatureMode mode) { return kFeatureModeNames.name(mode); }
/// nullopt when `name` is none of them.
inline std::optional<FeatureMode> parse_feature_mode(std::string_view name) {
  return kFeatureModeNames.parse(name);
}

struct MorphOptions {
  FeatureMode features = FeatureMode::Off;
  SphereMapOptions map;  ///< used for both meshes (its progress callback is wrapped per mesh)
  OverlayOptions overlay;
  /// Reported under the stages "map A", "map B" (the map's own stage leads the note: "init: ..."),
  /// "overlay" (the note names the overlay's stage) and "check".
  ProgressFn progress;
};

struct MorphSeconds {
  double map_a = 0, map_b = 0, overlay = 0, check = 0;
};

struct MorphResult {
  SphereMap map_a, map_b;
  Overlay overlay;              ///< overlay.merged is the morph
  MergedInvariants invariants;  ///< invariants.ok on success
  MorphSeconds seconds;
};

/// Maps A and B onto the sphere, overlays the maps and checks the merged mesh.
/// \throw Error(MapFailed / NotCertified) when a map fails, Error(TooLarge) over the face budget,
/// Error(OverlayFailed) when the merged mesh fails an invariant (the message names it),
/// Error(InvalidArgument) for FeatureMode::Auto (until the feature stage exists).
MorphResult morph_meshes(const Mesh& A, const Mesh& B, const MorphOptions& options = {});

}  // namespace spheremorph
