// mesh.h: the one triangle-mesh type every stage after validation works on.
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/soup.h"

namespace spheremorph {

/// A triangle mesh: V is #V × 3 positions, F is #F × 3 vertex indices (counter-clockwise seen
/// from outside for a usable mesh).
struct Mesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

/// The mesh of an all-triangle soup.
/// \pre Every index of `triangles` is in [0, #V) (as PolygonSoup guarantees).
/// \throw Error(Internal) if a face is not a triangle.
Mesh to_mesh(const PolygonSoup& triangles);

/// The soup of a mesh (faces become triangles, no source information).
/// \pre Every index of F is a row of V (not checked; the soup would break its own invariant).
/// Never throws.
PolygonSoup to_soup(const Mesh& mesh, const std::string& name = "");

}  // namespace spheremorph
