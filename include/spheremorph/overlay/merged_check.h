// merged_check.h: the invariants of a merged mesh (design.md, invariants 3 and 4), checked on
// every run and reported.
#pragma once

#include <cstdint>
#include <string>

#include "spheremorph/core/mesh.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph {

struct MergedInvariants {
  // Topology of F.
  bool closed = false;     ///< every edge in exactly two faces
  bool manifold = false;   ///< edge- and vertex-manifold (one fan of faces around each vertex)
  bool oriented = false;   ///< every edge used once in each direction
  bool connected = false;  ///< one component
  std::int64_t euler = 0;  ///< V - E + F (2 for genus 0)
  bool genus0 = false;     ///< closed, manifold, connected and euler == 2
  // Containment.
  double bary_min_a = 0, bary_min_b = 0;  ///< smallest barycentric coordinate (>= -1e-12)
  double bary_sum_error = 0;              ///< largest |sum - 1| over A and B (<= 1e-12)
  /// Largest distance of a merged face's corner (PA) from the plane of the face of A the merged
  /// face lies in, divided by the bounding-box diagonal of A (<= 1e-9); the same for B with PB.
  double surface_distance_a = 0, surface_distance_b = 0;
  /// Sum of the signed spherical areas of the merged faces (positions S) over 4π (1 within 1e-9),
  /// and the number of merged faces whose rounded sphere positions turn clockwise.
  double sphere_area_sum_over_4pi = 0;
  std::int64_t negative_sphere_faces = 0;
  /// Merged vertices of origin VertexA whose PA is not exactly A's vertex (0), same for B.
  std::int64_t inexact_input_vertices = 0;
  bool ok = false;
  std::string failure;  ///< the first failed check, naming faces or vertices; "" when ok
};

/// Checks every invariant of `merged` against the inputs A and B (input frames).
/// \pre A and B are the meshes `merged` was made from (every index of their F a row of their V).
/// Never throws: sizes, ids and indices of `merged` that do not fit are reported in `failure`.
MergedInvariants check_merged_mesh(const MergedMesh& merged, const Mesh& A, const Mesh& B);

}  // namespace spheremorph
