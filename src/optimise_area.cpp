// optimise_area.cpp: placeholder until its owner lands it.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_optimise.h"
namespace spheremorph {
AreaOptimiseResult optimise_area(const Mesh&, Eigen::MatrixX3d&, const OptimiseOptions&) { throw Error(ErrorCode::Internal, "area: not yet"); }
}
