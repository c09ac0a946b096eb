// morph_json.h: the JSON report of a morph (`spheremorph morph --report`).
#pragma once

#include <string>

#include "spheremorph/morph/morph.h"

namespace spheremorph {

/// The library's part of the morph report: both maps (sphere_map_json), the overlay's counts and
/// seconds, predicted vs actual merged size, and every invariant check, as a JSON object.
std::string morph_json(const MorphResult& result, const MorphOptions& options);

}  // namespace spheremorph
