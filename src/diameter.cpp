// diameter.cpp: placeholder.
#include "detail/diameter.h"
#include "spheremorph/errors.h"
namespace spheremorph::detail {
Diameter mesh_diameter(const Eigen::MatrixX3d&) { throw Error(ErrorCode::Internal, "diameter: not yet"); }
}
