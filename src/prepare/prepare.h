// The repairs and fixes of prepare(), without the validation around them. The weld they start
// with is declared in weld.h, included here so that users of the steps see all of them.
#pragma once

#include <vector>

#include "prepare/weld.h"
#include "prepare/weld_guard.h"
#include "spheremorph/prepare/repair.h"

namespace spheremorph::detail {

/// Checks what prepare() needs of its arguments before it reads anything.
/// \throw Error(InvalidArgument) for a weld distance that is negative or not finite, or arrays
///        of the soup that disagree; Error(BadIndex) for an index out of range; Error(TooLarge)
///        for more corners or vertices than the repairs' 32-bit ids hold.
void check_input(const PolygonSoup& soup, const RepairOptions& options);

/// Applies the opt-in repairs of `options` and the lossless fixes to a copy of `soup`, appending
/// a note per step that changed something to `fixes`, and returns the result: all triangles but
/// the polygons that cannot be triangulated, which stay as they are, get a "triangulate" note
/// with count 0, and a BAD_POLYGON Diagnostic in `problems` (when not null).
/// Order: weld within weld_epsilon, weld exactly equal positions (where that keeps the mesh
/// manifold), collapse or drop faces that repeat an index, remove duplicate faces, split
/// non-manifold, remove degenerate, split degenerate polygons, keep the largest patch, reorient,
/// fill holes, drop unreferenced vertices, triangulate polygons. `options.auto_repair` turns on
/// every repair of auto_repair_options() first. (The last lossless fix, flipping an
/// inward mesh, needs the validation of the result: prepare() does it with flip_if_inward.)
/// \throw what check_input throws.
PolygonSoup apply_fixes(const PolygonSoup& soup, const RepairOptions& options,
                        std::vector<FixNote>& fixes, std::vector<Diagnostic>* problems = nullptr);

/// The lossless flip: when `report` (validate(soup)) says Orientation::Inward, reverses every
/// face of `soup`, appends a "flip" note and replaces `report` by the validation of the flipped
/// soup, so the decision and the report use one criterion. Returns whether it flipped.
bool flip_if_inward(PolygonSoup& soup, ValidationReport& report, std::vector<FixNote>& fixes);

/// Puts the BAD_POLYGON problems of apply_fixes into `report` (the validation of its result) at
/// their place in validate()'s order, replacing the BAD_POLYGON problem validate() found for the
/// same polygons.
void add_polygon_problems(ValidationReport& report, const std::vector<Diagnostic>& problems);

}  // namespace spheremorph::detail
