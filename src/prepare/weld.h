// The weld of prepare(): merging vertices at exactly equal positions (the lossless "weld" fix)
// and, when asked, vertices closer than a distance (the opt-in "weld_epsilon" repair, --weld EPS).
// apply_fixes runs both first, so that the topological repairs see the connectivity the positions
// mean.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

/// The test of the weld within a distance: the squared distance of a and b below eps squared,
/// both scaled by a power of two near 1 / eps (exactly), so that neither overflows nor
/// underflows. eps must be finite and > 0.
bool weld_close(const std::array<double, 3>& a, const std::array<double, 3>& b, double eps);

/// The classes of the closure of weld_close over the vertices with eligible[v] != 0 (the others
/// stay alone): per vertex, the smallest vertex of its class. O(n) expected for meshes; see
/// weld.cpp for the grid and its bound. eps must be finite and > 0.
std::vector<std::int32_t> weld_classes(const std::vector<std::array<double, 3>>& positions,
                                       const std::vector<std::uint8_t>& eligible, double eps);

/// The "weld_epsilon" repair: merges the referenced, finite vertices of `soup` in each class of
/// weld_classes into the class's smallest vertex, keeping every other vertex and the order.
/// `soup` must have an explicit vertex_original (apply_fixes' working copy). Returns the number
/// of vertices merged away. eps must be finite and > 0.
std::int64_t weld_within(PolygonSoup& soup, double eps);

/// The classes of exactly equal positions among the referenced vertices of `soup` (-0.0 == 0.0,
/// NaN equal to nothing): per vertex, the smallest vertex at its position (itself for a vertex
/// that is unreferenced, has a NaN coordinate or shares its position with no other). The lossless
/// "weld" fix (weld_guard.h) merges these classes where that keeps the mesh manifold.
std::vector<std::int32_t> exact_classes(const PolygonSoup& soup);

}  // namespace spheremorph::detail
