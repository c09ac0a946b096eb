// sphere_rings.cpp: placeholder.
#include "detail/sphere_rings.h"
#include "spheremorph/errors.h"
namespace spheremorph::detail {
VertexRings vertex_rings(const Eigen::MatrixX3i&, std::int64_t) { throw Error(ErrorCode::Internal, "rings: not yet"); }
Colouring colour_vertices(const VertexRings&) { throw Error(ErrorCode::Internal, "rings: not yet"); }
double move_towards(int, const Eigen::Vector3d&, Eigen::MatrixX3d&, const VertexRings&, double) { return 0; }
}
