// overlay.h: the merged triangulation of two sphere maps (paper §4).
//
// Input: two meshes (faces and input positions) and their certified sphere maps (unit vectors
// SA, SB, one per vertex, every face exactly positively oriented). Output: the merged mesh whose
// vertices are the vertices of A, the vertices of B and every crossing of an edge of A with an
// edge of B, and whose edges are the pieces of both edge sets (merged_mesh.h).
//
// Method: each edge of A is walked through the faces of B, face to face through shared edges,
// starting from the location of its first vertex (the vertices are visited in breadth-first
// order, so every walk starts where an earlier one ended), and each edge of B through A: O(E + K)
// for E edges and K crossings. Every topological decision is the sign of an exact predicate
// (predicates.h) on input points only, never on a constructed crossing point, so the two walks
// cannot contradict each other. Degenerate configurations are exact, not perturbed away: a vertex
// of B on an edge or a vertex of A (coincident vertices become one merged vertex), edges of A and
// B overlapping along a common piece, A = B. Two vertices coincide when their sphere points are
// the same ray (exactly proportional coordinates).
//
// Each merged face is a cell: the intersection of a face of A and a face of B, a strictly convex
// spherical polygon of 3 to 6 corners, which is fanned into triangles.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph {

/// Crossings, vertices and faces of a merged mesh (predicted or actual).
struct OverlaySize {
  std::int64_t crossings = 0, vertices = 0, faces = 0;
};

/// The merged size of two near-uniform sphere maps of nA and nB vertices, from the counts alone
/// (before the maps are made): crossings K = 6.6·sqrt(nA·nB), vertices nA + nB + K, faces
/// 2·vertices − 4. A lenient first estimate for the budget: the default equiareal maps of the
/// shared meshes cross 1.6–3.5 times as often. \pre nA, nB >= 0. Never throws.
OverlaySize predict_overlay_size(std::int64_t vertices_a, std::int64_t vertices_b);

/// The merged size expected of these two maps: K = L_A·L_B / (2π²) for L_A, L_B the total arc
/// lengths of their edges (Poincaré's formula of integral geometry: the mean number of crossings
/// of two curves on the unit sphere, one turned by a uniformly random rotation), vertices
/// nA + nB + K, faces 2·vertices − 4. On the shared meshes' default maps within 3–18% of the
/// count (bunny_small and its bent partner, spot and penguin, horse and armadillo, the human
/// pair). \pre every face's corners are rows of its S. Never throws.
OverlaySize predict_overlay_size(const Eigen::MatrixX3i& FA, const Eigen::MatrixX3d& SA,
                                 const Eigen::MatrixX3i& FB, const Eigen::MatrixX3d& SB);

struct OverlayOptions {
  /// Refuse (Error TooLarge) when the merged mesh would have more faces than this; 0 = no limit.
  /// Checked against the prediction before anything is allocated, and against the exact count
  /// as soon as the crossings are known.
  std::int64_t max_faces = 0;
  /// Stages "walk A", "walk B" (reported concurrently when the walks run on two threads) and
  /// "cells", with the fraction done; the note is always "".
  ProgressFn progress;
};

struct OverlayStats {
  OverlaySize predicted;  ///< predict_overlay_size of the two maps (their arc lengths)
  OverlaySize actual;
  std::int64_t coincident_vertices = 0;  ///< vertices of B at a vertex of A
  std::int64_t b_on_a_edges = 0;         ///< vertices of B inside an edge of A
  std::int64_t a_on_b_edges = 0;         ///< vertices of A inside an edge of B
  std::int64_t overlapping_pieces = 0;   ///< merged edges that are pieces of both an A and a B edge
  std::int64_t cells = 0;                ///< merged polygons before triangulation
  int max_cell_corners = 0;              ///< at most 6
  /// Merged faces whose smallest corner angle on the sphere (of the chord triangle of S) is under
  /// 1°: slivers, which crowded sphere maps produce and float32 outputs cannot tell apart.
  std::int64_t sliver_faces = 0;
  double seconds_walk_a = 0, seconds_walk_b = 0, seconds_cells = 0, seconds_attributes = 0;
};

struct Overlay {
  MergedMesh merged;
  OverlayStats stats;
};

/// The overlay of A (faces A.F, input positions A.V, sphere map SA) and B.
/// \pre A and B are usable meshes; SA is #V_A × 3 and SB #V_B × 3 unit vectors (within 1e-12)
/// of certified maps (every face exactly positive, bijective), as map_to_sphere returns them.
/// \throw Error(InvalidArgument) when a map's rows differ from its mesh's vertices or a mesh has
/// fewer than 4 faces.
/// \throw Error(TooLarge) over options.max_faces (on the prediction, then on the exact count).
/// \throw Error(Internal) when a walk finds the maps are not bijective or the two walk sets
/// contradict each other (the message names the edge and face).
Overlay overlay_sphere_maps(const Mesh& A, const Eigen::MatrixX3d& SA, const Mesh& B,
                            const Eigen::MatrixX3d& SB, const OverlayOptions& options = {});

}  // namespace spheremorph
