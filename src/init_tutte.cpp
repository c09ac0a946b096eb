// init_tutte.cpp: placeholder.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_init.h"
namespace spheremorph {
InitResult tutte_init(const Mesh&, const TutteInitOptions&) { throw Error(ErrorCode::Internal, "tutte: not yet"); }
}
