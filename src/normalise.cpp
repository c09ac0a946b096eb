// normalise.cpp: placeholder until its owner lands it.
#include "spheremorph/errors.h"
#include "spheremorph/normalise.h"
namespace spheremorph {
Frame normalisation_frame(const Mesh&) { throw Error(ErrorCode::Internal, "normalise: not yet"); }
Eigen::MatrixX3d to_frame(const Frame& f, const Eigen::MatrixX3d& V) { return (V.rowwise() - f.centre) / f.scale; }
Eigen::MatrixX3d from_frame(const Frame& f, const Eigen::MatrixX3d& V) { return (V * f.scale).rowwise() + f.centre; }
Mesh centred_mesh(const Mesh& m, Frame* out) { Frame f = normalisation_frame(m); if (out) *out = f; return Mesh{to_frame(f, m.V), m.F}; }
}
