// Splitting one polygon into triangles (the lossless "triangulate" fix of prepare()).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace spheremorph::detail {

/// Reusable buffers for triangulate_polygon, so that triangulating many polygons allocates only
/// when a polygon is larger than every one before it.
struct PolygonScratch {
  std::vector<double> u, v;              ///< corner coordinates in the projection plane
  std::vector<std::int32_t> prev, next;  ///< the ring of corners not yet clipped
  std::vector<std::array<std::int32_t, 3>>
      triangles;                          ///< ears of the current walk (corner numbers)
  std::vector<std::uint8_t> flags;        ///< per corner: clipped, blocking (see triangulate.cpp)
  std::vector<std::int32_t> cell_start;   ///< a uniform grid over the projected corners: the
  std::vector<std::int32_t> cell_corner;  ///< corners of cell k are cell_corner[start[k]..]
};

/// Why triangulate_polygon failed.
enum class PolygonFailure {
  None,     ///< it did not fail
  NoPlane,  ///< the Newell normal is exactly zero: collinear corners, or a self-cancelling shape
  NoEar,    ///< the corners overlap in the polygon's plane: every split has a zero-area triangle
};

/// Splits the polygon with corner vertex ids `corners[0..n-1]` (n >= 3, positions taken from
/// `positions`) into n - 2 triangles of vertex ids, appended to `out` in a deterministic order.
///
/// A convex polygon (every corner turning strictly the way of its Newell normal, judged exactly
/// in the coordinate plane the normal is most aligned with) is fanned from corner 0; any other
/// polygon is ear-clipped in that plane, ears found by a walk from corner 0 (and, when that walk
/// gets stuck, from later corners). Every triangle produced has strictly positive area in the
/// projection, so it is never exactly degenerate and faces the polygon's way. A polygon with a
/// non-finite coordinate is fanned from corner 0 without any test (validation reports it).
/// An ear is a strictly convex corner whose triangle holds no blocking corner (one that is not
/// strictly convex, or shares its projected position with another corner) in its interior or on
/// its sides; for a simple polygon that is the same as holding no corner at all. Blocking corners
/// are looked up in a uniform grid, so an ear test costs about the number of corners near the
/// triangle rather than n: a 10000-corner star or comb takes milliseconds.
///
/// When `diagonal_ok` is given, a split that uses a diagonal (a, b) of vertex ids for which it
/// returns false is avoided while another valid split exists (the caller forbids edges that the
/// mesh already has, so that triangulating never gives an edge more than two faces); when every
/// valid split needs such a diagonal, one of them is used.
/// \return PolygonFailure::None on success; otherwise `out` is left as it was.
PolygonFailure triangulate_polygon(
    const std::vector<std::array<double, 3>>& positions, const std::int32_t* corners,
    std::int32_t n, std::vector<std::array<std::int32_t, 3>>& out, PolygonScratch& scratch,
    const std::function<bool(std::int32_t, std::int32_t)>& diagonal_ok = nullptr);

}  // namespace spheremorph::detail
