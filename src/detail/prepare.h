// The repairs and fixes of prepare(), without the validation around them.
#pragma once

#include <vector>

#include "spheremorph/repair.h"

namespace spheremorph::detail {

/// Applies the opt-in repairs of `options` and the lossless fixes to a copy of `soup`, appending
/// a note per step that changed something to `fixes`, and returns the result (all triangles).
/// Order: weld within weld_epsilon, weld exactly equal positions, collapse or drop faces that
/// repeat an index, split non-manifold, remove degenerate, keep the largest patch, reorient, fill
/// holes, drop unreferenced vertices, triangulate polygons, flip an inward closed mesh.
/// \throw Error(InvalidArgument) for a weld distance that is negative or not finite,
///        Error(BadIndex) for an index out of range, Error(BadPolygon) from triangulation.
PolygonSoup apply_fixes(const PolygonSoup& soup, const RepairOptions& options,
                        std::vector<FixNote>& fixes);

}  // namespace spheremorph::detail
