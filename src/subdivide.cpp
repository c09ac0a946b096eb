// subdivide.cpp: placeholder.
#include "spheremorph/subdivide.h"
#include "spheremorph/errors.h"
namespace spheremorph {
Mesh subdivide_midpoint(const Mesh&, int) { throw Error(ErrorCode::Internal, "subdivide: not yet"); }
}
