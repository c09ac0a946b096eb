// mesh_adjacency.h: the face-to-face and edge structure of a closed, oriented, manifold triangle
// mesh, as flat arrays (what the overlay's walks step through).
//
// Corner j of face f is F(f, j); local edge j of f runs from corner j to corner j + 1 (mod 3), so
// f lies on its left. Each undirected edge has an id; its canonical direction is the one in which
// it appears in `edge_face` (the left face of the canonical direction), the other face is on its
// right.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace spheremorph::detail {

struct MeshAdjacency {
  std::int32_t vertices = 0, faces = 0, edge_count = 0;
  std::vector<std::int32_t> neighbour;    ///< 3 f + j: the face across local edge j of f
  std::vector<std::int8_t> neighbour_at;  ///< 3 f + j: that edge's local index in the neighbour
  std::vector<std::int32_t> edge_of;      ///< 3 f + j: the undirected edge id of local edge j
  std::vector<std::array<std::int32_t, 2>> edges;  ///< edge id: (from, to), canonical direction
  std::vector<std::int32_t> edge_face;             ///< edge id: 3 f + j of the canonical direction
  std::vector<std::int32_t> vertex_face;           ///< vertex: 3 f + j of one corner at the vertex

  /// The face on the left of the edge's canonical direction, and the one on its right.
  std::int32_t left_face(std::int32_t e) const { return edge_face[e] / 3; }
  std::int32_t right_face(std::int32_t e) const { return neighbour[edge_face[e]]; }
};

/// The adjacency of a closed, edge-manifold, consistently oriented mesh with `vertex_count`
/// vertices, every vertex used. Linear time. \throw Error(Internal) naming the edge or vertex
/// when the mesh is not closed, not manifold, not oriented, or has an unused vertex.
MeshAdjacency mesh_adjacency(const Eigen::MatrixX3i& F, std::int64_t vertex_count);

}  // namespace spheremorph::detail
