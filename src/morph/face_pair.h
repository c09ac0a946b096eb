// face_pair.h: whether two triangles meet where their common corners do not explain it, the exact
// decision behind self_intersections (spheremorph/morph/self_intersections.h). Private: the
// public entry points take a mesh.
#pragma once

#include <array>

#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {

/// The three corner positions of a face, in its order.
using FaceCorners = std::array<Point3, 3>;

/// True when the closed point sets of the faces f and g (a triangle, or the segment or point that
/// collinear corners span) meet outside E: the corner positions they have in common and the
/// segments between those (self_intersections.h states the cases). Exact: every decision is a
/// sign of orient3d, orient2d or collinear, or a comparison of coordinates.
/// \pre every coordinate is finite. Never throws then.
bool faces_meet(const FaceCorners& f, const FaceCorners& g);

}  // namespace spheremorph::detail
