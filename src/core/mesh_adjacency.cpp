// mesh_adjacency.cpp: twins of half-edges by a per-vertex list of outgoing half-edges (counting
// sort by origin), so each twin is found by scanning one vertex's few outgoing edges: linear
// time and no hashing.
#include "core/mesh_adjacency.h"

#include <string>

#include "spheremorph/core/errors.h"

namespace spheremorph::detail {

MeshAdjacency mesh_adjacency(const Eigen::MatrixX3i& F, std::int64_t vertex_count) {
  MeshAdjacency adj;
  const std::int64_t nf = F.rows();
  if (nf > INT32_MAX / 3 || vertex_count > INT32_MAX) {
    throw Error(ErrorCode::TooLarge, "mesh_adjacency: more than 2^31 half-edges");
  }
  adj.vertices = static_cast<std::int32_t>(vertex_count);
  adj.faces = static_cast<std::int32_t>(nf);
  const std::int32_t nh = static_cast<std::int32_t>(3 * nf);
  auto origin = [&](std::int32_t h) { return F(h / 3, h % 3); };
  auto target = [&](std::int32_t h) { return F(h / 3, (h % 3 + 1) % 3); };

  // Outgoing half-edges of each vertex (CSR).
  std::vector<std::int32_t> start(vertex_count + 1, 0), out(nh);
  for (std::int32_t h = 0; h < nh; ++h) ++start[origin(h) + 1];
  for (std::int64_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  {
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::int32_t h = 0; h < nh; ++h) out[fill[origin(h)]++] = h;
  }
  adj.vertex_face.assign(vertex_count, -1);
  for (std::int64_t v = 0; v < vertex_count; ++v) {
    if (start[v] == start[v + 1]) {
      throw Error(ErrorCode::Internal, "mesh_adjacency: vertex " + std::to_string(v) + " unused");
    }
    adj.vertex_face[v] = out[start[v]];
  }

  adj.neighbour.assign(nh, -1);
  adj.neighbour_at.assign(nh, -1);
  adj.edge_of.assign(nh, -1);
  adj.edges.reserve(nh / 2);
  adj.edge_face.reserve(nh / 2);
  for (std::int32_t h = 0; h < nh; ++h) {
    if (adj.neighbour[h] >= 0) continue;
    const std::int32_t u = origin(h), w = target(h);
    std::int32_t twin = -1;
    for (std::int32_t k = start[w]; k < start[w + 1]; ++k) {
      const std::int32_t g = out[k];
      if (target(g) != u) continue;
      if (twin >= 0 || g == h) twin = -2;  // two twins: not edge-manifold
      if (twin == -1) twin = g;
    }
    for (std::int32_t k = start[u]; k < start[u + 1] && twin >= 0; ++k) {
      if (out[k] != h && target(out[k]) == w) twin = -3;  // the same direction twice
    }
    if (twin < 0 || adj.neighbour[twin] >= 0) {
      throw Error(ErrorCode::Internal,
                  "mesh_adjacency: edge (" + std::to_string(u) + ", " + std::to_string(w) + ") " +
                      (twin == -1 ? "has one face (not closed)"
                                  : "is not manifold or not consistently oriented"));
    }
    const std::int32_t e = adj.edge_count++;
    adj.edges.push_back({u, w});
    adj.edge_face.push_back(h);
    adj.neighbour[h] = twin / 3;
    adj.neighbour_at[h] = static_cast<std::int8_t>(twin % 3);
    adj.neighbour[twin] = h / 3;
    adj.neighbour_at[twin] = static_cast<std::int8_t>(h % 3);
    adj.edge_of[h] = adj.edge_of[twin] = e;
  }
  return adj;
}

}  // namespace spheremorph::detail
