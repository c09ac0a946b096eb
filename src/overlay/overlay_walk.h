// overlay_walk.h: every edge of one sphere map (the walker) walked through the faces of another
// (the ground), recording what it meets in order. The first half of the overlay.
//
// A walk of the arc r -> s (walker vertices) starts at r's location in the ground mesh and steps
// face to face through shared edges. It meets, in order: crossings of the interior of a ground
// edge, and ground vertices lying inside the arc; between two such events (and before the first,
// after the last) it runs through the interior of one ground face or along a ground edge. It ends
// at s's location. Every decision is the sign of orient_sphere or same_ray on input points
// (r, s and ground vertices), so the geometry the walk sees is exact and one walk cannot
// contradict another.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh_adjacency.h"
#include "spheremorph/core/progress.h"

namespace spheremorph::detail {

/// Where a point of the sphere lies in a mesh: at a vertex, inside an edge, or inside a face.
struct MeshLocation {
  enum Kind : std::int8_t { Vertex = 0, Edge = 1, Face = 2 };
  Kind kind = Face;
  std::int32_t id = -1;  ///< vertex, undirected edge or face id
  bool operator==(const MeshLocation&) const = default;
};

/// Something a walked arc meets inside it: a ground vertex, or the interior of a ground edge.
struct WalkEvent {
  enum Kind : std::int8_t { GroundVertex = 0, Crossing = 1 };
  Kind kind;
  std::int32_t id;  ///< ground vertex, or ground undirected edge id
};

/// The ground faces on the left and on the right of a piece of a walked arc: equal when the piece
/// runs inside a face, the two faces of a ground edge when it runs along that edge.
struct WalkSpan {
  std::int32_t left, right;
  bool along_edge() const { return left != right; }
};

/// The walks of all walker edges, each in the edge's canonical direction (MeshAdjacency::edges).
struct EdgeWalks {
  std::vector<std::int64_t> event_start;  ///< per walker edge e: its events are
  std::vector<std::int32_t> event_count;  ///<   events[event_start[e] .. + event_count[e]]
  std::vector<std::int64_t> span_start;   ///< and its spans spans[span_start[e] .. + count + 1]
  std::vector<WalkEvent> events;          ///< (in the order the edges were walked)
  std::vector<WalkSpan> spans;
  std::vector<MeshLocation> vertex_location;  ///< per walker vertex, in the ground mesh
  std::int64_t crossings = 0;                 ///< Crossing events in all
  std::int64_t ground_vertex_events = 0;      ///< GroundVertex events in all
};

struct WalkMesh {
  const Eigen::MatrixX3i& F;
  const Eigen::MatrixX3d& S;  ///< unit vectors, one per vertex
  const MeshAdjacency& adj;
};

/// Walks every edge of `walker` through `ground`, visiting walker vertices breadth-first so each
/// walk starts where an earlier one ended (the first vertex is located by a scan of the ground
/// faces). \throw Error(TooLarge) once more than `max_crossings` crossings are found (0 = no
/// limit), Error(Internal) when the maps are not bijective or two walks disagree about where a
/// vertex is. Progress goes to `progress` as (`stage`, fraction, ""): at 0, every 65536 edges, and
/// at 1.
EdgeWalks walk_edges(const WalkMesh& walker, const WalkMesh& ground, std::int64_t max_crossings,
                     const ProgressFn& progress, const std::string& stage);

/// The location of point x in `ground` by testing every face (linear; used once per walk set).
MeshLocation locate_by_scan(const WalkMesh& ground, const Eigen::Vector3d& x);

}  // namespace spheremorph::detail
