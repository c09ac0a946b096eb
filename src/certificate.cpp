// certificate.cpp: placeholder until its owner lands it.
#include "spheremorph/errors.h"
#include "spheremorph/certificate.h"
namespace spheremorph {
SphereCertificate certify_sphere_map(const Eigen::MatrixX3i&, const Eigen::MatrixX3d&) { throw Error(ErrorCode::Internal, "certificate: not yet"); }
DistortionStats map_distortion(const Mesh&, const Eigen::MatrixX3d&) { return {}; }
double signed_spherical_area(const Eigen::Vector3d&, const Eigen::Vector3d&, const Eigen::Vector3d&) { return 0; }
std::int64_t count_folded_faces(const Eigen::MatrixX3i&, const Eigen::MatrixX3d&) { throw Error(ErrorCode::Internal, "certificate: not yet"); }
}
