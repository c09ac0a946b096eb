// steps.h: the steps of detect_features (features.h), each over the plain data of the one before,
// and the per-mesh quantities they share.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/features/features.h"

namespace spheremorph::detail {

/// What every step needs of the mesh: face areas and normals, vertex areas, the vertex graph.
struct Surface {
  Eigen::VectorXd face_area;     ///< #F
  Eigen::MatrixX3d face_normal;  ///< #F × 3, unit
  Eigen::VectorXd vertex_area;   ///< #V: a third of each incident face
  double area = 0;
  /// The vertex graph in compressed rows: the neighbours of v are
  /// neighbour[offset[v]] .. neighbour[offset[v + 1] − 1], sorted.
  std::vector<std::int32_t> offset, neighbour;
  /// Face-to-face across each local edge (3 f + j: the face across the edge from corner j to
  /// corner j + 1), from mesh_adjacency.
  std::vector<std::int32_t> across;
};

/// \pre `mesh` is closed, manifold and oriented (mesh_adjacency throws Error(Internal) if not).
Surface surface_of(const Mesh& mesh);

/// The region of every face: hysteresis growth of concave regions on I, convex regions between
/// them, creases cutting both, small regions merged. Regions numbered largest first.
/// `concave` receives, per region, whether it grew from concave faces.
Eigen::VectorXi face_regions(const Mesh& mesh, const Surface& s, const Eigen::VectorXd& intensity,
                             const FeatureOptions& options, std::vector<bool>& concave);

/// The nodes and edges of the region graph (geodesic lengths by the heat method, the reduction),
/// and each vertex's region (that of its largest incident face).
void region_graph(const Mesh& mesh, const Surface& s, const Eigen::VectorXi& face_region,
                  const std::vector<bool>& concave, const Eigen::VectorXd& intensity,
                  const FeatureOptions& options, Features& out);

/// The feature points of every region (Definition 2), into out.points.
void feature_points(const Mesh& mesh, const Surface& s, const FeatureOptions& options,
                    Features& out);

}  // namespace spheremorph::detail
