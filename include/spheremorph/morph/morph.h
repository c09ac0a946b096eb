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

/// In the order `--help` lists the modes.
inline constexpr auto kFeatureModeNames = make_name_table<FeatureMode>({
    {FeatureMode::Auto, "auto"},
    {FeatureMode::Off, "off"},
});
/// "auto", "off". Never throws.
inline const char* feature_mode_name(FeatureMode mode) { return kFeatureModeNames.name(mode); }
/// nullopt when `name` is none of them. Never throws.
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

/// Maps A and B onto the sphere, overlays the maps and checks the merged mesh. Every Error but
/// the one for FeatureMode::Auto says in stage() where it came from (MapA, MapB, Overlay, Check).
/// \pre A and B are usable meshes (closed, manifold, genus 0, outward, no zero-area face: what
///      prepare_usable_mesh returns).
/// \throw Error(InvalidArgument) for FeatureMode::Auto (until the feature stage exists; no
///        stage), or from a map (stage MapA / MapB) for bad options or a mesh that is not usable.
/// \throw Error(TooLarge) (stage Overlay) when the merged mesh is over the face budget: predicted
///        before the maps are made, or found while the overlay runs.
/// \throw Error(MapFailed), Error(NotCertified) or Error(ZeroArea) (stage MapA / MapB) as
///        map_to_sphere.
/// \throw Error(OverlayFailed) (stage Check) when the merged mesh fails an invariant (the message
///        names it).
/// \throw Error(Internal) when a map or the overlay breaks an invariant of its own (a bug, or a
///        mesh that is not usable).
MorphResult morph_meshes(const Mesh& A, const Mesh& B, const MorphOptions& options = {});

}  // namespace spheremorph
