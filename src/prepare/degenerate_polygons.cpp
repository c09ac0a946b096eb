// degenerate_polygons.cpp: splitting or dropping the polygons that have no valid triangulation
// (see degenerate_polygons.h).
#include "prepare/degenerate_polygons.h"

#include <array>
#include <functional>

#include "prepare/soup_topology.h"
#include "prepare/triangulate.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {

namespace {

// The first corner k whose fan has no collinear triangle, preferring one whose diagonals pass
// `ok`; -1 when there is none.
std::int32_t fan_corner(const std::vector<std::array<double, 3>>& P, const std::int32_t* c,
                        std::int32_t n, const std::function<bool(std::int32_t, std::int32_t)>& ok) {
  std::int32_t fallback = -1;
  for (std::int32_t k = 0; k < n; ++k) {
    bool nonzero = true, diagonals = true;
    for (std::int32_t i = 1; i + 1 < n && nonzero; ++i) {
      const std::int32_t a = c[k], b = c[(k + i) % n], d = c[(k + i + 1) % n];
      nonzero = !collinear(P[a], P[b], P[d]);
      if (i >= 2) diagonals = diagonals && ok(a, b);
    }
    if (!nonzero) continue;
    if (diagonals) return k;
    if (fallback < 0) fallback = k;
  }
  return fallback;
}

}  // namespace

DegenerateCounts split_degenerate_polygons(PolygonSoup& s) {
  DegenerateCounts counts;
  const std::int64_t nf = s.face_count();
  bool polygons = false;
  for (std::int64_t f = 0; f < nf && !polygons; ++f) polygons = s.face_size(f) > 3;
  if (!polygons) return counts;
  const SoupEdges edges = build_edges(s);
  EdgeKeySet diagonals;
  const std::function<bool(std::int32_t, std::int32_t)> diagonal_ok = [&](std::int32_t a,
                                                                          std::int32_t b) {
    return !edges.has_edge(a, b) && !diagonals.contains(edge_key(a, b));
  };
  PolygonScratch scratch;
  std::vector<std::array<std::int32_t, 3>> tris;
  PolygonSoup out;
  out.indices.reserve(s.indices.size());
  out.offsets.reserve(s.offsets.size());  // a new soup's offsets start as {0}
  out.face_original.reserve(s.face_original.size());
  const auto emit = [&](std::int64_t f, const std::int32_t* c, std::int64_t n) {
    out.indices.insert(out.indices.end(), c, c + n);
    out.offsets.push_back(static_cast<std::int64_t>(out.indices.size()));
    out.face_original.push_back(s.face_original[f]);
    if (!s.face_source.empty()) out.face_source.push_back(s.face_source[f]);
  };
  for (std::int64_t f = 0; f < nf; ++f) {
    const auto n = static_cast<std::int32_t>(s.face_size(f));
    const std::int32_t* c = s.face_begin(f);
    tris.clear();
    if (n <= 3 || triangulate_polygon(s.positions, c, n, tris, scratch, diagonal_ok) ==
                      PolygonFailure::None) {
      emit(f, c, n);  // the lossless triangulation splits it later
      continue;
    }
    const std::int32_t k = fan_corner(s.positions, c, n, diagonal_ok);
    if (k < 0) {
      ++counts.dropped;
      if (counts.dropped_faces.size() < 10) counts.dropped_faces.push_back(s.original_face(f));
      continue;
    }
    ++counts.split;
    counts.triangles += n - 2;
    if (counts.split_faces.size() < 10) counts.split_faces.push_back(s.original_face(f));
    for (std::int32_t i = 1; i + 1 < n; ++i) {
      const std::int32_t t[3] = {c[k], c[(k + i) % n], c[(k + i + 1) % n]};
      if (i >= 2) diagonals.insert(edge_key(t[0], t[1]));
      emit(f, t, 3);
    }
  }
  s.indices = std::move(out.indices);
  s.offsets = std::move(out.offsets);
  s.face_original = std::move(out.face_original);
  s.face_source = std::move(out.face_source);
  return counts;
}

}  // namespace spheremorph::detail
