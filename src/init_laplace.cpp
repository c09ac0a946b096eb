// init_laplace.cpp: placeholder until its owner lands it.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_init.h"
namespace spheremorph {
InitResult laplace_init(const Mesh&, const LaplaceInitOptions&) { throw Error(ErrorCode::Internal, "laplace: not yet"); }
}
