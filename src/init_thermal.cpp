// init_thermal.cpp: placeholder until its owner lands it.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_init.h"
namespace spheremorph {
InitResult thermal_init(const Mesh&, const ThermalInitOptions&) { throw Error(ErrorCode::Internal, "thermal: not yet"); }
}
