// subdivide.h: 1-to-4 midpoint subdivision (genus and orientation preserved), for levels of detail
// in benchmarks and tests of large meshes.
#pragma once

#include "spheremorph/core/mesh.h"

namespace spheremorph {

/// Each triangle split into four at its edge midpoints (new vertices after the old ones, in edge
/// order: by (smaller, larger) vertex id, as detail::unique_edges); `levels` times. Face f of a
/// level becomes faces 4f..4f+3 (its three corners, then the middle), oriented as f. The surface
/// does not change shape. Linear time per level.
/// \pre levels >= 0; every index of F is a row of V.
/// \throw Error(InvalidArgument) for levels < 0 or, when levels > 0, an index out of range.
/// \throw Error(TooLarge) when the vertices no longer fit 32-bit indices.
Mesh subdivide_midpoint(const Mesh& mesh, int levels = 1);

}  // namespace spheremorph
