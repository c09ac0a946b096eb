// Corner-based topology of a polygon soup, shared by the repairs (repair.cpp, fill_holes.cpp),
// and the union-find that validate.cpp uses too.
//
// A corner c is an index into soup.indices; it is also the half-edge from indices[c] to the next
// corner of its face. Half-edges are grouped into undirected edges by a counting sort on their
// smaller vertex, so the whole structure is a few flat arrays of 32-bit ids (no per-face
// allocation), built in O(V + C) for C corners. The soup must have fewer than 2^31 corners
// (apply_fixes checks this) and should not repeat an index within a face (the repairs run after
// the lossless fix that removes such faces).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

/// A corner, face, edge or vertex id in the topology arrays.
using Id = std::int32_t;

/// Union-find over [0, n) with path halving: the one union-find of validation and the repairs.
/// A union keeps the smaller root, so the root of a class is always its smallest member
/// (deterministic, independent of the union order), and every parent is smaller than its child,
/// so one pass in increasing order points every element straight at its root. T is the id type:
/// Id for the repairs, a 32- or 64-bit unsigned type in validate().
template <class T>
class DisjointSets {
 public:
  /// n singleton classes.
  explicit DisjointSets(T n) : parent_(static_cast<std::size_t>(n)) {
    for (T i = 0; i < n; ++i) parent_[i] = i;
  }
  /// Adopts `storage` as the parent array, reusing its memory: only the elements the caller sets
  /// with make_set() may be used.
  explicit DisjointSets(std::vector<T>&& storage) : parent_(std::move(storage)) {}
  /// Makes x a singleton (for adopted storage).
  void make_set(T x) { parent_[x] = x; }
  /// The smallest member of x's class.
  T find(T x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  /// Joins the classes of a and b.
  void unite(T a, T b) {
    a = find(a);
    b = find(b);
    if (a < b) {
      parent_[b] = a;
    } else if (b < a) {
      parent_[a] = b;
    }
  }
  /// The root of every element, reusing the storage (the sets are spent afterwards). Every
  /// element must be in use (constructed by count, or made a set).
  std::vector<T> take_roots() && {
    for (std::size_t i = 0; i < parent_.size(); ++i) parent_[i] = parent_[parent_[i]];
    return std::move(parent_);  // parents are smaller, so one pass in order gives the roots
  }

 private:
  std::vector<T> parent_;
};

/// The key of the undirected edge {a, b}: (min << 32) | max.
inline std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

/// A set of edge keys with open addressing in one flat array (no allocation per insert).
class EdgeKeySet {
 public:
  /// Room for about `expected` keys before the table grows.
  explicit EdgeKeySet(std::size_t expected = 16) { rehash(capacity_for(expected)); }
  /// True when the key is in the set.
  bool contains(std::uint64_t key) const {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i] == key) return true;
      if (slots_[i] == kEmpty) return false;
    }
  }
  /// Adds the key (never kEmpty, which no edge has: its two ends would both be 2^32 - 1).
  void insert(std::uint64_t key) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i] == key) return;
      if (slots_[i] == kEmpty) {
        slots_[i] = key;
        ++size_;
        return;
      }
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 17) & mask_;
  }
  void rehash(std::size_t capacity) {
    std::vector<std::uint64_t> old = std::move(slots_);
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::uint64_t k : old) {
      if (k != kEmpty) insert(k);
    }
  }
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

/// Half-edges and undirected edges of a soup.
struct SoupEdges {
  std::vector<Id> corner_face;           ///< #C: the face of each corner
  std::vector<Id> corner_edge;           ///< #C: the undirected edge of each corner's half-edge
  std::vector<std::uint64_t> edge_keys;  ///< #E: edge_key of each edge, strictly increasing
  std::vector<Id> edge_offsets;          ///< #E+1: edge e owns edge_corners[off[e], off[e+1])
  std::vector<Id> edge_corners;          ///< #C: corners grouped by edge, increasing within

  /// Number of undirected edges.
  Id edge_count() const { return static_cast<Id>(edge_keys.size()); }
  /// Number of half-edges (face sides) on edge e.
  Id edge_size(Id e) const { return edge_offsets[e + 1] - edge_offsets[e]; }
  /// The k-th corner on edge e.
  Id edge_corner(Id e, Id k = 0) const { return edge_corners[edge_offsets[e] + k]; }
  /// The edge {a, b}, or -1 when no face has it.
  Id find_edge(std::int32_t a, std::int32_t b) const {
    const std::uint64_t key = edge_key(a, b);
    const auto it = std::lower_bound(edge_keys.begin(), edge_keys.end(), key);
    return it != edge_keys.end() && *it == key ? static_cast<Id>(it - edge_keys.begin()) : -1;
  }
  /// True when some face has the edge {a, b}.
  bool has_edge(std::int32_t a, std::int32_t b) const {
    return std::binary_search(edge_keys.begin(), edge_keys.end(), edge_key(a, b));
  }
};

/// The corner after c in its face (wrapping around).
inline Id next_corner(const PolygonSoup& soup, const SoupEdges& edges, Id c) {
  const Id f = edges.corner_face[c];
  return c + 1 == soup.offsets[f + 1] ? static_cast<Id>(soup.offsets[f]) : c + 1;
}

/// Builds the edge structure of `soup` (faces of any size; a 1-corner face has a loop edge
/// (v, v), and a 2-corner face has its one edge twice). Half-edges are bucketed by their smaller
/// vertex (a counting sort) and each bucket, a handful of entries, is insertion-sorted by the
/// larger one: O(V + C) time for bounded vertex degrees, no comparison sort over all corners.
inline SoupEdges build_edges(const PolygonSoup& soup) {
  SoupEdges out;
  const auto nf = static_cast<Id>(soup.face_count());
  const auto nc = static_cast<Id>(soup.indices.size());
  const auto nv = static_cast<Id>(soup.positions.size());
  out.corner_face.resize(static_cast<std::size_t>(nc));
  for (Id f = 0; f < nf; ++f) {
    for (auto c = static_cast<Id>(soup.offsets[f]); c < soup.offsets[f + 1]; ++c) {
      out.corner_face[c] = f;
    }
  }
  // The larger end of each half-edge, kept in corner_edge until the edges are numbered.
  std::vector<Id>& larger = out.corner_edge;
  larger.resize(static_cast<std::size_t>(nc));
  std::vector<Id> start(static_cast<std::size_t>(nv) + 1, 0);
  for (Id c = 0; c < nc; ++c) {
    const std::int32_t a = soup.indices[c];
    const std::int32_t b = soup.indices[next_corner(soup, out, c)];
    larger[c] = std::max(a, b);
    ++start[std::min(a, b) + 1];
  }
  for (Id v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Id>& sorted = out.edge_corners;
  sorted.resize(static_cast<std::size_t>(nc));
  {
    std::vector<Id> fill(start.begin(), start.end() - 1);
    for (Id c = 0; c < nc; ++c) {
      const std::int32_t a = soup.indices[c];
      const std::int32_t smaller = a == larger[c] ? soup.indices[next_corner(soup, out, c)] : a;
      sorted[fill[smaller]++] = c;
    }
  }
  out.edge_offsets.reserve(static_cast<std::size_t>(nc / 2 + 2));
  out.edge_keys.reserve(static_cast<std::size_t>(nc / 2 + 1));
  for (Id v = 0; v < nv; ++v) {
    // Insertion sort of the bucket by (larger vertex, corner); corners arrive increasing.
    for (Id i = start[v] + 1; i < start[v + 1]; ++i) {
      const Id c = sorted[i];
      Id j = i;
      while (j > start[v] && larger[sorted[j - 1]] > larger[c]) {
        sorted[j] = sorted[j - 1];
        --j;
      }
      sorted[j] = c;
    }
    for (Id i = start[v]; i < start[v + 1]; ++i) {
      const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(v)) << 32) |
                                static_cast<std::uint32_t>(larger[sorted[i]]);
      if (i == start[v] || key != out.edge_keys.back()) {
        out.edge_keys.push_back(key);
        out.edge_offsets.push_back(i);
      }
    }
  }
  out.edge_offsets.push_back(nc);
  for (Id e = 0; e < out.edge_count(); ++e) {
    for (Id i = out.edge_offsets[e]; i < out.edge_offsets[e + 1]; ++i) larger[sorted[i]] = e;
  }
  return out;
}

/// Fans: corners around one vertex joined across every edge with exactly two faces (whatever
/// their orientation). Returns, per corner, the smallest corner of its fan.
inline std::vector<Id> corner_fans(const PolygonSoup& soup, const SoupEdges& edges) {
  DisjointSets<Id> sets(static_cast<Id>(soup.indices.size()));
  for (Id e = 0; e < edges.edge_count(); ++e) {
    if (edges.edge_size(e) != 2) continue;
    const Id c1 = edges.edge_corner(e, 0);
    const Id c2 = edges.edge_corner(e, 1);
    const Id n1 = next_corner(soup, edges, c1);
    const Id n2 = next_corner(soup, edges, c2);
    if (soup.indices[c1] == soup.indices[c2]) {  // same direction: a->b twice
      sets.unite(c1, c2);
      sets.unite(n1, n2);
    } else {  // opposite: a->b and b->a
      sets.unite(c1, n2);
      sets.unite(n1, c2);
    }
  }
  return std::move(sets).take_roots();
}

/// Edge-connected patches (faces joined through any shared edge, so pinched vertices are pulled
/// apart). Returns, per face, the smallest face id of its patch.
inline std::vector<Id> face_patches(const PolygonSoup& soup, const SoupEdges& edges) {
  DisjointSets<Id> sets(static_cast<Id>(soup.face_count()));
  for (Id e = 0; e < edges.edge_count(); ++e) {
    const Id f0 = edges.corner_face[edges.edge_corner(e, 0)];
    for (Id k = 1; k < edges.edge_size(e); ++k) {
      sets.unite(f0, edges.corner_face[edges.edge_corner(e, k)]);
    }
  }
  return std::move(sets).take_roots();
}

}  // namespace spheremorph::detail
