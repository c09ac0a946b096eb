// Edits of prepare()'s working soup that keep its per-vertex arrays (vertex_original,
// vertex_source) in step with the positions: shared by the weld (weld.cpp) and the lossless fix
// that drops unreferenced vertices (repair.cpp). The soup's vertex_original must be explicit
// (apply_fixes makes it so before any step).
#pragma once

#include <cstdint>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

/// Per vertex: 1 when some face uses it.
inline std::vector<std::uint8_t> referenced(const PolygonSoup& s) {
  std::vector<std::uint8_t> used(s.positions.size(), 0);
  for (std::int32_t v : s.indices) used[v] = 1;
  return used;
}

/// Keeps the vertices v with rep[v] == v, in order, and points every index at the kept vertex
/// rep[index] (rep[v] <= v and rep[rep[v]] == rep[v]; rep[v] == -1 drops an unused vertex).
inline void renumber_vertices(PolygonSoup& s, const std::vector<std::int32_t>& rep) {
  const auto nv = static_cast<std::int32_t>(s.positions.size());
  std::vector<std::int32_t> new_id(static_cast<std::size_t>(nv), -1);
  std::int32_t kept = 0;
  for (std::int32_t v = 0; v < nv; ++v) {
    if (rep[v] != v) continue;
    new_id[v] = kept;
    s.positions[kept] = s.positions[v];
    s.vertex_original[kept] = s.vertex_original[v];
    if (!s.vertex_source.empty()) s.vertex_source[kept] = s.vertex_source[v];
    ++kept;
  }
  s.positions.resize(kept);
  s.vertex_original.resize(kept);
  if (!s.vertex_source.empty()) s.vertex_source.resize(kept);
  for (std::int32_t& i : s.indices) i = new_id[rep[i]];
}

/// Rewrites the faces of a soup in place and in order: emit() each face that stays (face f >= every
/// face emitted before, its corners read before they can be overwritten), then finish().
struct FaceCompaction {
  PolygonSoup& s;
  std::int64_t out_face = 0;
  std::int64_t out_corner = 0;

  template <typename It>
  void emit(std::int64_t f, It first, It last) {
    for (; first != last; ++first) s.indices[out_corner++] = *first;
    s.face_original[out_face] = s.face_original[f];
    if (!s.face_source.empty()) s.face_source[out_face] = s.face_source[f];
    ++out_face;
    s.offsets[out_face] = out_corner;
  }
  void finish() {
    s.indices.resize(out_corner);
    s.offsets.resize(out_face + 1);
    s.face_original.resize(out_face);
    if (!s.face_source.empty()) s.face_source.resize(out_face);
  }
};

}  // namespace spheremorph::detail
