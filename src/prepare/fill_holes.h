// Filling the holes of a surface (the opt-in "fill_holes" repair of prepare()).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

/// Loops longer than this are filled by a centroid fan instead of the O(n^3) programme, which
/// takes about 0.3 s for a loop of 700 edges and 8 times that for each doubling (measured on
/// the 2-core development machine), and O(n^2) memory (20 bytes per pair: 20 MB at 1000).
inline constexpr std::int32_t kMaxProgrammeLoop = 1000;

/// What fill_holes did.
struct HoleFillReport {
  std::int64_t loops = 0;             ///< boundary loops found
  std::int64_t filled = 0;            ///< loops filled
  std::int64_t filled_edges = 0;      ///< boundary edges of the filled loops
  std::int64_t triangles = 0;         ///< triangles added
  std::int64_t centroids = 0;         ///< vertices added (one per loop filled by a centroid fan)
  std::int64_t failed = 0;            ///< loops left open
  std::vector<std::string> failures;  ///< why, for the first few loops left open
};

/// Triangulates the hole polygon `points[0..n-1]` (n >= 3, ordered the way the new triangles
/// must turn) by a dynamic programme over its sub-chains (Liepa's scheme) that minimises the
/// total area plus 1e-3 times the sum of squared side lengths (which decides between
/// triangulations of equal area, e.g. of a planar hole, in favour of short diagonals). It never
/// uses a diagonal (i, j) for which `diagonal_ok(i, j)` (i < j) is false, nor an exactly
/// zero-area triangle. Appends n - 2 triangles of polygon positions, each increasing (so
/// oriented like the polygon), to `out` and returns true; returns false when no such
/// triangulation exists. Time O(n^3), memory O(n^2).
bool triangulate_hole(const std::vector<std::array<double, 3>>& points,
                      const std::function<bool(std::int32_t, std::int32_t)>& diagonal_ok,
                      std::vector<std::array<std::int32_t, 3>>& out);

/// Closes every boundary loop of `soup` (faces without repeated indices) with triangles that
/// turn against the loop's faces, so the surface stays consistently oriented. Loops are walked
/// on the pinch-split surface (corners joined across edges with exactly two faces) and filled in
/// the order of their first corner. A loop of at most `max_programme_loop` edges is filled by
/// triangulate_hole, forbidding every edge that already exists in the mesh or in an earlier
/// fill, so no edge ever gets more than two faces; a longer loop, or one the programme cannot
/// fill, gets a new vertex at its centroid and a fan of triangles to it. A loop that cannot be
/// followed (inconsistent orientation, non-manifold edges), the open side of an isolated face,
/// a loop through a non-finite position, or one that neither method fills without a zero-area
/// triangle is left open and reported. New faces and vertices get original id -1 and source -1.
HoleFillReport fill_holes(PolygonSoup& soup, std::int32_t max_programme_loop = kMaxProgrammeLoop);

}  // namespace spheremorph::detail
