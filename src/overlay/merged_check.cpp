// merged_check.cpp: the invariants of a merged mesh (merged_check.h), in linear time.
//
// It runs on every morph, on merged meshes of tens of millions of faces, so no pass is worse than
// linear and no hash map of vertex pairs is built:
// - Edges: the half-edges are bucketed by their smaller endpoint (a counting sort into CSR
//   arrays); each bucket holds a vertex's few edges, sorted in place by the other endpoint, so
//   the uses of each undirected edge end up side by side.
// - Fans: a union-find on corners, joining the two corners at each endpoint of an edge shared by
//   two faces; the roots at a vertex are its fans. This does not assume the faces are oriented,
//   so a flipped face is reported as such and not as a broken fan.
// - Components: a union-find on vertices over the faces' edges (unreferenced vertices count as
//   components of their own).
// The geometric passes run over fixed blocks of faces or vertices, merged in block order, so the
// figures (the compensated area sum included) are the same for every thread count.
#include "spheremorph/overlay/merged_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "core/blocked.h"
#include "core/numeric.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"

namespace spheremorph {
namespace {

constexpr double kBaryTolerance = 1e-12;
constexpr double kSurfaceTolerance = 1e-9;
constexpr double kAreaTolerance = 1e-9;
constexpr std::size_t kMaxIds = 20;
// Items per partial result: fixed, for determinism (it decides how the area sum is rounded).
// Larger than the certificate's because these passes run on merged meshes of tens of millions of
// faces and each partial result carries several id lists.
constexpr std::int64_t kBlock = 1 << 16;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A count of offending items and the first kMaxIds of them, in order.
struct Tally {
  std::int64_t count = 0;
  std::vector<std::int64_t> ids;
  void add(std::int64_t id) {
    ++count;
    if (ids.size() < kMaxIds) ids.push_back(id);
  }
  void add(const Tally& later) {
    for (std::int64_t id : later.ids) {
      if (ids.size() >= kMaxIds) break;
      ids.push_back(id);
    }
    count += later.count;
  }
  std::string text() const { return format_ids(ids, count, kMaxIds); }
};

/// The largest value seen (NaN counts as infinite, so it can never pass a threshold) and where.
struct Largest {
  double value = 0;
  std::int64_t where = -1;
  void add(double x, std::int64_t id) {
    if (std::isnan(x)) x = kInf;
    if (x > value) {
      value = x;
      where = id;
    }
  }
  void add(const Largest& later) { add(later.value, later.where); }
};

/// Union-find with path halving; the smaller id becomes the root, so roots do not depend on the
/// order of the unions.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;
  }
  bool is_root(std::uint32_t x) const { return parent_[x] == x; }

 private:
  std::vector<std::uint32_t> parent_;
};

std::string text_of(double x) { return detail::six_digits(x); }

double bounding_box_diagonal(const Eigen::MatrixX3d& V) {
  if (V.rows() == 0) return 0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

struct Topology {
  Tally degenerate_faces;      ///< faces repeating a vertex
  Tally nonmanifold_edges;     ///< faces of edges used by more than two faces
  Tally boundary_edges;        ///< faces of edges used by one face
  Tally misoriented_edges;     ///< faces of edges used twice in the same direction
  Tally nonmanifold_vertices;  ///< vertices with more than one fan
  Tally other_components;      ///< the smallest vertex of each component but the first
  std::int64_t edges = 0;
};

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// Half-edge h = 3f + i runs from corner i of face f to corner i + 1; the corner of a half-edge
/// is its tail's.
std::uint32_t next_of(std::uint32_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
std::uint32_t prev_of(std::uint32_t h) { return h - h % 3 + (h % 3 + 2) % 3; }

/// The edge figures of one block of vertices (each edge is counted at its smaller endpoint).
struct EdgeBlock {
  Tally boundary, nonmanifold, misoriented;
  std::int64_t edges = 0;
  void add(const EdgeBlock& later) {
    boundary.add(later.boundary);
    nonmanifold.add(later.nonmanifold);
    misoriented.add(later.misoriented);
    edges += later.edges;
  }
};

/// Edges, fans and components of F (indices already checked to lie in [0, n)).
Topology topology_of(const Eigen::MatrixX3i& F, std::uint32_t n) {
  Topology t;
  const std::int64_t m = F.rows();
  const std::uint32_t halfedges = static_cast<std::uint32_t>(3 * m);
  auto tail = [&](std::uint32_t h) { return static_cast<std::uint32_t>(F(h / 3, h % 3)); };
  auto head = [&](std::uint32_t h) { return tail(next_of(h)); };
  for (std::int64_t f = 0; f < m; ++f) {
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0)) t.degenerate_faces.add(f);
  }

  // Bucket the half-edges by their smaller endpoint (CSR: offsets per vertex), each entry
  // (other endpoint << 32 | half-edge), so sorting a bucket groups each edge's uses, ties in
  // half-edge order.
  // The same pass counts each vertex's corners and notes its first (for the fans below).
  std::vector<std::uint32_t> offset(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::uint32_t> corners_at(n, 0), first_corner(n, kNone);
  for (std::uint32_t h = 0; h < halfedges; ++h) {
    const std::uint32_t u = tail(h), w = head(h);
    if (u != w) ++offset[std::min(u, w) + 1];
    if (corners_at[u]++ == 0) first_corner[u] = h;
  }
  for (std::size_t v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<std::uint64_t> bucket(offset.back());
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::uint32_t h = 0; h < halfedges; ++h) {
      const std::uint32_t u = tail(h), w = head(h);
      if (u != w) bucket[fill[std::min(u, w)]++] = std::uint64_t{std::max(u, w)} << 32 | h;
    }
  }

  // Each edge's uses; the opposite of each half-edge of an edge in exactly two faces.
  std::vector<std::uint32_t> opposite(halfedges, kNone);
  const EdgeBlock edge_figures = detail::blocked_reduce<EdgeBlock>(
      n, kBlock, [&](EdgeBlock& blk, std::int64_t first, std::int64_t last) {
        const auto lo_end = static_cast<std::uint32_t>(last);
        for (auto lo = static_cast<std::uint32_t>(first); lo < lo_end; ++lo) {
          std::uint64_t* const begin = bucket.data() + offset[lo];
          std::uint64_t* const end = bucket.data() + offset[lo + 1];
          // A vertex has a handful of edges: an insertion sort beats std::sort here.
          for (std::uint64_t* i = begin + 1; i < end; ++i) {
            const std::uint64_t key = *i;
            std::uint64_t* j = i;
            for (; j > begin && *(j - 1) > key; --j) *j = *(j - 1);
            *j = key;
          }
          for (std::uint64_t* group = begin; group < end;) {
            std::uint64_t* group_end = group + 1;
            while (group_end < end && (*group_end >> 32) == (*group >> 32)) ++group_end;
            ++blk.edges;
            const auto uses = group_end - group;
            const std::uint32_t h0 = static_cast<std::uint32_t>(group[0]);
            if (uses == 1) {
              blk.boundary.add(h0 / 3);
            } else if (uses > 2) {
              blk.nonmanifold.add(h0 / 3);
            } else {
              const std::uint32_t h1 = static_cast<std::uint32_t>(group[1]);
              if ((tail(h0) == lo) == (tail(h1) == lo)) blk.misoriented.add(h1 / 3);
              opposite[h0] = h1;
              opposite[h1] = h0;
            }
            group = group_end;
          }
        }
      });
  std::vector<std::uint64_t>().swap(bucket);
  t.boundary_edges = edge_figures.boundary;
  t.nonmanifold_edges = edge_figures.nonmanifold;
  t.misoriented_edges = edge_figures.misoriented;
  t.edges = edge_figures.edges;

  // Fans. Closed, edge-manifold and oriented (the usual case): walk around each vertex from one
  // of its corners to the next through opposite half-edges; one fan when the walk visits all of
  // the vertex's corners. Otherwise the walk is not defined: join the corners across every edge
  // of two faces with a union-find and count the roots at each vertex.
  if (t.degenerate_faces.count == 0 && t.boundary_edges.count == 0 &&
      t.nonmanifold_edges.count == 0 && t.misoriented_edges.count == 0) {
    t.nonmanifold_vertices = detail::blocked_reduce<Tally>(
        n, kBlock, [&](Tally& broken, std::int64_t begin, std::int64_t end) {
          for (std::int64_t v = begin; v < end; ++v) {
            const std::uint32_t start = first_corner[static_cast<std::size_t>(v)];
            const std::uint32_t count = corners_at[static_cast<std::size_t>(v)];
            if (count == 0) continue;
            std::uint32_t c = start, steps = 0;
            do {
              c = opposite[prev_of(c)];  // the edge into v, crossed: the next face's corner at v
              ++steps;
            } while (c != start && steps < count);
            if (c != start || steps != count) broken.add(v);
          }
        });
  } else {
    DisjointSets corners(halfedges);
    auto corner_at = [&](std::uint32_t h, std::uint32_t v) {
      return tail(h) == v ? h : next_of(h);
    };
    for (std::uint32_t h0 = 0; h0 < halfedges; ++h0) {
      const std::uint32_t h1 = opposite[h0];
      if (h1 == kNone || h1 < h0) continue;
      const std::uint32_t u = tail(h0), w = head(h0);
      corners.unite(corner_at(h0, u), corner_at(h1, u));
      corners.unite(corner_at(h0, w), corner_at(h1, w));
    }
    std::vector<std::uint8_t> fans(n, 0);
    for (std::uint32_t c = 0; c < halfedges; ++c) {
      if (corners.is_root(c) && fans[tail(c)] < 2) ++fans[tail(c)];
    }
    for (std::uint32_t v = 0; v < n; ++v) {
      if (fans[v] > 1) t.nonmanifold_vertices.add(v);
    }
  }

  DisjointSets vertices(n);
  for (std::int64_t f = 0; f < m; ++f) {
    vertices.unite(static_cast<std::uint32_t>(F(f, 0)), static_cast<std::uint32_t>(F(f, 1)));
    vertices.unite(static_cast<std::uint32_t>(F(f, 0)), static_cast<std::uint32_t>(F(f, 2)));
  }
  for (std::uint32_t v = 1; v < n; ++v) {
    if (vertices.is_root(v)) t.other_components.add(v);
  }
  return t;
}

/// Per-vertex figures of one block of merged vertices.
struct VertexBlock {
  Tally bad_face_ids, bad_bary_min, bad_bary_sum, bad_origin, inexact;
  double bary_min_a = kInf, bary_min_b = kInf;
  Largest bary_sum_error, position_error_a, position_error_b;
  void add(const VertexBlock& later) {
    bad_face_ids.add(later.bad_face_ids);
    bad_bary_min.add(later.bad_bary_min);
    bad_bary_sum.add(later.bad_bary_sum);
    bad_origin.add(later.bad_origin);
    inexact.add(later.inexact);
    bary_min_a = std::min(bary_min_a, later.bary_min_a);
    bary_min_b = std::min(bary_min_b, later.bary_min_b);
    bary_sum_error.add(later.bary_sum_error);
    position_error_a.add(later.position_error_a);
    position_error_b.add(later.position_error_b);
  }
};

/// Per-face figures of one block of merged faces.
struct FaceBlock {
  Tally bad_cell_ids;
  Largest surface_a, surface_b;
  detail::CompensatedSum area;
  std::int64_t negative = 0;
  void add(const FaceBlock& later) {
    bad_cell_ids.add(later.bad_cell_ids);
    surface_a.add(later.surface_a);
    surface_b.add(later.surface_b);
    area.add(later.area);
    negative += later.negative;
  }
};

double min_of(const Eigen::MatrixX3d& bary, Eigen::Index v) {
  const double x = bary.row(v).minCoeff();
  return std::isnan(x) ? -kInf : x;
}

/// |PA - sum bary * corners| for a vertex with a valid face id.
double position_error(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& bary, const Mesh& mesh,
                      std::int32_t face, Eigen::Index v) {
  Eigen::RowVector3d q = Eigen::RowVector3d::Zero();
  for (int k = 0; k < 3; ++k) q += bary(v, k) * mesh.V.row(mesh.F(face, k));
  return (P.row(v) - q).norm();
}

/// The plane of a face of a mesh: unit normal and a point; a degenerate face has no plane.
struct Plane {
  Eigen::RowVector3d normal, point;
  bool valid = false;
  Plane(const Mesh& mesh, std::int32_t face) : point(mesh.V.row(mesh.F(face, 0))) {
    normal = (mesh.V.row(mesh.F(face, 1)) - point).cross(mesh.V.row(mesh.F(face, 2)) - point);
    const double len = normal.norm();
    valid = len > 0;
    if (valid) normal /= len;
  }
  /// Distance of p from the plane; infinite for a degenerate face or a non-finite point.
  double distance(const Eigen::RowVector3d& p) const {
    const double d = valid ? std::fabs(normal.dot(p - point)) : kInf;
    return std::isnan(d) ? kInf : d;
  }
};

bool valid_face(std::int32_t face, const Mesh& mesh) { return face >= 0 && face < mesh.F.rows(); }

/// The sizes the merged mesh must have; "" when they agree.
std::string size_problem(const MergedMesh& M) {
  const std::int64_t n = M.PA.rows(), m = M.F.rows();
  auto rows = [&](const char* name, std::int64_t got, std::int64_t want) {
    return got == want ? std::string()
                       : std::string(name) + " has " + std::to_string(got) + " rows, expected " +
                             std::to_string(want);
  };
  for (const std::string& s : {
           rows("PB", M.PB.rows(), n),
           rows("S", M.S.rows(), n),
           rows("origin", static_cast<std::int64_t>(M.origin.size()), n),
           rows("source", M.source.rows(), n),
           rows("face_a", static_cast<std::int64_t>(M.face_a.size()), n),
           rows("face_b", static_cast<std::int64_t>(M.face_b.size()), n),
           rows("bary_a", M.bary_a.rows(), n),
           rows("bary_b", M.bary_b.rows(), n),
           rows("cell_face_a", static_cast<std::int64_t>(M.cell_face_a.size()), m),
           rows("cell_face_b", static_cast<std::int64_t>(M.cell_face_b.size()), m),
       }) {
    if (!s.empty()) return s;
  }
  if (3 * m > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()) ||
      n > std::numeric_limits<std::int32_t>::max()) {
    return "too large to check (" + std::to_string(m) + " faces)";
  }
  return "";
}

/// Whether the source ids of merged vertex v fit its origin and the inputs' vertex counts.
bool valid_origin(const MergedMesh& M, Eigen::Index v, std::int64_t na, std::int64_t nb) {
  auto in = [](std::int32_t id, std::int64_t count) { return id >= 0 && id < count; };
  const auto s = M.source.row(v);
  switch (M.origin[static_cast<std::size_t>(v)]) {
    case MergedOrigin::VertexA:
      return in(s(0), na);
    case MergedOrigin::VertexB:
      return in(s(2), nb);
    case MergedOrigin::VertexAB:
      return in(s(0), na) && in(s(2), nb);
    case MergedOrigin::Crossing:
      return in(s(0), na) && in(s(1), na) && s(0) != s(1) && in(s(2), nb) && in(s(3), nb) &&
             s(2) != s(3);
  }
  return false;
}

/// Whether an input vertex is carried over exactly (PA or PB is the input row, bit for bit).
bool exact_input(const MergedMesh& M, Eigen::Index v, const Mesh& A, const Mesh& B) {
  const MergedOrigin o = M.origin[static_cast<std::size_t>(v)];
  if (o == MergedOrigin::VertexA || o == MergedOrigin::VertexAB) {
    for (int k = 0; k < 3; ++k) {
      if (!(M.PA(v, k) == A.V(M.source(v, 0), k))) return false;
    }
  }
  if (o == MergedOrigin::VertexB || o == MergedOrigin::VertexAB) {
    for (int k = 0; k < 3; ++k) {
      if (!(M.PB(v, k) == B.V(M.source(v, 2), k))) return false;
    }
  }
  return true;
}

}  // namespace

MergedInvariants check_merged_mesh(const MergedMesh& M, const Mesh& A, const Mesh& B) {
  MergedInvariants r;
  const std::int64_t n = M.PA.rows(), m = M.F.rows();
  if (const std::string problem = size_problem(M); !problem.empty()) {
    r.failure = "sizes: " + problem;
    return r;
  }
  Tally bad_indices;
  for (std::int64_t f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (M.F(f, k) < 0 || M.F(f, k) >= n) {
        bad_indices.add(f);
        break;
      }
    }
  }
  if (bad_indices.count > 0) {
    r.failure = "face indices: faces " + bad_indices.text() + " name a vertex outside [0, " +
                std::to_string(n) + ")";
    return r;
  }

  // Topology.
  const Topology t = topology_of(M.F, static_cast<std::uint32_t>(n));
  r.manifold = t.degenerate_faces.count == 0 && t.nonmanifold_edges.count == 0 &&
               t.nonmanifold_vertices.count == 0;
  r.closed = t.boundary_edges.count == 0 && t.nonmanifold_edges.count == 0 &&
             t.degenerate_faces.count == 0;
  // Consistent orientation where edges are shared; a boundary edge is a failure of closed.
  r.oriented = t.misoriented_edges.count == 0 && t.nonmanifold_edges.count == 0 &&
               t.degenerate_faces.count == 0;
  r.connected = t.other_components.count == 0 && n > 0;
  r.euler = n - t.edges + m;
  r.genus0 = r.closed && r.manifold && r.connected && r.euler == 2;

  // Per vertex: containment, origins, exactness, positions against coordinates.
  const std::int64_t na = A.V.rows(), nb = B.V.rows();
  const VertexBlock vt = detail::blocked_reduce<VertexBlock>(
      n, kBlock, [&](VertexBlock& blk, std::int64_t begin, std::int64_t end) {
        for (std::int64_t v = begin; v < end; ++v) {
          const std::int32_t fa = M.face_a[static_cast<std::size_t>(v)];
          const std::int32_t fb = M.face_b[static_cast<std::size_t>(v)];
          if (!valid_face(fa, A) || !valid_face(fb, B)) {
            blk.bad_face_ids.add(v);
          } else {
            blk.position_error_a.add(position_error(M.PA, M.bary_a, A, fa, v), v);
            blk.position_error_b.add(position_error(M.PB, M.bary_b, B, fb, v), v);
          }
          const double min_a = min_of(M.bary_a, v), min_b = min_of(M.bary_b, v);
          blk.bary_min_a = std::min(blk.bary_min_a, min_a);
          blk.bary_min_b = std::min(blk.bary_min_b, min_b);
          if (!(min_a >= -kBaryTolerance) || !(min_b >= -kBaryTolerance)) blk.bad_bary_min.add(v);
          const double sum_error =
              std::max(std::fabs(M.bary_a.row(v).sum() - 1), std::fabs(M.bary_b.row(v).sum() - 1));
          blk.bary_sum_error.add(sum_error, v);
          if (!(sum_error <= kBaryTolerance)) blk.bad_bary_sum.add(v);
          if (!valid_origin(M, v, na, nb)) {
            blk.bad_origin.add(v);
          } else if (!exact_input(M, v, A, B)) {
            blk.inexact.add(v);
          }
        }
      });
  r.bary_min_a = n > 0 ? vt.bary_min_a : 0;
  r.bary_min_b = n > 0 ? vt.bary_min_b : 0;
  r.bary_sum_error = vt.bary_sum_error.value;
  r.inexact_input_vertices = vt.inexact.count;

  // Per face: cells in range, distance from the cells' planes, spherical area.
  const double diag_a = bounding_box_diagonal(A.V), diag_b = bounding_box_diagonal(B.V);
  const FaceBlock ft = detail::blocked_reduce<FaceBlock>(
      m, kBlock, [&](FaceBlock& blk, std::int64_t begin, std::int64_t end) {
        for (std::int64_t f = begin; f < end; ++f) {
          const std::int32_t ca = M.cell_face_a[static_cast<std::size_t>(f)];
          const std::int32_t cb = M.cell_face_b[static_cast<std::size_t>(f)];
          if (!valid_face(ca, A) || !valid_face(cb, B)) {
            blk.bad_cell_ids.add(f);
          } else {
            const Plane plane_a(A, ca), plane_b(B, cb);
            double da = 0, db = 0;
            for (int k = 0; k < 3; ++k) {
              da = std::max(da, plane_a.distance(M.PA.row(M.F(f, k))));
              db = std::max(db, plane_b.distance(M.PB.row(M.F(f, k))));
            }
            blk.surface_a.add(da / diag_a, f);
            blk.surface_b.add(db / diag_b, f);
          }
          const double area =
              signed_spherical_area(M.S.row(M.F(f, 0)), M.S.row(M.F(f, 1)), M.S.row(M.F(f, 2)));
          blk.area.add(area);
          blk.negative += area < 0;
        }
      });
  r.surface_distance_a = ft.surface_a.value;
  r.surface_distance_b = ft.surface_b.value;
  r.sphere_area_sum_over_4pi = ft.area.value() / (4 * std::numbers::pi);
  r.negative_sphere_faces = ft.negative;
  const double position_a = vt.position_error_a.value / diag_a;
  const double position_b = vt.position_error_b.value / diag_b;

  // The first failed check, in the order of merged_check.h.
  auto fail = [&](const std::string& s) {
    if (r.failure.empty()) r.failure = s;
  };
  if (t.degenerate_faces.count > 0) {
    fail("manifold: faces " + t.degenerate_faces.text() + " repeat a vertex");
  }
  if (t.nonmanifold_edges.count > 0) {
    fail("manifold: " + std::to_string(t.nonmanifold_edges.count) +
         " edges in more than two faces, at faces " + t.nonmanifold_edges.text());
  }
  if (t.boundary_edges.count > 0) {
    fail("closed: " + std::to_string(t.boundary_edges.count) +
         " edges in only one face, at faces " + t.boundary_edges.text());
  }
  if (t.misoriented_edges.count > 0) {
    fail("oriented: " + std::to_string(t.misoriented_edges.count) +
         " edges used twice in the same direction, at faces " + t.misoriented_edges.text());
  }
  if (t.nonmanifold_vertices.count > 0) {
    fail("manifold: vertices " + t.nonmanifold_vertices.text() +
         " have more than one fan of faces");
  }
  if (!r.connected) {
    fail("connected: " + std::to_string(t.other_components.count + 1) + " components; vertices " +
         t.other_components.text() + " are the first of components other than vertex 0's");
  }
  if (r.euler != 2) fail("genus0: Euler characteristic V - E + F = " + std::to_string(r.euler));
  if (vt.bad_face_ids.count > 0) {
    fail("containment: merged vertices " + vt.bad_face_ids.text() +
         " name a face of A or B out of range");
  }
  if (vt.bad_bary_min.count > 0) {
    fail("containment: merged vertices " + vt.bad_bary_min.text() +
         " have a barycentric coordinate < -1e-12 (smallest on A " + text_of(r.bary_min_a) +
         ", on B " + text_of(r.bary_min_b) + ")");
  }
  if (vt.bad_bary_sum.count > 0) {
    fail("containment: merged vertices " + vt.bad_bary_sum.text() +
         " have barycentric coordinates whose sum is off 1 by more than 1e-12 (up to " +
         text_of(r.bary_sum_error) + ")");
  }
  if (ft.bad_cell_ids.count > 0) {
    fail("containment: merged faces " + ft.bad_cell_ids.text() +
         " name a cell face of A or B out of range");
  }
  if (!(r.surface_distance_a <= kSurfaceTolerance)) {
    fail("surface distance A: a corner of merged face " + std::to_string(ft.surface_a.where) +
         " lies " + text_of(r.surface_distance_a) +
         " of A's bounding-box diagonal from the plane of its face of A (> 1e-9)");
  }
  if (!(r.surface_distance_b <= kSurfaceTolerance)) {
    fail("surface distance B: a corner of merged face " + std::to_string(ft.surface_b.where) +
         " lies " + text_of(r.surface_distance_b) +
         " of B's bounding-box diagonal from the plane of its face of B (> 1e-9)");
  }
  if (!(position_a <= kSurfaceTolerance)) {
    fail("positions: PA of merged vertex " + std::to_string(vt.position_error_a.where) + " is " +
         text_of(position_a) + " of A's diagonal from its barycentric point on face_a (> 1e-9)");
  }
  if (!(position_b <= kSurfaceTolerance)) {
    fail("positions: PB of merged vertex " + std::to_string(vt.position_error_b.where) + " is " +
         text_of(position_b) + " of B's diagonal from its barycentric point on face_b (> 1e-9)");
  }
  if (!(std::fabs(r.sphere_area_sum_over_4pi - 1) <= kAreaTolerance)) {
    fail("sphere area: the signed spherical areas of the merged faces sum to " +
         text_of(r.sphere_area_sum_over_4pi) + " x 4 pi (" +
         std::to_string(r.negative_sphere_faces) + " negative faces)");
  }
  if (vt.bad_origin.count > 0) {
    fail("origins: merged vertices " + vt.bad_origin.text() +
         " have source ids that do not fit their origin");
  }
  if (vt.inexact.count > 0) {
    fail("inexact input vertices: merged vertices " + vt.inexact.text() +
         " are input vertices whose PA or PB is not the input position exactly");
  }
  r.ok = r.failure.empty();
  return r;
}

}  // namespace spheremorph
