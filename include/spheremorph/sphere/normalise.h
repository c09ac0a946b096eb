// normalise.h: the frame every sphere-map stage works in, and the way back to the input's frame.
//
// The centre is the area-weighted centroid of the surface (the centroid of the faces' centroids,
// each weighted by its area), the scale the largest distance of a vertex from that centre, so the
// centred mesh lies in the unit ball and touches its boundary. Every output that leaves the
// library in the input's frame goes back through `from_frame`.
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

struct Frame {
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double scale = 1.0;  ///< centred = (V - centre) / scale
};

/// The frame of a mesh.
/// \pre The mesh has vertices and faces, finite coordinates, indices in range, non-zero area.
/// \throw Error(InvalidArgument) when the mesh is empty (no vertex or no face), has a non-finite
///        coordinate or an index of F that is not a row of V.
/// \throw Error(ZeroArea) when the total area is zero.
Frame normalisation_frame(const Mesh& mesh);

/// (V - centre) / scale, row by row. \pre frame.scale > 0 (as normalisation_frame gives).
/// Never throws.
Eigen::MatrixX3d to_frame(const Frame& frame, const Eigen::MatrixX3d& V);

/// V * scale + centre, row by row (the inverse of to_frame up to rounding). Never throws.
Eigen::MatrixX3d from_frame(const Frame& frame, const Eigen::MatrixX3d& V);

/// The mesh in its own frame: same faces, positions to_frame(normalisation_frame(mesh), V); the
/// frame goes to `frame` when given.
/// \pre As normalisation_frame.
/// \throw Error(InvalidArgument) or Error(ZeroArea) as normalisation_frame.
Mesh centred_mesh(const Mesh& mesh, Frame* frame = nullptr);

}  // namespace spheremorph
