// mesh.h: the one triangle-mesh type every stage after validation works on.
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/soup.h"

namespace spheremorph {

/// A triangle mesh: V is #V by 3 positions, F is #F by 3 vertex indices (counter-clockwise seen
/// from outside for a usable mesh).
struct Mesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

/// The mesh of an all-triangle soup. \throw Error(Internal) if a face is not a triangle.
Mesh to_mesh(const PolygonSoup& triangles);

/// The soup of a mesh (faces become triangles, no source information).
PolygonSoup to_soup(const Mesh& mesh, const std::string& name = "");

}  // namespace spheremorph
