// subdivide.h: 1-to-4 midpoint subdivision (genus and orientation preserved), for levels of detail
// in benchmarks and tests of large meshes.
#pragma once

#include "spheremorph/mesh.h"

namespace spheremorph {

/// Each triangle split into four at its edge midpoints (new vertices after the old ones, in edge
/// order); `levels` times. The surface does not change shape.
Mesh subdivide_midpoint(const Mesh& mesh, int levels = 1);

}  // namespace spheremorph
