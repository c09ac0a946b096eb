// repair.h: turning a soup into a usable triangle mesh — lossless fixes always, repairs on request.
//
// Lossless fixes (automatic, each reported): weld exactly equal positions, drop faces that repeat
// an index, drop unreferenced vertices, triangulate polygons (fan when convex, ear clipping
// otherwise), flip a mesh that validate() finds oriented inward (Orientation::Inward).
// Opt-in repairs (RepairOptions): weld within a distance, split non-manifold vertices and edges,
// remove zero-area faces, remove duplicate faces, split polygons that have no valid triangulation,
// keep the largest component, make the orientation consistent, fill holes; or all of the safe
// ones at once (auto_repair, `repair --auto`). See docs/repair.md.
#pragma once

#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/core/soup.h"
#include "spheremorph/prepare/validate.h"

namespace spheremorph {

struct RepairOptions {
  double weld_epsilon = 0;  ///< > 0: merge vertices closer than this (--weld EPS)
  bool split_nonmanifold =
      false;  ///< give each fan of a pinched vertex / non-manifold edge its own vertices
  bool remove_degenerate = false;  ///< drop zero-area faces
  bool largest_component = false;  ///< keep only the component with the most faces
  bool reorient = false;           ///< flip faces so neighbours agree (then outward by volume)
  bool fill_holes = false;         ///< triangulate each boundary loop
  /// Drop duplicate faces (the same vertex set as another face): of a back-to-back pair (the two
  /// orders of one cycle) both, of copies in one order all but the first.
  bool remove_duplicate_faces = false;
  /// Split each polygon that has no triangulation facing its way (bow-ties, corners overlapping in
  /// its plane) into triangles of non-zero area on its own corners (a fan, possibly folded), or,
  /// when it has none, drop it (leaving a hole for fill_holes).
  bool split_degenerate_polygons = false;
  /// Turn on every repair of auto_repair_options() (`repair --auto`).
  bool auto_repair = false;
};

/// The repairs of `repair --auto`, applied in apply_fixes' order: remove duplicate faces, split
/// non-manifold vertices and edges, remove zero-area faces, split degenerate polygons, keep the
/// largest component, reorient, fill holes. Not the weld within a distance (it needs a distance
/// that only the user knows). Never throws.
RepairOptions auto_repair_options();

/// `options` with the repairs of auto_repair_options() turned on when options.auto_repair.
/// Never throws.
RepairOptions effective_options(const RepairOptions& options);

/// One thing a fix or repair did, for the log and the JSON report.
struct FixNote {
  std::string step;  ///< "weld", "weld_left", "drop_repeating", "drop_unreferenced", "triangulate",
                     ///< "flip", ...
  std::int64_t count;   ///< how many elements it changed
  std::string message;  ///< one line for people
};

struct PrepareResult {
  PolygonSoup soup;         ///< the result: triangles, but for polygons that cannot be triangulated
  ValidationReport before;  ///< the input as read
  ValidationReport after;   ///< the result after fixes and repairs
  std::vector<FixNote> fixes;  ///< in the order applied
  /// The result is usable (what `repair` and the later stages need). Never throws.
  bool usable() const { return after.usable(); }
  /// The input itself is usable: as read, and still after the lossless fixes (the verdict of
  /// `check`, which agrees with meshcheck.py). A file that only the fixes make usable is not.
  /// Never throws.
  bool input_usable() const { return before.usable() && after.usable(); }
};

/// Validates the soup as read (`before`), applies the opt-in repairs of `options` (none by
/// default), then the lossless fixes, and validates the result (`after`). Never throws for a
/// readable soup: problems are in `after.problems`. A polygon that cannot be triangulated validly
/// (collinear corners, or corners that overlap in its plane) stays in `soup` as it is, and a
/// BAD_POLYGON problem names it (original face id and line or byte offset) and why, so `after`
/// is not usable.
/// \pre `options.weld_epsilon` is finite and >= 0; the soup's arrays agree and its indices are
///      in range (as every reader's soup).
/// \throw Error(InvalidArgument) for a negative or non-finite weld distance or a soup whose
///        arrays disagree (offsets, source or original-id arrays).
/// \throw Error(BadIndex) for an index out of range.
/// \throw Error(TooLarge) for about 2^30 or more corners, vertices or faces (the repairs use
///        32-bit ids and may add a vertex per corner).
PrepareResult prepare(const PolygonSoup& soup, const RepairOptions& options = {});

/// prepare() and to_mesh(), for the stages that need a usable mesh. `fixes`, when given,
/// receives the fixes applied (also when the result is not usable).
/// \throw Error(InvalidArgument), Error(BadIndex) or Error(TooLarge) as prepare().
/// \throw Error(code) with the code and message of the first problem of `after` when the result
///        is not usable: TooFew, NonFinite, FewIndices, ZeroArea, DuplicateFace, BadPolygon,
///        Components, NotClosed, NonManifoldEdge, NonManifoldVertex, NonOrientable,
///        InconsistentOrientation, Genus or ZeroVolume (never RepairFailed).
Mesh prepare_usable_mesh(const PolygonSoup& soup, const RepairOptions& options = {},
                         std::vector<FixNote>* fixes = nullptr);

}  // namespace spheremorph
