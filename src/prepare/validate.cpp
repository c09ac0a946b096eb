// validate.cpp: the validation report of a polygon soup.
//
// The definitions follow ../shared/tools/meshcheck.py's analyse() exactly (see validate.h):
//   - an edge is an unordered pair of distinct vertices that consecutive corners of a face join
//     (a corner pair with equal indices makes no edge); a half-edge is one such traversal;
//   - corners of one vertex form a fan when their faces meet across edges with >= 2 faces (at
//     the corners' ends of the edge); a vertex with more than one fan is non-manifold;
//   - patches are faces joined through shared edges; each patch's V counts its fans (pinched
//     vertices pulled apart), and boundary loops join fans through boundary edges;
//   - components are the classes of referenced vertices joined through faces.
// Everything is flat arrays of 32-bit ids where the soup allows (64-bit otherwise): half-edges
// bucketed by their smaller vertex (a counting sort), union-find with path halving, iterative
// traversals, a radix sort of hashed keys for duplicate faces and positions, and a hashed grid
// for positions closer than 1e-12 diagonal. No recursion, no per-element containers, few passes
// over memory that is touched for the first time. The needle and near-duplicate passes
// (robustness.md G4, G6) add warnings only, so the verdicts stay meshcheck's.
#include "spheremorph/prepare/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "core/numeric.h"
#include "prepare/hints.h"
#include "prepare/soup_topology.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/core/scale_frame.h"

namespace spheremorph {
namespace {

using i64 = std::int64_t;
using u64 = std::uint64_t;
using Vec3 = std::array<double, 3>;
using detail::count_of;
using detail::DisjointSets;
using detail::finite;

constexpr std::size_t kSampleLimit = 20;

/// Stable sort of 64-bit keys by their bits [lo, hi): least-significant-digit radix sort with
/// 11-bit digits; bits outside the range keep their input order (the sort is stable).
void radix_sort(std::vector<u64>& keys, int lo, int hi) {
  const std::size_t n = keys.size();
  const u64 range_mask = (hi - lo >= 64 ? ~u64{0} : (u64{1} << (hi - lo)) - 1) << lo;
  if (n < 1024) {
    std::stable_sort(keys.begin(), keys.end(),
                     [&](u64 x, u64 y) { return (x & range_mask) < (y & range_mask); });
    return;
  }
  constexpr int kBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  const int digits = (hi - lo + kBits - 1) / kBits;
  std::vector<std::size_t> counts(digits * kBuckets, 0);
  auto digit = [&](u64 k, int d) {
    return static_cast<std::size_t>(((k & range_mask) >> (lo + kBits * d)) & (kBuckets - 1));
  };
  for (u64 k : keys) {
    for (int d = 0; d < digits; ++d) ++counts[d * kBuckets + digit(k, d)];
  }
  std::vector<u64> buffer(n);
  for (int d = 0; d < digits; ++d) {
    std::size_t* c = counts.data() + d * kBuckets;
    if (c[digit(keys[0], d)] == n) continue;  // every key has this digit
    std::size_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) sum += std::exchange(c[b], sum);
    for (u64 k : keys) buffer[c[digit(k, d)]++] = k;
    keys.swap(buffer);
  }
}

/// A strong 64-bit mix (the splitmix64 finaliser).
u64 mix64(u64 x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Calls repeat(i, j) for every item i in [0, n) with include(i) that equals (by `same`) an
/// earlier such item, j being the smallest such earlier item; in no particular order of i.
/// hash(i) only groups the candidates.
template <class Include, class Hash, class Same, class Repeat>
void find_repeats(i64 n, Include include, Hash hash, Same same, Repeat repeat) {
  // Keys: the top hash bits above the id. About 13 more hash bits than id bits keep unequal
  // items with equal truncated hashes rare (about n / 8000 pairs), and a stable sort on the hash
  // bits alone keeps ids ascending within each run of equal hashes.
  int id_bits = 1;
  while (id_bits < 62 && (i64{1} << id_bits) < n) ++id_bits;
  const int hash_bits = std::min(64 - id_bits, std::max(22, id_bits + 13));
  std::vector<u64> keys;
  keys.reserve(static_cast<std::size_t>(n));
  for (i64 i = 0; i < n; ++i) {
    if (include(i)) keys.push_back((hash(i) >> (64 - hash_bits) << id_bits) | static_cast<u64>(i));
  }
  radix_sort(keys, id_bits, id_bits + hash_bits);
  const u64 id_mask = (u64{1} << id_bits) - 1;
  std::vector<i64> reps;  // one item per distinct value seen in the current run
  for (std::size_t k = 0; k < keys.size();) {
    std::size_t end = k + 1;
    while (end < keys.size() && (keys[end] >> id_bits) == (keys[k] >> id_bits)) ++end;
    if (end - k > 1) {
      reps.clear();
      for (std::size_t q = k; q < end; ++q) {
        const i64 id = static_cast<i64>(keys[q] & id_mask);
        bool found = false;
        for (i64 rep : reps) {
          if (same(id, rep)) {
            repeat(id, rep);
            found = true;
            break;
          }
        }
        if (!found) reps.push_back(id);
      }
    }
    k = end;
  }
}

/// Keeps the kSampleLimit items with the smallest keys seen (a bounded max-heap).
template <class T>
class FirstK {
 public:
  void offer(i64 key, const T& item) {
    if (heap_.size() < kSampleLimit) {
      heap_.emplace_back(key, item);
      std::push_heap(heap_.begin(), heap_.end(), by_key);
    } else if (key < heap_.front().first) {
      std::pop_heap(heap_.begin(), heap_.end(), by_key);
      heap_.back() = {key, item};
      std::push_heap(heap_.begin(), heap_.end(), by_key);
    }
  }
  /// The items kept, by increasing key.
  std::vector<T> sorted() const {
    auto h = heap_;
    std::sort_heap(h.begin(), h.end(), by_key);
    std::vector<T> out;
    for (const auto& kv : h) out.push_back(kv.second);
    return out;
  }

 private:
  static bool by_key(const std::pair<i64, T>& x, const std::pair<i64, T>& y) {
    return x.first < y.first;
  }
  std::vector<std::pair<i64, T>> heap_;
};

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// The smallest corner angle that makes a face a needle or a cap (robustness.md G4).
constexpr double kNeedleAngle = 1e-6;

/// True when the angle between u and v (atan2 of |u x v| and u . v) is below kNeedleAngle.
/// Most corners are rejected by the sign of the dot product or by comparing squares (sin^2 well
/// above kNeedleAngle^2), before any atan2. Where |u|^2 |v|^2 is far from the ends of the double
/// range nothing below underflows or overflows; elsewhere each vector is first divided by its
/// largest coordinate, which leaves the angle as it is. A zero vector has no angle (false).
bool needle_corner(Vec3 u, Vec3 v) {
  const double scale = dot(u, u) * dot(v, v);
  if (!(scale >= 0x1p-900 && scale <= 0x1p900)) {
    const double su = std::max({std::fabs(u[0]), std::fabs(u[1]), std::fabs(u[2])});
    const double sv = std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
    if (!(su > 0) || !(sv > 0)) return false;
    for (int k = 0; k < 3; ++k) {
      u[k] /= su;
      v[k] /= sv;
    }
  }
  const double c = dot(u, v);
  if (c <= 0) return false;  // a right or obtuse angle
  const Vec3 x = cross(u, v);
  const double xx = dot(x, x);
  if (xx > 4 * kNeedleAngle * kNeedleAngle * dot(u, u) * dot(v, v)) return false;
  return std::atan2(std::sqrt(xx), c) < kNeedleAngle;
}

/// meshcheck's fan test: true when, for some corner s, every triangle (s, e, e + 1) over the
/// edges e not at s faces the normal's way (each test in meshcheck's floating-point steps).
/// The result is that of trying every s with every edge, but the tests run in another order:
/// each corner first meets the few edges that rejected the corners before it (most recent
/// first), so that a polygon whose fans all fail at a few reflex places (a star, a comb, a
/// notch) costs O(n) tests instead of O(n^2); only a corner that passes them all scans its
/// edges in order, adding the edge that rejects it to that list.
bool has_fan(const std::vector<Vec3>& P, const std::int32_t* f, i64 n, const Vec3& nrm) {
  constexpr int kKillers = 8;
  i64 killers[kKillers];
  int known = 0;
  auto faces_its_way = [&](i64 s, i64 e) {  // the triangle (s, e, e + 1), e + 1 wrapping
    const Vec3& p0 = P[f[s]];
    return dot(cross(sub(P[f[e]], p0), sub(P[f[e + 1 == n ? 0 : e + 1]], p0)), nrm) > 0.0;
  };
  auto remember = [&](int at, i64 e) {  // moves or inserts e at the front of the list
    if (at == known && known < kKillers) ++known;
    for (int i = std::min(at, known - 1); i > 0; --i) killers[i] = killers[i - 1];
    killers[0] = e;
  };
  for (i64 s = 0; s < n; ++s) {
    const i64 before = s == 0 ? n - 1 : s - 1;  // the edges (before, s) and (s, s + 1) have no test
    bool rejected = false;
    for (int i = 0; i < known && !rejected; ++i) {
      const i64 e = killers[i];
      if (e != s && e != before && !faces_its_way(s, e)) {
        remember(i, e);
        rejected = true;
      }
    }
    for (i64 k = 1; k < n - 1 && !rejected; ++k) {
      const i64 e = s + k < n ? s + k : s + k - n;
      if (!faces_its_way(s, e)) {
        remember(known, e);
        rejected = true;
      }
    }
    if (!rejected) return true;
  }
  return false;
}

struct PolyShape {
  bool fan_ok = false, convex = false, planar = false;
};

/// meshcheck's _poly_shape, in the same floating-point steps: judged against the Newell normal,
/// `fan_ok` when a fan from some corner makes triangles that all face the normal's way.
PolyShape poly_shape(const std::vector<Vec3>& P, const std::int32_t* f, i64 n) {
  auto at = [&](i64 i) -> const Vec3& { return P[f[((i % n) + n) % n]]; };
  double nx = 0, ny = 0, nz = 0;
  for (i64 i = 0; i < n; ++i) {
    const Vec3 &a = at(i), &b = at(i + 1);
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double ln = std::sqrt(nx * nx + ny * ny + nz * nz);
  PolyShape shape;
  if (ln == 0) return shape;
  const Vec3 nrm{nx / ln, ny / ln, nz / ln};
  double scale = 0;
  for (i64 i = 0; i < n; ++i) {
    const Vec3 d = sub(at(i), at(i + 1));
    const double len = std::sqrt(dot(d, d));
    if (i == 0 || len > scale) scale = len;  // Python's max(): the first, then any larger
  }
  if (scale == 0) scale = 1.0;
  Vec3 c{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (i64 i = 0; i < n; ++i) sum += at(i)[k];
    c[k] = sum / static_cast<double>(n);
  }
  shape.planar = true;
  for (i64 i = 0; i < n && shape.planar; ++i) {
    shape.planar = std::fabs(dot(sub(at(i), c), nrm)) <= 0.01 * scale;
  }
  shape.convex = true;
  for (i64 i = 0; i < n; ++i) {
    if (dot(cross(sub(at(i), at(i - 1)), sub(at(i + 1), at(i))), nrm) <= 0.0) {
      shape.convex = false;
      break;
    }
  }
  shape.fan_ok = shape.convex || has_fan(P, f, n, nrm);
  return shape;
}

/// Rejects a soup whose arrays disagree (the one case where validate throws).
void check_structure(const PolygonSoup& soup) {
  const auto& O = soup.offsets;
  if (O.empty() || O.front() != 0 || O.back() != static_cast<i64>(soup.indices.size())) {
    throw Error(ErrorCode::InvalidArgument,
                "validate: the face offsets of '" + soup.name + "' do not span its index array");
  }
  for (std::size_t f = 0; f + 1 < O.size(); ++f) {
    if (O[f + 1] < O[f]) {
      throw Error(ErrorCode::InvalidArgument,
                  "validate: face offsets decrease at face " + std::to_string(f));
    }
  }
  const i64 nv = soup.vertex_count();
  for (std::size_t c = 0; c < soup.indices.size(); ++c) {
    if (soup.indices[c] < 0 || soup.indices[c] >= nv) {
      throw Error(ErrorCode::InvalidArgument, "validate: corner " + std::to_string(c) +
                                                  " has index " + std::to_string(soup.indices[c]) +
                                                  " out of range [0, " + std::to_string(nv) + ")");
    }
  }
}

/// Faces listed per non-manifold edge in its message (the rest are counted).
constexpr std::size_t kEdgeFaceLimit = 8;

/// An edge named in a message: its vertices as first traversed, and that half-edge's face.
struct EdgeRef {
  i64 corner, a, b, face;
  i64 faces;  // half-edges on the edge
  // For a non-manifold edge, the faces of its first half-edges, in corner order (a fixed array:
  // every non-manifold edge is offered to FirstK, and most are not kept).
  std::array<i64, kEdgeFaceLimit> listed{};
  std::size_t listed_count = 0;
};

/// What the messages need beyond the report: soup ids of the samples, and a few counts.
struct Details {
  std::vector<i64> nonfinite, few, zero_area, duplicate, duplicate_of, no_fan;
  std::vector<i64> duplicate_positions, unreferenced, nonmanifold_vertices;
  i64 few_count = 0;
  std::vector<EdgeRef> boundary, nonmanifold, misoriented;  // first in corner order
  std::vector<i64> component_first_face;                    // in report order
  std::vector<i64> patch_first_face;                        // in report order
  std::vector<std::uint8_t> half_genus;                     // 2 - chi - loops odd, per patch
  i64 referenced = 0, near_zero = 0, nonplanar = 0;
  bool zero_volume = false;
  // Warnings only (the report has no fields for them): original ids in `first`, soup ids here.
  IdSample needles, near_duplicates;
  std::vector<i64> needle, near_duplicate;
};

/// Adds an element to a report sample (by original id) and, unless null, its soup id to `ids`.
void add_sample(const PolygonSoup& soup, bool vertex, i64 id, IdSample& sample,
                std::vector<i64>* ids) {
  sample.add(vertex ? soup.original_vertex(id) : soup.original_face(id), kSampleLimit);
  if (ids && ids->size() < kSampleLimit) ids->push_back(id);
}

/// One half-edge in the bucket of its smaller vertex.
template <class Id>
struct HalfEdge {
  std::uint32_t other_up;  // the larger vertex, | 1 << 31 when traversed smaller -> larger
  Id cmin, cmax;           // its corners at the smaller and at the larger vertex
  Id face;
  std::int32_t other() const { return static_cast<std::int32_t>(other_up & 0x7fffffffu); }
  bool up() const { return other_up >> 31; }
  Id start() const { return up() ? cmin : cmax; }  // the corner it leaves from
};

/// What the passes of analyse() share: the soup and its arrays, the report and details they
/// fill, and the arrays one pass leaves for later ones (each comment names the pass that fills
/// it). Id is std::uint32_t when every count fits, else std::uint64_t.
template <class Id>
struct Analysis {
  static constexpr Id kNone = std::numeric_limits<Id>::max();

  Analysis(const PolygonSoup& s, ValidationReport& report, Details& details)
      : soup(s), r(report), d(details) {}

  const PolygonSoup& soup;
  ValidationReport& r;
  Details& d;
  const std::vector<Vec3>& P = soup.positions;
  const std::vector<std::int32_t>& I = soup.indices;
  const std::vector<i64>& O = soup.offsets;
  const Id nv = static_cast<Id>(soup.vertex_count());
  const Id nf = static_cast<Id>(soup.face_count());
  const Id nc = static_cast<Id>(I.size());

  std::vector<std::uint8_t> repeats;  // count_face_sizes: per face, 1 when an index repeats
  std::vector<std::uint8_t> used;     // check_vertices: per vertex, 1 when a face uses it
  // find_duplicate_positions: per vertex, the first referenced vertex at its position (itself
  // when there is none earlier); empty when no two referenced vertices share a position.
  std::vector<Id> first_at;
  // bucket_half_edges: the half-edges of smaller vertex v are half_edges[bucket[v], bucket[v + 1])
  // (both freed by classify_edges).
  std::vector<Id> bucket;
  std::vector<HalfEdge<Id>> half_edges;
  // join_across_edges: at the corner each half-edge of a manifold edge leaves from, the
  // neighbour face << 1 | (both traverse the edge alike); kNone elsewhere. count_boundary_loops
  // reuses it, and `fan`, for its own union-find, then frees both.
  std::vector<Id> across;
  std::vector<Id> fan;    // join_across_edges: per corner, the root (smallest corner) of its fan
  std::vector<Id> patch;  // join_across_edges: per face, its patch's root; number_patches: index
  std::vector<PatchInfo> info;         // number_patches: per patch, in order of first face
  std::vector<i64> first_face;         // number_patches: per patch, its first face
  std::vector<HalfEdge<Id>> boundary;  // classify_edges: the boundary edges, in bucket order
  // bounding_box: the frame the geometry is computed in (core/scale_frame.h), the positions in
  // it (`G`: `P` itself for the identity) and the bbox and its diagonal there.
  ScaleFrame frame;
  std::vector<Vec3> framed;
  const std::vector<Vec3>* G = &P;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  double diag = 0;
  double area = 0;                 // face_geometry: the surface area in the frame
  long double volume_origin = 0;   // face_geometry: 6 x the signed volume about the origin
  long double volume_centred = 0;  // face_geometry: the same about the bbox centre
};

/// Face sizes, faces with fewer than 3 corners and faces that repeat an index (`repeats`).
template <class Id>
void count_face_sizes(Analysis<Id>& ctx) {
  const auto& I = ctx.I;
  const auto& O = ctx.O;
  ValidationReport& r = ctx.r;
  ctx.repeats.assign(ctx.nf, 0);
  std::vector<i64> small_sizes(17, 0);
  std::vector<std::int32_t> scratch;
  IdSample few;
  for (Id f = 0; f < ctx.nf; ++f) {
    const i64 n = O[f + 1] - O[f];
    const std::int32_t* c = I.data() + O[f];
    if (n < 17) {
      ++small_sizes[n];
    } else {
      ++r.faces_by_size[n];
    }
    bool rep = false;
    if (n <= 16) {
      for (i64 i = 1; i < n && !rep; ++i) {
        for (i64 j = 0; j < i && !rep; ++j) rep = c[i] == c[j];
      }
    } else {
      scratch.assign(c, c + n);
      std::sort(scratch.begin(), scratch.end());
      rep = std::adjacent_find(scratch.begin(), scratch.end()) != scratch.end();
    }
    ctx.repeats[f] = rep;
    if (n < 3) add_sample(ctx.soup, false, f, r.faces_fewer_than_3, nullptr);
    if (rep) add_sample(ctx.soup, false, f, r.faces_repeating_index, nullptr);
    if (n < 3 || rep) add_sample(ctx.soup, false, f, few, &ctx.d.few);
  }
  ctx.d.few_count = few.count;
  for (i64 n = 0; n < 17; ++n) {
    if (small_sizes[n]) r.faces_by_size[n] = small_sizes[n];
  }
}

/// Referenced (`used`), unreferenced and non-finite vertices.
template <class Id>
void check_vertices(Analysis<Id>& ctx) {
  ctx.used.assign(ctx.nv, 0);
  for (std::int32_t v : ctx.I) ctx.used[v] = 1;
  for (Id v = 0; v < ctx.nv; ++v) {
    if (ctx.used[v]) {
      ++ctx.d.referenced;
    } else {
      add_sample(ctx.soup, true, v, ctx.r.unreferenced_vertices, &ctx.d.unreferenced);
    }
    if (!finite(ctx.P[v])) {
      add_sample(ctx.soup, true, v, ctx.r.nonfinite_vertices, &ctx.d.nonfinite);
    }
  }
}

/// Duplicate faces: the same sorted corner list (with multiplicity) as an earlier face.
template <class Id>
void find_duplicate_faces(Analysis<Id>& ctx) {
  const auto& I = ctx.I;
  const auto& O = ctx.O;
  std::vector<std::int32_t> a, b;
  auto sorted_corners = [&](i64 f, std::vector<std::int32_t>& out) {
    out.assign(I.begin() + O[f], I.begin() + O[f + 1]);
    std::sort(out.begin(), out.end());
  };
  auto hash = [&](i64 f) {
    const i64 n = O[f + 1] - O[f];
    u64 h = mix64(static_cast<u64>(n) + 0x51ed270b27a1f0c5ULL);
    if (n == 3) {
      std::int32_t x = I[O[f]], y = I[O[f] + 1], z = I[O[f] + 2];
      if (x > y) std::swap(x, y);
      if (y > z) std::swap(y, z);
      if (x > y) std::swap(x, y);
      for (std::int32_t v : {x, y, z}) h = mix64(h ^ static_cast<u64>(v));
    } else {
      sorted_corners(f, a);
      for (std::int32_t v : a) h = mix64(h ^ static_cast<u64>(v));
    }
    return h;
  };
  auto same = [&](i64 f, i64 g) {
    if (O[f + 1] - O[f] != O[g + 1] - O[g]) return false;
    sorted_corners(f, a);
    sorted_corners(g, b);
    return a == b;
  };
  i64 count = 0;
  FirstK<std::pair<i64, i64>> first;
  find_repeats(
      static_cast<i64>(ctx.nf), [](i64) { return true; }, hash, same,
      [&](i64 f, i64 g) {
        ++count;
        first.offer(f, {f, g});
      });
  for (const auto& [f, g] : first.sorted()) {
    add_sample(ctx.soup, false, f, ctx.r.duplicate_faces, &ctx.d.duplicate);
    ctx.d.duplicate_of.push_back(g);
  }
  ctx.r.duplicate_faces.count = count;
}

/// Duplicate positions among referenced vertices (== on doubles: -0 equals 0, NaN nothing).
template <class Id>
void find_duplicate_positions(Analysis<Id>& ctx) {
  const auto& P = ctx.P;
  auto include = [&](i64 v) {
    return ctx.used[v] && !std::isnan(P[v][0]) && !std::isnan(P[v][1]) && !std::isnan(P[v][2]);
  };
  auto hash = [&](i64 v) {
    u64 h = 0x243f6a8885a308d3ULL;
    for (int k = 0; k < 3; ++k) {
      const double x = P[v][k] + 0.0;  // -0 becomes +0
      u64 bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = mix64(h ^ bits);
    }
    return h;
  };
  auto same = [&](i64 v, i64 w) { return P[v] == P[w]; };
  i64 count = 0;
  FirstK<i64> first;
  find_repeats(static_cast<i64>(ctx.nv), include, hash, same, [&](i64 v, i64 w) {
    ++count;
    first.offer(v, v);
    if (ctx.first_at.empty()) {
      ctx.first_at.resize(ctx.nv);
      std::iota(ctx.first_at.begin(), ctx.first_at.end(), Id{0});
    }
    ctx.first_at[v] = static_cast<Id>(w);
  });
  for (i64 v : first.sorted()) {
    add_sample(ctx.soup, true, v, ctx.r.duplicate_positions, &ctx.d.duplicate_positions);
  }
  ctx.r.duplicate_positions.count = count;
}

/// Half-edges (`half_edges`), bucketed by their smaller vertex (`bucket`), in corner order
/// within equal vertices.
template <class Id>
void bucket_half_edges(Analysis<Id>& ctx) {
  const auto& I = ctx.I;
  const auto& O = ctx.O;
  const Id nv = ctx.nv, nf = ctx.nf;
  std::vector<Id>& bucket = ctx.bucket;
  bucket.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Id f = 0; f < nf; ++f) {
    for (i64 c = O[f], end = O[f + 1]; c < end; ++c) {
      const std::int32_t a = I[c], b = I[c + 1 < end ? c + 1 : O[f]];
      if (a != b) ++bucket[std::min(a, b) + 1];
    }
  }
  for (Id v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
  std::vector<HalfEdge<Id>>& half_edges = ctx.half_edges;
  half_edges.resize(bucket[nv]);
  {
    std::vector<Id> fill(bucket.begin(), bucket.end() - 1);
    for (Id f = 0; f < nf; ++f) {
      for (i64 c = O[f], end = O[f + 1]; c < end; ++c) {
        const i64 next = c + 1 < end ? c + 1 : O[f];
        const std::int32_t a = I[c], b = I[next];
        if (a == b) continue;
        const bool up = a < b;
        half_edges[fill[up ? a : b]++] = {
            static_cast<std::uint32_t>(up ? b : a) | (up ? 0x80000000u : 0u),
            static_cast<Id>(up ? c : next), static_cast<Id>(up ? next : c), f};
      }
    }
  }
  for (Id v = 0; v < nv; ++v) {  // stable sort by the larger vertex keeps corner order
    HalfEdge<Id>* first = half_edges.data() + bucket[v];
    HalfEdge<Id>* last = half_edges.data() + bucket[v + 1];
    auto less = [](const HalfEdge<Id>& x, const HalfEdge<Id>& y) { return x.other() < y.other(); };
    if (last - first < 2) continue;  // also keeps first + 1 off a null data() when empty
    if (last - first <= 32) {
      for (HalfEdge<Id>* i = first + 1; i < last; ++i) {
        const HalfEdge<Id> x = *i;
        HalfEdge<Id>* j = i;
        for (; j > first && less(x, *(j - 1)); --j) *j = *(j - 1);
        *j = x;
      }
    } else {
      std::stable_sort(first, last, less);
    }
  }
}

/// Calls visit(first, last) for the half-edges of every edge, in bucket order.
template <class Id, class Visit>
void for_each_edge(const Analysis<Id>& ctx, Visit visit) {
  const auto& half_edges = ctx.half_edges;
  for (Id v = 0; v < ctx.nv; ++v) {
    for (Id i = ctx.bucket[v], end = ctx.bucket[v + 1]; i < end;) {
      Id j = i + 1;
      while (j < end && half_edges[j].other() == half_edges[i].other()) ++j;
      visit(half_edges.data() + i, half_edges.data() + j);
      i = j;
    }
  }
}

/// Edges, first pass: their number, fans (corner unions), patches (face unions), and for every
/// manifold edge the neighbour across it (`across`).
template <class Id>
void join_across_edges(Analysis<Id>& ctx) {
  DisjointSets<Id> fans(ctx.nc), patches(ctx.nf);
  std::vector<Id>& across = ctx.across;
  across.assign(ctx.nc, Analysis<Id>::kNone);
  i64 edge_count = 0;
  for_each_edge(ctx, [&](const HalfEdge<Id>* h, const HalfEdge<Id>* end) {
    ++edge_count;
    for (const HalfEdge<Id>* k = h + 1; k < end; ++k) {
      fans.unite(h->cmin, k->cmin);
      fans.unite(h->cmax, k->cmax);
      patches.unite(h->face, k->face);
    }
    if (end - h == 2) {
      const Id same = h[0].up() == h[1].up();
      across[h[0].start()] = static_cast<Id>(h[1].face << 1 | same);
      across[h[1].start()] = static_cast<Id>(h[0].face << 1 | same);
    }
  });
  ctx.r.edges = edge_count;
  ctx.fan = std::move(fans).take_roots();
  ctx.patch = std::move(patches).take_roots();
}

/// Non-manifold vertices: more than one fan.
template <class Id>
void find_nonmanifold_vertices(Analysis<Id>& ctx) {
  std::vector<std::uint8_t> fan_count(ctx.nv, 0);
  for (Id c = 0; c < ctx.nc; ++c) {
    if (ctx.fan[c] == c && fan_count[ctx.I[c]] < 2) ++fan_count[ctx.I[c]];
  }
  for (Id v = 0; v < ctx.nv; ++v) {
    if (fan_count[v] > 1)
      add_sample(ctx.soup, true, v, ctx.r.nonmanifold_vertices, &ctx.d.nonmanifold_vertices);
  }
}

/// Components: referenced vertices joined through faces, numbered by first face, reported
/// largest first.
template <class Id>
void count_components(Analysis<Id>& ctx) {
  const auto& I = ctx.I;
  const auto& O = ctx.O;
  const Id nv = ctx.nv, nf = ctx.nf;
  DisjointSets<Id> vertices(nv);
  for (Id f = 0; f < nf; ++f) {
    for (i64 c = O[f] + 1; c < O[f + 1]; ++c) {
      vertices.unite(static_cast<Id>(I[O[f]]), static_cast<Id>(I[c]));
    }
  }
  constexpr Id kNone = Analysis<Id>::kNone;
  std::vector<Id> component_of_root(nv, kNone);
  std::vector<i64> faces_per_component, first_face;
  for (Id f = 0; f < nf; ++f) {
    if (O[f + 1] == O[f]) continue;
    Id& k = component_of_root[vertices.find(static_cast<Id>(I[O[f]]))];
    if (k == kNone) {
      k = static_cast<Id>(faces_per_component.size());
      faces_per_component.push_back(0);
      first_face.push_back(f);
    }
    ++faces_per_component[k];
  }
  ctx.r.components = static_cast<i64>(faces_per_component.size());
  std::vector<std::size_t> order(faces_per_component.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return faces_per_component[x] > faces_per_component[y];
  });
  for (std::size_t k : order) {
    ctx.r.component_faces.push_back(faces_per_component[k]);
    ctx.d.component_first_face.push_back(first_face[k]);
  }
}

/// Patches (`info`, `first_face`) with their faces and vertices (fans). The root of a face set
/// is its smallest face, so numbering in face order can overwrite the roots in place: `patch[f]`
/// becomes the patch index of face f.
template <class Id>
void number_patches(Analysis<Id>& ctx) {
  const auto& O = ctx.O;
  const Id nf = ctx.nf;
  std::vector<Id>& patch = ctx.patch;
  std::vector<PatchInfo>& info = ctx.info;
  {
    std::size_t roots = 0;
    for (Id f = 0; f < nf; ++f) roots += patch[f] == f;
    info.reserve(roots);
    ctx.first_face.reserve(roots);
  }
  for (Id f = 0; f < nf; ++f) {
    if (patch[f] == f) {
      patch[f] = static_cast<Id>(info.size());
      info.emplace_back();
      ctx.first_face.push_back(f);
    } else {
      patch[f] = patch[patch[f]];
    }
    ++info[patch[f]].faces;
  }
  for (Id f = 0; f < nf; ++f) {
    for (i64 c = O[f]; c < O[f + 1]; ++c) {
      if (ctx.fan[c] == static_cast<Id>(c)) ++info[patch[f]].vertices;
    }
  }
}

/// Edges, second pass: kinds per patch and overall, their samples, and the boundary edges for
/// the loops (`boundary`). Frees the half-edges.
template <class Id>
void classify_edges(Analysis<Id>& ctx) {
  const auto& I = ctx.I;
  ValidationReport& r = ctx.r;
  Details& d = ctx.d;
  FirstK<EdgeRef> first_boundary, first_nonmanifold, first_misoriented;  // by starting corner
  auto ref = [&](const HalfEdge<Id>& h, i64 count) {
    const std::int32_t lo = I[h.cmin], hi = I[h.cmax];
    return EdgeRef{static_cast<i64>(h.start()), h.up() ? lo : hi, h.up() ? hi : lo,
                   static_cast<i64>(h.face), count};
  };
  for_each_edge(ctx, [&](const HalfEdge<Id>* h, const HalfEdge<Id>* end) {
    PatchInfo& p = ctx.info[ctx.patch[h->face]];
    ++p.edges;
    const i64 count = end - h;
    if (count == 1) {
      ++p.boundary_edges;
      ctx.boundary.push_back(*h);
      first_boundary.offer(h->start(), ref(*h, count));
    } else if (count > 2) {
      ++p.nonmanifold_edges;
      ++r.nonmanifold_edges;
      EdgeRef e = ref(*h, count);
      for (const HalfEdge<Id>* k = h; k < end && e.listed_count < kEdgeFaceLimit; ++k) {
        e.listed[e.listed_count++] = static_cast<i64>(k->face);
      }
      first_nonmanifold.offer(h->start(), e);
    } else if (h[0].up() == h[1].up()) {
      ++r.misoriented_edges;
      first_misoriented.offer(h->start(), ref(*h, count));
    }
  });
  std::vector<HalfEdge<Id>>().swap(ctx.half_edges);
  std::vector<Id>().swap(ctx.bucket);
  r.boundary_edges = static_cast<i64>(ctx.boundary.size());
  d.boundary = first_boundary.sorted();
  d.nonmanifold = first_nonmanifold.sorted();
  d.misoriented = first_misoriented.sorted();
  auto pair_of = [&](const EdgeRef& e) {
    return std::array<i64, 2>{ctx.soup.original_vertex(e.a), ctx.soup.original_vertex(e.b)};
  };
  for (const EdgeRef& e : d.boundary) r.boundary_edge_sample.push_back(pair_of(e));
  for (const EdgeRef& e : d.nonmanifold) r.nonmanifold_edge_sample.push_back(pair_of(e));
  for (const EdgeRef& e : d.misoriented) r.misoriented_edge_sample.push_back(pair_of(e));
}

/// Orientability, overall and per patch: two-colours the faces across manifold edges (flip or
/// not), iteratively.
template <class Id>
void check_orientability(Analysis<Id>& ctx) {
  const auto& O = ctx.O;
  const auto& across = ctx.across;
  constexpr Id kNone = Analysis<Id>::kNone;
  std::vector<std::int8_t> flip(ctx.nf, -1);
  std::vector<Id> stack;
  for (Id s = 0; s < ctx.nf; ++s) {
    if (flip[s] >= 0) continue;
    flip[s] = 0;
    stack.push_back(s);
    while (!stack.empty()) {
      const Id x = stack.back();
      stack.pop_back();
      for (i64 c = O[x]; c < O[x + 1]; ++c) {
        if (across[c] == kNone) continue;
        const Id y = across[c] >> 1;
        const std::int8_t want = static_cast<std::int8_t>(flip[x] ^ (across[c] & 1));
        if (flip[y] < 0) {
          flip[y] = want;
          stack.push_back(y);
        } else if (flip[y] != want) {
          ctx.r.orientable = false;
          ctx.info[ctx.patch[s]].orientable = false;
        }
      }
    }
  }
  ctx.r.consistently_oriented = ctx.r.misoriented_edges == 0;
}

/// Boundary loops on the pinch-split surface: fans joined through boundary edges, their lengths
/// (longest first) and their number per patch. The union-find reuses `across` (only the fans
/// that boundary edges touch are initialised), then `fan` numbers the loops by their roots; both
/// are freed.
template <class Id>
void count_boundary_loops(Analysis<Id>& ctx) {
  const std::vector<HalfEdge<Id>>& boundary = ctx.boundary;
  std::vector<Id>& fan = ctx.fan;
  if (!boundary.empty()) {
    constexpr Id kNone = Analysis<Id>::kNone;
    std::vector<i64>& lengths = ctx.r.boundary_loop_lengths;
    DisjointSets<Id> loops(std::move(ctx.across));
    for (const HalfEdge<Id>& h : boundary) {
      loops.make_set(fan[h.cmin]);
      loops.make_set(fan[h.cmax]);
    }
    for (const HalfEdge<Id>& h : boundary) loops.unite(fan[h.cmin], fan[h.cmax]);
    std::vector<Id> root(boundary.size());
    for (std::size_t i = 0; i < boundary.size(); ++i) root[i] = loops.find(fan[boundary[i].cmin]);
    Id* loop_of_root = fan.data();  // fan roots are not needed any more
    for (Id x : root) loop_of_root[x] = kNone;
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      Id& k = loop_of_root[root[i]];
      if (k == kNone) {
        k = static_cast<Id>(lengths.size());
        lengths.push_back(0);
        ++ctx.info[ctx.patch[boundary[i].face]].boundary_loops;
      }
      ++lengths[k];
    }
    std::sort(lengths.begin(), lengths.end(), std::greater<>());
  }
  std::vector<Id>().swap(ctx.across);
  std::vector<Id>().swap(fan);
}

/// Euler characteristic overall and per patch, genus per patch (and overall for one patch);
/// the patches reported largest first (ties: first face).
template <class Id>
void patch_genera(Analysis<Id>& ctx) {
  ValidationReport& r = ctx.r;
  std::vector<PatchInfo>& info = ctx.info;
  r.euler_characteristic = ctx.d.referenced - r.edges + r.faces;
  std::vector<std::uint8_t> half_genus(info.size(), 0);
  for (std::size_t k = 0; k < info.size(); ++k) {
    PatchInfo& p = info[k];
    p.euler_characteristic = p.vertices - p.edges + p.faces;
    if (p.nonmanifold_edges != 0 || !p.orientable) continue;
    const i64 g2 = 2 - p.euler_characteristic - p.boundary_loops;
    if (g2 % 2 == 0) {
      p.genus = g2 / 2;
    } else {
      half_genus[k] = 1;
    }
  }
  std::vector<std::size_t> order(info.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return info[x].faces > info[y].faces; });
  for (std::size_t k : order) {
    r.patches.push_back(info[k]);
    ctx.d.patch_first_face.push_back(ctx.first_face[k]);
    ctx.d.half_genus.push_back(half_genus[k]);
  }
  if (r.patches.size() == 1) r.genus = r.patches[0].genus;
}

/// The bounding box of the positions (NaN coordinates left out) and its diagonal (`diag`).
template <class Id>
void bounding_box(Analysis<Id>& ctx) {
  ValidationReport& r = ctx.r;
  bool any[3] = {false, false, false};
  for (const Vec3& p : ctx.P) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(p[k])) continue;
      if (!any[k] || p[k] < r.bbox_min[k]) r.bbox_min[k] = p[k];
      if (!any[k] || p[k] > r.bbox_max[k]) r.bbox_max[k] = p[k];
      any[k] = true;
    }
  }
  // Areas and volumes of a mesh far from unit size would underflow or overflow: they are
  // computed in its power-of-two frame, exactly the same points.
  ctx.frame = scale_frame_of(ctx.P);
  if (!ctx.frame.identity()) {
    ctx.framed = ctx.P;
    scale_into(ctx.framed, ctx.frame);
    ctx.G = &ctx.framed;
  }
  for (int k = 0; k < 3; ++k) {
    ctx.lo[k] = std::ldexp(r.bbox_min[k], -ctx.frame.exponent);
    ctx.hi[k] = std::ldexp(r.bbox_max[k], -ctx.frame.exponent);
  }
  const Vec3 diagonal = sub(ctx.hi, ctx.lo);
  ctx.diag = std::sqrt(dot(diagonal, diagonal));
}

/// Per face: its area (summed), its share of the two volume sums, whether it has exactly zero
/// or near-zero area, and for a polygon whether it has a fan and is planar.
template <class Id>
void face_geometry(Analysis<Id>& ctx) {
  const auto& P = *ctx.G;  // in the frame
  const auto& I = ctx.I;
  const auto& O = ctx.O;
  ValidationReport& r = ctx.r;
  Details& d = ctx.d;
  const Vec3 centre{0.5 * (ctx.lo[0] + ctx.hi[0]), 0.5 * (ctx.lo[1] + ctx.hi[1]),
                    0.5 * (ctx.lo[2] + ctx.hi[2])};
  const double tiny = 1e-14 * ctx.diag * ctx.diag;
  for (Id f = 0; f < ctx.nf; ++f) {
    const i64 n = O[f + 1] - O[f];
    if (n < 3) continue;
    const std::int32_t* c = I.data() + O[f];
    bool all_finite = true;
    for (i64 k = 0; k < n && all_finite; ++k) all_finite = finite(P[c[k]]);
    const Vec3& p0 = P[c[0]];
    double fa = 0;
    bool degenerate = !ctx.repeats[f] && all_finite;
    for (i64 k = 1; k + 1 < n; ++k) {
      const Vec3 &p1 = P[c[k]], &p2 = P[c[k + 1]];
      const Vec3 cr = cross(sub(p1, p0), sub(p2, p0));
      fa += std::sqrt(dot(cr, cr)) * 0.5;
      ctx.volume_origin += static_cast<long double>(dot(p0, cross(p1, p2)));
      long double q[3][3];
      for (int j = 0; j < 3; ++j) {
        q[0][j] = static_cast<long double>(p0[j]) - centre[j];
        q[1][j] = static_cast<long double>(p1[j]) - centre[j];
        q[2][j] = static_cast<long double>(p2[j]) - centre[j];
      }
      ctx.volume_centred += q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) +
                            q[0][1] * (q[1][2] * q[2][0] - q[1][0] * q[2][2]) +
                            q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
      degenerate = degenerate && collinear(p0, p1, p2);
    }
    ctx.area += fa;
    if (degenerate) {
      add_sample(ctx.soup, false, f, r.zero_area_faces, &d.zero_area);
    } else if (!ctx.repeats[f] && fa < tiny) {  // including fa == 0 where rounding hides the area
      ++d.near_zero;
    }
    // Needles and caps: a corner angle below kNeedleAngle, on a face whose area is not exactly
    // zero (those are ZERO_AREA). A polygon is judged by its own corners (its triangulation, in
    // the report after the fixes, by its triangles').
    if (!degenerate && !ctx.repeats[f] && all_finite) {
      bool needle = false;
      for (i64 k = 0; k < n && !needle; ++k) {
        const Vec3& p = P[c[k]];
        needle = needle_corner(sub(P[c[k + 1 == n ? 0 : k + 1]], p),
                               sub(P[c[k == 0 ? n - 1 : k - 1]], p));
      }
      if (needle) add_sample(ctx.soup, false, f, d.needles, &d.needle);
    }
    if (n > 3) {
      const PolyShape shape = poly_shape(P, c, n);
      if (!shape.fan_ok) add_sample(ctx.soup, false, f, r.polygons_without_fan, &d.no_fan);
      if (!shape.planar) ++d.nonplanar;
    }
  }
}

/// Referenced vertices at a distinct position closer than 1e-12 diagonal to another one
/// (robustness.md G6; exact duplicates are find_duplicate_positions'), in the frame. Expected
/// O(n): one vertex per position (`first_at`, so that many copies of one point cost no more than
/// one) is hashed into a grid of cells 4 times that distance wide, and meets those of its own
/// cell and, on each axis where it lies within a quarter cell (plus a margin for the rounding of
/// its cell coordinate) of a side, those of the cell beyond: at most 8 cells, about 3.4 on
/// average. Every copy of a position so found is counted.
template <class Id>
void find_near_duplicate_positions(Analysis<Id>& ctx) {
  const auto& G = *ctx.G;
  const double near = 1e-12 * ctx.diag, cell = 4 * near;
  if (!(near > 0) || !std::isfinite(cell)) return;  // one point, or an infinite box
  constexpr Id kNone = Analysis<Id>::kNone;
  auto cell_of = [&](Id v, double* q, std::array<i64, 3>& base) {  // grid coordinates, cell
    for (int k = 0; k < 3; ++k) {
      q[k] = (G[v][k] - ctx.lo[k]) / cell;
      base[k] = static_cast<i64>(std::floor(q[k]));
    }
  };
  auto cell_hash = [](const std::array<i64, 3>& x) {
    u64 h = 0x13198a2e03707344ULL;
    for (i64 k : x) h = mix64(h ^ static_cast<u64>(k));
    return h;
  };
  auto first = [&](Id v) {  // the vertex that stands for v's position
    return ctx.first_at.empty() ? v : ctx.first_at[v];
  };
  auto included = [&](Id v) { return ctx.used[v] && finite(G[v]); };
  i64 m = 0;
  for (Id v = 0; v < ctx.nv; ++v) m += included(v) && first(v) == v;
  std::size_t slots = 16;
  while (slots < 2 * static_cast<std::size_t>(m)) slots *= 2;
  // Open addressing by cell hash; each slot heads a list (through `next`) of its cell's
  // vertices. Distinct cells with equal hashes share a list, which costs distance tests only.
  std::vector<u64> slot_hash(slots);
  std::vector<Id> head(slots, kNone), next(ctx.nv, kNone);
  auto slot_of = [&](u64 h) {
    std::size_t i = static_cast<std::size_t>(h) & (slots - 1);
    while (head[i] != kNone && slot_hash[i] != h) i = (i + 1) & (slots - 1);
    return i;
  };
  for (Id v = 0; v < ctx.nv; ++v) {
    if (!included(v) || first(v) != v) continue;
    double q[3];
    std::array<i64, 3> base;
    cell_of(v, q, base);
    const u64 h = cell_hash(base);
    const std::size_t i = slot_of(h);
    slot_hash[i] = h;
    next[v] = head[i];
    head[i] = v;
  }
  const double near2 = near * near;
  std::vector<std::uint8_t> found_near(ctx.nv, 0);
  for (Id v = 0; v < ctx.nv; ++v) {
    if (!included(v) || first(v) != v) continue;
    double q[3];
    std::array<i64, 3> base;
    cell_of(v, q, base);
    i64 from[3], to[3];
    for (int k = 0; k < 3; ++k) {
      const double t = q[k] - static_cast<double>(base[k]);  // where in its cell, in [0, 1)
      from[k] = t < 0.3 ? -1 : 0;
      to[k] = t > 0.7 ? 1 : 0;
    }
    bool found = false;
    for (i64 dx = from[0]; dx <= to[0] && !found; ++dx) {
      for (i64 dy = from[1]; dy <= to[1] && !found; ++dy) {
        for (i64 dz = from[2]; dz <= to[2] && !found; ++dz) {
          const std::size_t i = slot_of(cell_hash({base[0] + dx, base[1] + dy, base[2] + dz}));
          for (Id w = head[i]; w != kNone && !found; w = next[w]) {
            if (w == v || G[w] == G[v]) continue;
            const Vec3 e = sub(G[w], G[v]);
            found = dot(e, e) < near2;
          }
        }
      }
    }
    found_near[v] = found;
  }
  for (Id v = 0; v < ctx.nv; ++v) {
    if (included(v) && found_near[first(v)]) {
      add_sample(ctx.soup, true, v, ctx.d.near_duplicates, &ctx.d.near_duplicate);
    }
  }
}

/// The signed volume, whether it is zero (a flat or folded sheet), and the orientation.
template <class Id>
void enclosed_volume(Analysis<Id>& ctx) {
  ValidationReport& r = ctx.r;
  // Where every edge has two opposite half-edges the surface is a cycle and its volume does not
  // depend on the origin: the sum about the bbox centre is then the accurate one.
  const bool oriented = r.closed() && r.orientable && r.misoriented_edges == 0;
  const bool cycle = oriented && r.nonmanifold_edges == 0;
  // In the frame; the report's figures are scaled back (and may then be 0 or infinite for a
  // mesh near the ends of the double range: the decisions here do not use them).
  const double volume =
      static_cast<double>((cycle ? ctx.volume_centred : ctx.volume_origin) / 6.0L);
  const int e = ctx.frame.exponent;
  r.surface_area = std::ldexp(ctx.area, 2 * e);
  r.signed_volume = std::ldexp(volume, 3 * e);
  // Zero volume to within a tight bound. The terms are summed in long double about the centre,
  // so arithmetic adds little; what remains is the rounding of the coordinates themselves: a
  // sheet whose vertices are flat up to rounding (at most ulp(max |coordinate|) off its plane)
  // encloses at most about area * that. Hence area * (1e-12 diagonal + 16 eps max |coordinate|).
  double max_abs = 0;
  for (int k = 0; k < 3; ++k) {
    max_abs = std::max({max_abs, std::fabs(ctx.lo[k]), std::fabs(ctx.hi[k])});
  }
  const double flat_bound = ctx.area * (1e-12 * ctx.diag + 16 * 0x1p-53 * max_abs);
  ctx.d.zero_volume = oriented && r.manifold() && ctx.nf > 0 && std::fabs(volume) <= flat_bound;
  if (oriented && !ctx.d.zero_volume && std::isfinite(volume) && volume != 0) {
    r.orientation = volume > 0 ? Orientation::Outward : Orientation::Inward;
  }
}

/// The analysis, pass by pass (each pass reads only what the passes before it computed).
template <class Id>
void analyse(const PolygonSoup& soup, ValidationReport& r, Details& d) {
  r.vertices = soup.vertex_count();
  r.faces = soup.face_count();
  Analysis<Id> ctx(soup, r, d);
  count_face_sizes(ctx);
  check_vertices(ctx);
  find_duplicate_faces(ctx);
  find_duplicate_positions(ctx);
  bucket_half_edges(ctx);
  join_across_edges(ctx);
  find_nonmanifold_vertices(ctx);
  count_components(ctx);
  number_patches(ctx);
  classify_edges(ctx);
  check_orientability(ctx);
  count_boundary_loops(ctx);
  patch_genera(ctx);
  bounding_box(ctx);
  face_geometry(ctx);
  find_near_duplicate_positions(ctx);
  enclosed_volume(ctx);
}

/// "3 (line 5), 7 (line 9), ... (N in all)" for soup ids, named by their original ids.
std::string list_ids(const PolygonSoup& soup, bool vertex, const std::vector<i64>& ids, i64 total) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(vertex ? soup.original_vertex(ids[i]) : soup.original_face(ids[i]));
    s += source_suffix(soup, vertex, ids[i]);
  }
  if (total > static_cast<i64>(ids.size())) s += ", ... (" + std::to_string(total) + " in all)";
  return s;
}

/// "(1,2) in face 7 (line 9), ..." for edges, with original ids; with `all_faces` (non-manifold
/// edges), "(1,2) on 3 faces: 7 (line 9), 8 (line 10), 12 (line 14); ..." instead, naming every
/// face of each edge up to kEdgeFaceLimit.
std::string list_edges(const PolygonSoup& soup, const std::vector<EdgeRef>& edges, i64 total,
                       bool all_faces) {
  const char* between = all_faces ? "; " : ", ";  // the face lists hold commas
  std::string s;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const EdgeRef& e = edges[i];
    if (i) s += between;
    s += '(';
    s += std::to_string(soup.original_vertex(e.a));
    s += ',';
    s += std::to_string(soup.original_vertex(e.b));
    s += ')';
    if (all_faces) {
      const std::vector<i64> faces(e.listed.begin(), e.listed.begin() + e.listed_count);
      s += " on " + std::to_string(e.faces) + " faces: " + list_ids(soup, false, faces, e.faces);
    } else {
      s += " in face ";
      s += std::to_string(soup.original_face(e.face));
      s += source_suffix(soup, false, e.face);
    }
  }
  if (total > static_cast<i64>(edges.size())) {
    s += between + std::string("... (") + std::to_string(total) + " in all)";
  }
  return s;
}

std::string join_counts(const std::vector<i64>& values) {
  std::string s;
  for (std::size_t i = 0; i < values.size() && i < kSampleLimit; ++i) {
    if (i) s += ", ";
    s += std::to_string(values[i]);
  }
  if (values.size() > kSampleLimit) s += ", ...";
  return s;
}

/// The problems (in the order of validate.h) and warnings of an analysed soup.
void describe(const PolygonSoup& soup, const Details& d, ValidationReport& r) {
  auto problem = [&](ErrorCode code, std::string message) {
    r.problems.push_back({code, std::move(message)});
  };
  if (d.referenced < 4 || r.faces < 4) {
    problem(ErrorCode::TooFew, count_of(d.referenced, "referenced vertex", "referenced vertices") +
                                   " and " + count_of(r.faces, "face", "faces") +
                                   ": a closed surface needs at least 4 of each");
  }
  if (r.nonfinite_vertices.count) {
    problem(ErrorCode::NonFinite,
            count_of(r.nonfinite_vertices.count, "vertex has", "vertices have") +
                " a NaN or infinite coordinate: " +
                list_ids(soup, true, d.nonfinite, r.nonfinite_vertices.count));
  }
  if (d.few_count) {
    problem(ErrorCode::FewIndices,
            count_of(d.few_count, "face has", "faces have") +
                " fewer than 3 corners or a repeated index (" +
                std::to_string(r.faces_fewer_than_3.count) + " with < 3 corners, " +
                std::to_string(r.faces_repeating_index.count) +
                " repeating an index): " + list_ids(soup, false, d.few, d.few_count));
  }
  if (r.zero_area_faces.count) {
    problem(ErrorCode::ZeroArea, count_of(r.zero_area_faces.count, "face has", "faces have") +
                                     " exactly zero area (distinct but collinear corners): " +
                                     list_ids(soup, false, d.zero_area, r.zero_area_faces.count));
  }
  if (r.duplicate_faces.count) {
    std::string s;
    for (std::size_t i = 0; i < d.duplicate.size(); ++i) {
      const i64 f = d.duplicate[i], g = d.duplicate_of[i];
      if (i) s += ", ";
      s += std::to_string(soup.original_face(f));
      s += source_suffix(soup, false, f);
      s += " repeats ";
      s += std::to_string(soup.original_face(g));
      s += source_suffix(soup, false, g);
    }
    if (r.duplicate_faces.count > static_cast<i64>(d.duplicate.size())) {
      s += ", ... (" + std::to_string(r.duplicate_faces.count) + " in all)";
    }
    problem(ErrorCode::DuplicateFace, count_of(r.duplicate_faces.count, "face uses", "faces use") +
                                          " the same vertices as an earlier face: " + s +
                                          detail::kDuplicateFaceHint);
  }
  if (r.polygons_without_fan.count) {
    problem(ErrorCode::BadPolygon,
            count_of(r.polygons_without_fan.count, "polygon has", "polygons have") +
                " no fan from a corner that splits it into triangles facing its way: " +
                list_ids(soup, false, d.no_fan, r.polygons_without_fan.count) +
                detail::kBadPolygonHint);
  }
  if (r.components > 1) {
    std::vector<i64> first(
        d.component_first_face.begin(),
        d.component_first_face.begin() + std::min(d.component_first_face.size(), kSampleLimit));
    problem(ErrorCode::Components,
            std::to_string(r.components) +
                " components (faces joined through shared vertices); faces per component: " +
                join_counts(r.component_faces) +
                "; first face of each: " + list_ids(soup, false, first, r.components));
  }
  if (r.boundary_edges) {
    problem(ErrorCode::NotClosed,
            count_of(r.boundary_edges, "boundary edge", "boundary edges") + " in " +
                count_of(static_cast<i64>(r.boundary_loop_lengths.size()), "loop", "loops") +
                " (edges per loop: " + join_counts(r.boundary_loop_lengths) +
                "); first edges: " + list_edges(soup, d.boundary, r.boundary_edges, false));
  }
  if (r.nonmanifold_edges) {
    problem(ErrorCode::NonManifoldEdge,
            count_of(r.nonmanifold_edges, "edge has", "edges have") + " more than two faces: " +
                list_edges(soup, d.nonmanifold, r.nonmanifold_edges, true));
  }
  if (r.nonmanifold_vertices.count) {
    problem(ErrorCode::NonManifoldVertex,
            count_of(r.nonmanifold_vertices.count, "vertex has", "vertices have") +
                " more than one fan of faces (pinched): " +
                list_ids(soup, true, d.nonmanifold_vertices, r.nonmanifold_vertices.count));
  }
  if (!r.orientable) {
    std::vector<i64> first;
    i64 count = 0;
    for (std::size_t k = 0; k < r.patches.size(); ++k) {
      if (r.patches[k].orientable) continue;
      ++count;
      if (first.size() < kSampleLimit) first.push_back(d.patch_first_face[k]);
    }
    problem(ErrorCode::NonOrientable,
            "the surface cannot be oriented: " +
                count_of(count, "edge-connected patch is", "edge-connected patches are") +
                " one-sided (like a Moebius strip); first face of each: " +
                list_ids(soup, false, first, count));
  } else if (r.misoriented_edges) {
    problem(ErrorCode::InconsistentOrientation,
            count_of(r.misoriented_edges, "edge is", "edges are") +
                " traversed the same way by both of its faces (neighbours disagree): " +
                list_edges(soup, d.misoriented, r.misoriented_edges, false));
  }
  {
    auto genus_text = [&](std::size_t k) {
      const PatchInfo& p = r.patches[k];
      if (p.genus) return std::to_string(*p.genus);
      if (d.half_genus[k]) {
        return std::to_string(2 - p.euler_characteristic - p.boundary_loops) + "/2";
      }
      return std::string("undefined");
    };
    bool bad = false;
    for (std::size_t k = 0; k < r.patches.size(); ++k) {
      bad = bad || d.half_genus[k] || (r.patches[k].genus && *r.patches[k].genus != 0);
    }
    if (bad && r.patches.size() == 1) {
      const PatchInfo& p = r.patches[0];
      problem(ErrorCode::Genus, "genus " + genus_text(0) + " (Euler characteristic " +
                                    std::to_string(p.euler_characteristic) + ", " +
                                    count_of(p.boundary_loops, "boundary loop", "boundary loops") +
                                    "); only genus 0 maps to a sphere");
    } else if (bad) {
      std::string s;
      for (std::size_t k = 0; k < r.patches.size() && k < kSampleLimit; ++k) {
        if (k) s += ", ";
        s += genus_text(k);
      }
      if (r.patches.size() > kSampleLimit) s += ", ...";
      problem(ErrorCode::Genus, "genera of the " + std::to_string(r.patches.size()) +
                                    " edge-connected patches (largest first): " + s);
    }
  }
  if (d.zero_volume) {
    problem(ErrorCode::ZeroVolume, "the closed surface encloses no volume (signed volume " +
                                       detail::six_digits(r.signed_volume) + ", area " +
                                       detail::six_digits(r.surface_area) + ")" +
                                       detail::kZeroVolumeHint);
  }

  if (r.orientation == Orientation::Inward) {
    r.warnings.push_back("faces oriented inward (negative signed volume)");
  }
  std::string sizes;
  bool polygons = false;
  for (const auto& [n, count] : r.faces_by_size) {
    polygons = polygons || n != 3;
    if (!sizes.empty()) sizes += ", ";
    sizes += std::to_string(n) + ":" + std::to_string(count);
  }
  if (polygons) r.warnings.push_back("not all triangles (face sizes " + sizes + ")");
  if (d.nonplanar) {
    r.warnings.push_back(count_of(d.nonplanar, "non-planar polygon", "non-planar polygons"));
  }
  if (d.near_zero) {
    r.warnings.push_back(count_of(d.near_zero, "near-zero-area face", "near-zero-area faces") +
                         " (area below 1e-14 diagonal^2)");
  }
  if (d.needles.count) {
    r.warnings.push_back(
        count_of(d.needles.count, "needle or cap face", "needle or cap faces") +
        " (an angle below 1e-6 rad): " + list_ids(soup, false, d.needle, d.needles.count));
  }
  if (r.duplicate_positions.count) {
    r.warnings.push_back(count_of(r.duplicate_positions.count, "vertex shares", "vertices share") +
                         " the position of an earlier vertex: " +
                         list_ids(soup, true, d.duplicate_positions, r.duplicate_positions.count));
  }
  if (d.near_duplicates.count) {
    r.warnings.push_back(
        count_of(d.near_duplicates.count, "vertex lies", "vertices lie") +
        " within 1e-12 diagonal of another (not welded; --weld EPS merges them): " +
        list_ids(soup, true, d.near_duplicate, d.near_duplicates.count));
  }
  if (r.unreferenced_vertices.count) {
    r.warnings.push_back(
        count_of(r.unreferenced_vertices.count, "unreferenced vertex", "unreferenced vertices") +
        ": " + list_ids(soup, true, d.unreferenced, r.unreferenced_vertices.count));
  }
}

}  // namespace

ValidationReport validate(const PolygonSoup& soup) {
  check_structure(soup);
  ValidationReport r;
  Details d;
  // 32-bit ids when corners, faces (shifted left once) and vertices fit, with room for kNone.
  constexpr i64 kSmall = (i64{1} << 31) - 2;
  if (static_cast<i64>(soup.indices.size()) <= kSmall && soup.face_count() <= kSmall &&
      soup.vertex_count() <= kSmall) {
    analyse<std::uint32_t>(soup, r, d);
  } else {
    analyse<std::uint64_t>(soup, r, d);
  }
  describe(soup, d, r);
  return r;
}

}  // namespace spheremorph
