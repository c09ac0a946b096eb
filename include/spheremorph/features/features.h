// features.h: the feature stage of paper §5 on one mesh: concavity intensity, feature regions,
// the region graph and its reduction, and the feature points (docs/features.md).
//
//   Mesh ─ concavity_intensity ─► I(v)  (distance to the convex hull, Definition 1)
//        ─ feature_regions ─► region of each vertex (hysteresis region growing on I, split at
//        creases) ─ region_graph ─► nodes (area share, centroid), edges (geodesic between
//        centroids), reduced ─ feature_points ─► local extrema of I in each region (Definition 2)
//
// detect_features runs them in order. Every parameter is scale-invariant: lengths are fractions of
// √area of the mesh, areas fractions of its area.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"

namespace spheremorph {

/// The concavity intensity of every vertex and the hull it was measured against.
struct Concavity {
  Eigen::VectorXd intensity;  ///< #V: distance of each vertex to the convex hull's surface (≥ 0)
  std::int64_t hull_vertices = 0;  ///< vertices of the mesh that are vertices of the hull
  std::int64_t hull_facets = 0;    ///< facets of the hull (Qhull's merged facets)
  double seconds_hull = 0, seconds_distance = 0;
};

/// Definition 1 of the paper: the distance of each vertex of `mesh` to the boundary of the convex
/// hull of its vertices (Qhull). A vertex of the hull gets exactly 0; every other vertex lies in
/// the closed hull, where the distance to the hull's surface is exactly the smallest distance to
/// a facet's plane (a ball of that radius fits inside every half-space), found by culling facets
/// per block of nearby vertices. Deterministic for any number of threads.
/// \pre #V ≥ 4 and the vertices are not all in one plane (true of every usable mesh).
/// \throw Error(InvalidArgument) for fewer than 4 vertices; Error(Internal) with Qhull's message
///   when Qhull fails (flat or non-finite input).
Concavity concavity_intensity(const Mesh& mesh);

/// The parameters of the region growing, the graph reduction and the feature points. Lengths are
/// fractions of √area, areas fractions of the area.
struct FeatureOptions {
  /// A vertex is concave when I ≥ this × √area; a concave region grows from such vertices over
  /// every neighbour with I ≥ half of it (hysteresis).
  double concavity_threshold = 0.015;
  /// Faces meeting at a dihedral angle above this (degrees) are a crease: convex regions do not
  /// grow across it.
  double crease_angle_deg = 60;
  /// Regions smaller than this share of the area are merged into the neighbour they share the
  /// longest boundary with (smallest first).
  double min_region_share = 0.004;
  /// Graph reduction: an edge is kept when its geodesic length is under this × √area, or when
  /// it belongs to the minimum spanning tree of geodesic lengths (the graph stays connected).
  double reduce_length = 0.25;
  /// Feature points: a vertex is an extremum when it is the extremum of I within this × √area
  /// (geodesically, over the mesh's edges) and within its region.
  double extremum_radius = 0.05;
  /// At most this many feature points of each kind (maxima, minima) per region, the strongest.
  int max_points_per_region = 4;
};

/// One node of the region graph.
struct FeatureRegion {
  std::int64_t vertex_count = 0;
  double area_share = 0;              ///< of the mesh's area (vertex areas: a third of each face)
  Eigen::Vector3d centroid{0, 0, 0};  ///< area-weighted mean of its vertices, in mesh units
  std::int32_t centroid_vertex = -1;  ///< the region's vertex nearest the centroid
  bool concave = false;               ///< grown from concave vertices (I above the threshold)
  double max_intensity = 0;           ///< the largest I in the region, in mesh units
  int degree = 0;                     ///< in the reduced graph
};

/// One edge of the region graph: two regions that share a mesh edge.
struct RegionEdge {
  std::int32_t a = 0, b = 0;  ///< region ids, a < b
  double geodesic = 0;        ///< between the two centroid vertices, in mesh units
  bool kept = true;           ///< in the reduced graph
};

/// A feature point (Definition 2): a local extremum of I within its region.
struct FeaturePoint {
  std::int32_t vertex = 0;
  std::int32_t region = 0;
  bool maximum = false;  ///< a concave extremum (largest I); otherwise a convex tip (smallest I)
  double intensity = 0;
};

/// Everything the feature stage finds on one mesh.
struct Features {
  Concavity concavity;
  Eigen::VectorXi region;  ///< #V: the region of each vertex, 0-based, regions sorted by area
  std::vector<FeatureRegion> regions;  ///< largest first
  std::vector<RegionEdge> edges;       ///< sorted by (a, b)
  std::vector<FeaturePoint> points;    ///< by region, then maxima before minima, strongest first
  double area = 0;                     ///< of the mesh, for the scale of every length
  double seconds_regions = 0, seconds_graph = 0, seconds_points = 0;
};

/// Runs the whole feature stage on a usable mesh (closed, manifold, genus 0, positive area).
/// Deterministic. \throw Error(InvalidArgument) for options out of range (each named);
///   Error(Internal) from concavity_intensity or the geodesic solver.
Features detect_features(const Mesh& mesh, const FeatureOptions& options = {},
                         const ProgressFn& progress = {});

/// A colour per vertex from its region (Features::region): region 0 (the base, the largest) light
/// grey, every other a hue spaced by the golden angle so that neighbours in id differ; what the
/// features PLY holds and the renderer shows. Never throws.
Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3> region_colours(const Eigen::VectorXi& region);

}  // namespace spheremorph
