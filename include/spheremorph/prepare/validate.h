// validate.h: what is wrong with a polygon soup, without changing it.
//
// `validate` analyses a soup exactly as read: counts, defects, topology (edges, boundary loops,
// non-manifold edges and pinched vertices, components, orientation, Euler characteristic and genus)
// and geometry (exact zero-area test, signed volume). Every id it reports is an id of the soup it
// was given, mapped through `vertex_original` / `face_original`, so messages name the file's own
// numbering. The counts agree with ../shared/tools/meshcheck.py on every mesh of ../shared/meshes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/names.h"
#include "spheremorph/core/soup.h"

namespace spheremorph {

/// A count and the first ids (at most 20) of the elements counted.
struct IdSample {
  std::int64_t count = 0;
  std::vector<std::int64_t> first;  ///< original ids (vertices or faces), in increasing order
  /// Counts `id`, and keeps it while fewer than `limit` are kept. Never throws.
  void add(std::int64_t id, std::size_t limit = 20) {
    ++count;
    if (first.size() < limit) first.push_back(id);
  }
};

/// An edge-connected patch (faces joined through shared edges, pinched vertices pulled apart).
struct PatchInfo {
  std::int64_t faces = 0, vertices = 0, edges = 0;
  std::int64_t boundary_edges = 0, boundary_loops = 0, nonmanifold_edges = 0;
  std::int64_t euler_characteristic = 0;
  bool orientable = true;
  std::optional<std::int64_t> genus;  ///< empty when undefined (non-manifold edges, non-orientable)
};

enum class Orientation { Outward, Inward, Undefined };

/// "outward", "inward"; Undefined has no name (reports write null).
inline constexpr auto kOrientationNames = make_name_table<Orientation>({
    {Orientation::Outward, "outward"},
    {Orientation::Inward, "inward"},
});

struct ValidationReport {
  // Counts.
  std::int64_t vertices = 0, faces = 0, edges = 0;
  std::map<std::int64_t, std::int64_t> faces_by_size;  ///< corners -> number of faces

  // Per-element defects (original ids).
  IdSample nonfinite_vertices;
  IdSample unreferenced_vertices;
  IdSample
      duplicate_positions;  ///< referenced vertices sharing an exact position with an earlier one
  IdSample faces_fewer_than_3;  ///< faces with fewer than 3 corners
  IdSample faces_repeating_index;
  IdSample zero_area_faces;       ///< distinct indices, exactly collinear corners (exact test)
  IdSample duplicate_faces;       ///< same vertex set as an earlier face
  IdSample polygons_without_fan;  ///< polygons that no fan splits into triangles facing its way

  // Topology.
  std::int64_t boundary_edges = 0;
  std::vector<std::int64_t>
      boundary_loop_lengths;  ///< edges per loop (loops on the pinch-split surface)
  std::vector<std::array<std::int64_t, 2>> boundary_edge_sample;  ///< first 20, original vertex ids
  std::int64_t nonmanifold_edges = 0;
  std::vector<std::array<std::int64_t, 2>> nonmanifold_edge_sample;  ///< first 20
  IdSample nonmanifold_vertices;
  std::int64_t misoriented_edges = 0;  ///< manifold edges traversed twice the same way
  std::vector<std::array<std::int64_t, 2>> misoriented_edge_sample;  ///< first 20
  std::int64_t components = 0;                ///< joined through shared vertices
  std::vector<std::int64_t> component_faces;  ///< faces per component, largest first
  std::vector<PatchInfo> patches;             ///< edge-connected patches, largest first
  std::int64_t euler_characteristic = 0;      ///< V(referenced) - E + F
  bool orientable = true;
  bool consistently_oriented = true;
  std::optional<std::int64_t>
      genus;  ///< the genus of the single patch; empty if undefined or several

  // Geometry.
  double surface_area = 0, signed_volume = 0;
  std::array<double, 3> bbox_min{0, 0, 0}, bbox_max{0, 0, 0};
  Orientation orientation =
      Orientation::Undefined;  ///< by the sign of the volume, when closed and oriented

  /// Why the soup is not usable (empty when it is), in a fixed order, with ids and locations.
  std::vector<Diagnostic> problems;
  /// Things worth saying that do not make it unusable (inward faces, polygons, duplicates, ...).
  std::vector<std::string> warnings;

  /// No boundary edges. Never throws.
  bool closed() const { return boundary_edges == 0; }
  /// No non-manifold edges or vertices. Never throws.
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices.count == 0; }
  /// One component, closed, edge- and vertex-manifold, consistently oriented, genus 0, no
  /// zero-area, repeated-index or duplicate faces, every polygon triangulable, >= 4 vertices,
  /// finite coordinates, non-zero volume. Never throws.
  bool usable() const { return problems.empty(); }
};

/// Analyses a soup as it is; every problem that makes it unusable is in `problems`.
/// \pre The offsets span `indices` in order and every index is in [0, #V) (as every reader's
///      soup).
/// \throw Error(InvalidArgument) when the offsets do not span `indices` or decrease, or an index
///        is out of range.
ValidationReport validate(const PolygonSoup& soup);

}  // namespace spheremorph
