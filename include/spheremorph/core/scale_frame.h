// scale_frame.h: the power-of-two frame in which geometry far from unit size is computed.
//
// A mesh of size 1e-150 or 1e160 is as valid as one of size 1, but its areas, volumes and
// squared lengths underflow to 0 or overflow to infinity in doubles. Every stage that computes
// with positions therefore works on them multiplied by 2^-exponent, where the exponent brings the
// largest half-extent of the bounding box into [1, 2). A power of two is exact: the positions in
// the frame are the same points to every bit (but for coordinates more than 2^1000 times smaller
// than the mesh), every exact predicate keeps its sign, and scaling back gives the input bits.
// Meshes whose half-extent already lies in [2^-20, 2^20] keep exponent 0: they are computed as
// they are, so that results on meshes of ordinary size do not change.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

struct ScaleFrame {
  int exponent = 0;  ///< positions in the frame are the input's times 2^-exponent

  /// 1 in the frame is 2^exponent input units. Never throws.
  double unit() const { return std::ldexp(1.0, exponent); }
  bool identity() const { return exponent == 0; }
};

/// The largest half-width of the bounding box of the finite coordinates on any axis, formed as
/// hi/2 - lo/2 so that it cannot overflow (0 for no finite coordinate). Never throws.
double half_extent(const std::vector<std::array<double, 3>>& positions);
double half_extent(const Eigen::MatrixX3d& V);

/// The frame of positions whose finite coordinates have the largest half-extent `half_extent`
/// on any axis (0, or not finite: the identity). Never throws.
ScaleFrame scale_frame_for(double half_extent);

/// The frame of a point set: from the half-extents of the bounding box of its finite
/// coordinates. Never throws.
ScaleFrame scale_frame_of(const std::vector<std::array<double, 3>>& positions);
ScaleFrame scale_frame_of(const Eigen::MatrixX3d& V);

/// The frame of two meshes morphed into each other: the larger one's, so that the blend of the
/// two stays finite. Never throws.
ScaleFrame common_frame(ScaleFrame a, ScaleFrame b);

/// Positions into the frame (times 2^-exponent) and back (times 2^exponent), in place. Non-finite
/// coordinates stay as they are. Never throws.
void scale_into(std::vector<std::array<double, 3>>& positions, ScaleFrame frame);
void scale_into(Eigen::MatrixX3d& V, ScaleFrame frame);
void scale_back(std::vector<std::array<double, 3>>& positions, ScaleFrame frame);
void scale_back(Eigen::MatrixX3d& V, ScaleFrame frame);

/// A copy of `mesh` in `frame`. Never throws but std::bad_alloc.
Mesh scaled_into(const Mesh& mesh, ScaleFrame frame);

}  // namespace spheremorph
