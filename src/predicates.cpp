// placeholder: being written
#include "spheremorph/predicates.h"

#include "spheremorph/errors.h"

namespace spheremorph {
int orient2d(double, double, double, double, double, double) { throw Error(ErrorCode::Internal, "not written yet"); }
int orient3d(const Point3&, const Point3&, const Point3&, const Point3&) { throw Error(ErrorCode::Internal, "not written yet"); }
bool collinear(const Point3&, const Point3&, const Point3&) { throw Error(ErrorCode::Internal, "not written yet"); }
}  // namespace spheremorph
