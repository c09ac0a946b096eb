// merged_mesh.h: the merged mesh of two sphere maps (paper §4), the one structure the overlay
// produces and interpolation and export consume.
//
// Every merged vertex is a vertex of A, a vertex of B, a vertex of both (they coincide on the
// sphere), or the crossing of an edge of A with an edge of B. Each lies in one face of A and one
// face of B, with barycentric coordinates there obtained by central projection (the ray from the
// sphere's centre through the point, intersected with the plane of the face's three sphere
// points). PA and PB are those coordinates applied to the input positions of A and of B, in the
// input frames: the merged mesh with positions PA is surface A exactly (up to rounding), with PB
// surface B. Each merged face lies inside one face of A and one face of B (cell_face_a/b).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/names.h"

namespace spheremorph {

enum class MergedOrigin : std::uint8_t {
  VertexA = 0,   ///< a vertex of A only
  VertexB = 1,   ///< a vertex of B only
  VertexAB = 2,  ///< a vertex of A and a vertex of B at the same point of the sphere
  Crossing = 3,  ///< the crossing of the interiors of an edge of A and an edge of B
};

inline constexpr auto kMergedOriginNames = make_name_table<MergedOrigin>({
    {MergedOrigin::VertexA, "vertex_a"},
    {MergedOrigin::VertexB, "vertex_b"},
    {MergedOrigin::VertexAB, "vertex_ab"},
    {MergedOrigin::Crossing, "crossing"},
});
/// "vertex_a", "vertex_b", "vertex_ab", "crossing". Never throws.
inline const char* merged_origin_name(MergedOrigin origin) {
  return kMergedOriginNames.name(origin);
}

struct MergedMesh {
  Eigen::MatrixX3i F;   ///< merged triangles, counter-clockwise seen from outside
  Eigen::MatrixX3d PA;  ///< positions on surface A, A's input frame
  Eigen::MatrixX3d PB;  ///< positions on surface B, B's input frame
  Eigen::MatrixX3d S;   ///< positions on the unit sphere (where the two maps meet)

  /// Per merged vertex: where it came from.
  std::vector<MergedOrigin> origin;
  /// Per merged vertex, ids into the inputs, -1 where not applicable:
  ///   VertexA (a, -1, -1, -1); VertexB (-1, -1, b, -1); VertexAB (a, -1, b, -1);
  ///   Crossing (a0, a1, b0, b1): the edge a0-a1 of A crosses the edge b0-b1 of B.
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 4, Eigen::RowMajor> source;

  /// Per merged vertex: a face of A containing it and its barycentric coordinates there (in the
  /// order of that face's corners; each >= 0, summing to 1), and the same for B.
  std::vector<std::int32_t> face_a, face_b;
  Eigen::MatrixX3d bary_a, bary_b;

  /// Per merged face: the face of A and the face of B it lies inside.
  std::vector<std::int32_t> cell_face_a, cell_face_b;

  /// The faces of A and of B, as the overlay read them: face_a, cell_face_a index the rows of
  /// FA, face_b, cell_face_b those of FB, and their corners are the ids of `source`. With them
  /// the merged mesh says, for each vertex, which input vertices it is a blend of (the arap
  /// interpolation solves on the inputs and carries the result over). Empty where a merged mesh
  /// is made by hand; whatever consumes them then does without.
  Eigen::MatrixX3i FA, FB;

  /// #V (the rows of PA). Never throws.
  std::int64_t vertex_count() const { return PA.rows(); }
  /// #F. Never throws.
  std::int64_t face_count() const { return F.rows(); }
};

}  // namespace spheremorph
