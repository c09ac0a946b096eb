// The opt-in repair of prepare() for polygons that the lossless triangulation cannot split
// (RepairOptions::split_degenerate_polygons, `--split-degenerate-polygons`).
#pragma once

#include <cstdint>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

struct DegenerateCounts {
  std::int64_t split = 0;      ///< polygons split into triangles of non-zero area
  std::int64_t triangles = 0;  ///< the triangles they gave
  std::int64_t dropped = 0;    ///< polygons with no such split, dropped
  std::vector<std::int64_t> split_faces, dropped_faces;  ///< original ids, the first 10 of each
};

/// For every polygon (more than 3 corners) that triangulate_polygon cannot split into triangles
/// facing its way (a bow-tie, corners that overlap in its plane, a shape whose Newell normal
/// cancels out): splits it into the triangles of a fan from one of its corners in which no
/// triangle is exactly collinear, preferring a fan whose diagonals are not yet edges of the mesh
/// (so no edge gets more than two faces) and the first corner that works; such triangles may face
/// against each other where the polygon folds. A polygon with no such fan (every fan has a
/// collinear triangle) is dropped, leaving a hole that fill_holes can close. The triangles keep
/// the polygon's original id and source. Other faces are left as they are. The soup's
/// face_original must be explicit.
DegenerateCounts split_degenerate_polygons(PolygonSoup& s);

}  // namespace spheremorph::detail
