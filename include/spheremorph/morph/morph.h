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
#include "spheremorph/features/feature_map.h"
#include "spheremorph/overlay/merged_check.h"
#include "spheremorph/overlay/overlay.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {

/// How the two sphere maps are brought into correspondence before the overlay (features/,
/// docs/features.md).
/// Off: none, both meshes mapped in their own normalised frames and overlaid as they are (the
/// paper's "no alignment" baseline; user landmarks, when given, still remap B).
/// Paper: the paper's method (§5, Figure 6): features, alignment from the top-3 regions, region and
/// feature-point pairs, B remapped so that paired points meet.
/// Auto: Paper followed by the dense refinement (proximity pairs on the aligned shapes).
enum class FeatureMode { Off, Auto, Paper };
/// In the order `--help` lists the modes.
inline constexpr auto kFeatureModeNames = make_name_table<FeatureMode>({
    {FeatureMode::Auto, "auto"},
    {FeatureMode::Paper, "paper"},
    {FeatureMode::Off, "off"},
});
/// "auto", "paper", "off". Never throws.
inline const char* feature_mode_name(FeatureMode mode) { return kFeatureModeNames.name(mode); }
/// nullopt when `name` is none of them. Never throws.
inline std::optional<FeatureMode> parse_feature_mode(std::string_view name) {
  return kFeatureModeNames.parse(name);
}

struct MorphOptions {
  FeatureMode features = FeatureMode::Auto;
  SphereMapOptions map;  ///< used for both meshes (its progress callback is wrapped per mesh)
  /// The feature stage's parameters (and the user landmarks); `automatic` and `refine` are set
  /// from `features`.
  FeatureMapOptions feature_map;
  OverlayOptions overlay;
  /// Reported under the stages "map A", "map B" (the map's own stage leads the note: "init: ..."),
  /// "overlay" (the note names the overlay's stage) and "check". The two maps may run side by
  /// side (morph_meshes), so this and map.progress may be called from two threads at once.
  ProgressFn progress;
};

/// Seconds of each stage; map_a and map_b overlap when the maps ran side by side.
struct MorphSeconds {
  double map_a = 0, map_b = 0, features = 0, overlay = 0, check = 0;
};

struct MorphResult {
  SphereMap map_a, map_b;  ///< map_b is B's map after the feature stage (the one overlaid)
  /// The feature stage: features, correspondence, pairs, remap (empty with features off and no
  /// landmarks).
  FeatureMapResult features;
  Overlay overlay;              ///< overlay.merged is the morph
  MergedInvariants invariants;  ///< invariants.ok on success
  MorphSeconds seconds;
};

/// Maps A and B onto the sphere (at the same time, each on half of OpenMP's threads, when there
/// are two threads or more and the smaller mesh has at least half the larger's vertices: the
/// same maps, sooner), runs the feature stage (unless features are off and there are no
/// landmarks: feature_map), overlays the maps and checks the merged mesh. Every Error says in
/// stage() where it came from (MapA, MapB, Features, Overlay, Check).
/// \pre A and B are usable meshes (closed, manifold, genus 0, outward, no zero-area face: what
///      prepare_usable_mesh returns).
/// \throw Error(InvalidArgument) from a map (stage MapA / MapB) for bad options or a mesh that is
///        not usable, or (stage Features) for a bad landmark (named).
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
