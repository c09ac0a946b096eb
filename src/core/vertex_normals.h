// vertex_normals.h: unit vertex normals that exist for every vertex, also where faces have zero
// area (a merged mesh collapses vertices onto one point of a surface): what the morph GLB needs
// (glTF requires unit normals) and what the renderer shades with.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace spheremorph::detail {

/// Unit vertex normals of the mesh (F, P), as float32 xyz. Area-weighted (the sum of the faces'
/// cross products); a vertex whose faces all have zero area or whose normals cancel falls back to
/// the corner-angle-weighted sum of its faces' unit normals, then to the direction from the
/// centroid of all vertices, then to +z. \pre every index of F is a row of P.
std::vector<float> unit_vertex_normals(const Eigen::MatrixX3d& P, const Eigen::MatrixX3i& F);

}  // namespace spheremorph::detail
