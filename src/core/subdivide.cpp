// subdivide.cpp: 1-to-4 midpoint subdivision in linear time.
//
// Edge ids come from a counting sort of the half-edges by their smaller vertex (a CSR bucket per
// vertex), then a sort of each small bucket by the larger vertex: the edges are numbered in
// lexicographic (min, max) order, the order of detail::unique_edges, without a global sort or a
// hash table, so one level costs O(#V + #F) and the result depends on nothing but the input.
#include "spheremorph/core/subdivide.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

/// One level: V' = V + E (midpoints in edge order), F' = 4F (face f becomes 4f..4f+3).
Mesh subdivide_once(const Mesh& mesh) {
  const Eigen::MatrixX3i& F = mesh.F;
  const std::int64_t n = mesh.V.rows();
  const std::int64_t m = F.rows();
  const std::int64_t halfedges = 3 * m;

  // Bucket the half-edges by their smaller vertex.
  std::vector<std::int64_t> offset(static_cast<std::size_t>(n) + 1, 0);
  for (std::int64_t f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a < 0 || a >= n || b < 0 || b >= n) {
        throw Error(ErrorCode::InvalidArgument, "subdivide_midpoint: face " + std::to_string(f) +
                                                    " has a vertex index out of " + "range (" +
                                                    std::to_string(a) + ", " + std::to_string(b) +
                                                    "; " + std::to_string(n) + " vertices)");
      }
      ++offset[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  }
  for (std::int64_t v = 0; v < n; ++v) offset[v + 1] += offset[v];

  // Each slot: (larger vertex, half-edge id 3f + k).
  struct Slot {
    int hi;
    std::int64_t halfedge;
  };
  std::vector<Slot> slots(static_cast<std::size_t>(halfedges));
  {
    std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
    for (std::int64_t f = 0; f < m; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, k), b = F(f, (k + 1) % 3);
        slots[fill[std::min(a, b)]++] = {std::max(a, b), 3 * f + k};
      }
    }
  }

  // Number the unique edges bucket by bucket; buckets are small (about twice the mean degree),
  // and ties on `hi` are broken by half-edge id so the sort is deterministic anyway.
  std::vector<std::int64_t> edge_of(static_cast<std::size_t>(halfedges));
  std::vector<std::array<int, 2>> edges;
  edges.reserve(static_cast<std::size_t>(halfedges / 2 + 1));
  for (std::int64_t v = 0; v < n; ++v) {
    Slot* begin = slots.data() + offset[v];
    Slot* end = slots.data() + offset[v + 1];
    std::sort(begin, end, [](const Slot& x, const Slot& y) {
      return x.hi != y.hi ? x.hi < y.hi : x.halfedge < y.halfedge;
    });
    for (Slot* s = begin; s != end; ++s) {
      if (s == begin || s->hi != (s - 1)->hi) edges.push_back({static_cast<int>(v), s->hi});
      edge_of[s->halfedge] = static_cast<std::int64_t>(edges.size()) - 1;
    }
  }

  const std::int64_t e_count = static_cast<std::int64_t>(edges.size());
  if (n + e_count > std::numeric_limits<int>::max()) {
    throw Error(ErrorCode::TooLarge, "subdivide_midpoint: " + std::to_string(n + e_count) +
                                         " vertices after subdivision do not fit 32-bit indices");
  }

  Mesh out;
  out.V.resize(n + e_count, 3);
  out.V.topRows(n) = mesh.V;
  for (std::int64_t e = 0; e < e_count; ++e) {
    // 0.5 * (a + b) is symmetric in a and b and exact for the halving itself.
    out.V.row(n + e) = 0.5 * (mesh.V.row(edges[e][0]) + mesh.V.row(edges[e][1]));
  }
  out.F.resize(4 * m, 3);
  for (std::int64_t f = 0; f < m; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const int ab = static_cast<int>(n + edge_of[3 * f + 0]);
    const int bc = static_cast<int>(n + edge_of[3 * f + 1]);
    const int ca = static_cast<int>(n + edge_of[3 * f + 2]);
    // The corner triangles and the middle one, each counter-clockwise when the parent is.
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  return out;
}

}  // namespace

Mesh subdivide_midpoint(const Mesh& mesh, int levels) {
  if (levels < 0) {
    throw Error(ErrorCode::InvalidArgument,
                "subdivide_midpoint: levels must be >= 0, got " + std::to_string(levels));
  }
  Mesh out = mesh;
  for (int level = 0; level < levels; ++level) out = subdivide_once(out);
  return out;
}

}  // namespace spheremorph
