// optimise_paper.cpp: placeholder.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_optimise.h"
namespace spheremorph {
double paper_objective(const Mesh&, const Eigen::MatrixX3d&, bool) { return 0; }
OptimiseResult optimise_paper(const Mesh&, Eigen::MatrixX3d&, const OptimiseOptions&) { throw Error(ErrorCode::Internal, "optimise: not yet"); }
}
