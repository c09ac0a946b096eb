// morph_json.h: the library's part of the morph report (`spheremorph morph --report`) as a JSON
// value.
#pragma once

#include "spheremorph/morph/morph.h"
#include "spheremorph/report/json.h"

namespace spheremorph {

/// `features`, both maps (sphere_map_json), the overlay's counts and seconds with predicted
/// against actual merged size, the merged mesh's counts by vertex origin, every invariant, and
/// `seconds` {map_a, map_b, overlay, check} (docs/morph.md lists the keys).
/// \pre `options` are those morph_meshes made `result` with.
/// Never throws.
Json morph_json(const MorphResult& result, const MorphOptions& options);

}  // namespace spheremorph
