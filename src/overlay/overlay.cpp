// overlay.cpp: the merged mesh of two sphere maps from the two sets of edge walks.
//
// 1. Walk every edge of A through B and every edge of B through A (overlay_walk.cpp). Each walk
//    lists, in order along its edge, the merged vertices inside it (crossings and vertices of the
//    other mesh) and, for each piece between two of them, the faces of the other mesh on its left
//    and right.
// 2. Merged vertices: A's vertices, B's vertices (a vertex of B located at a vertex of A is that
//    vertex), then the crossings in the order of A's edges. A crossing found walking B's edge eb
//    is matched to the one found walking A's edge ea by the pair (ea, eb).
// 3. Cells: a merged face is the intersection of a face fa of A and a face fb of B. Every piece of
//    an edge is a side of the two cells on its left and right, so each piece gives two directed
//    sides labelled (fa, fb) with the cell on their left (pieces shared by an A and a B edge once).
//    Sorting the sides by (fa, fb) and chaining them gives each cell's boundary, counter-clockwise;
//    cells are strictly convex, so a fan triangulates them.
// 4. Attributes: each merged vertex's face and barycentric coordinates in A and in B by central
//    projection, and its positions PA, PB and S.
// The walks decide everything combinatorial exactly; only step 4 computes coordinates.
#include "spheremorph/overlay/overlay.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh_adjacency.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "overlay/overlay_walk.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/progress.h"

namespace spheremorph {

namespace {

using detail::Clock;
using detail::EdgeWalks;
using detail::MeshAdjacency;
using detail::MeshLocation;
using detail::seconds_since;
using detail::WalkEvent;
using detail::WalkMesh;
using detail::WalkSpan;

[[noreturn]] void broken(const std::string& what) {
  throw Error(ErrorCode::Internal, "overlay: " + what);
}

using detail::kParallelOverlay;

/// A directed side of a cell: the piece from -> to has the cell (fa, fb) on its left; bucketed by
/// fa, so only fb is stored.
struct Side {
  std::int32_t fb, from, to;
};

/// Where a point lies in one mesh, as a face and barycentric coordinates there.
struct FacePoint {
  std::int32_t face;
  Eigen::Vector3d bary;
};

/// Coordinates (1 - t, t) of x on the chord u -> w: the central projection of x (on the great
/// circle of u and w) onto the line through u and w.
double chord_parameter(const Eigen::Vector3d& x, const Eigen::Vector3d& u,
                       const Eigen::Vector3d& w) {
  const Eigen::Vector3d n = u.cross(w);
  const double lambda = x.cross(w).dot(n), mu = u.cross(x).dot(n);
  const double sum = lambda + mu;
  if (!(sum > 0)) return 0.5;  // unreachable for a point of the arc; keep it finite
  return std::clamp(mu / sum, 0.0, 1.0);
}

/// The corners of face f of a mesh as sphere points.
Eigen::Vector3d sphere_corner(const WalkMesh& m, std::int32_t f, int j) {
  return m.S.row(m.F(f, j % 3)).transpose();
}

/// Barycentric coordinates of sphere point x in mesh m at location loc, by central projection.
/// The walk located x exactly, so negative coordinates can only be rounding: they are set to 0
/// and the rest renormalised.
FacePoint face_point(const WalkMesh& m, const MeshLocation& loc, const Eigen::Vector3d& x) {
  FacePoint p{-1, Eigen::Vector3d::Zero()};
  if (loc.kind == MeshLocation::Vertex) {
    const std::int32_t h = m.adj.vertex_face[loc.id];
    p.face = h / 3;
    p.bary(h % 3) = 1;
  } else if (loc.kind == MeshLocation::Edge) {
    const std::int32_t h = m.adj.edge_face[loc.id];
    p.face = h / 3;
    const int j = h % 3;
    const double t =
        chord_parameter(x, sphere_corner(m, p.face, j), sphere_corner(m, p.face, j + 1));
    p.bary(j) = 1 - t;
    p.bary((j + 1) % 3) = t;
  } else {
    p.face = loc.id;
    const Eigen::Vector3d a = sphere_corner(m, p.face, 0), b = sphere_corner(m, p.face, 1),
                          c = sphere_corner(m, p.face, 2);
    Eigen::Vector3d w(x.dot(b.cross(c)), x.dot(c.cross(a)), x.dot(a.cross(b)));
    w = w.cwiseMax(0.0);
    const double sum = w.sum();
    p.bary = sum > 0 ? Eigen::Vector3d(w / sum) : Eigen::Vector3d::Constant(1.0 / 3);
  }
  return p;
}

/// The position of p on the surface: the barycentric blend of the face's corners, or the corner
/// itself when p is one, so a merged vertex that is an input vertex keeps its position bit for bit.
Eigen::RowVector3d blend(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const FacePoint& p) {
  for (int j = 0; j < 3; ++j) {
    if (p.bary(j) == 1) return V.row(F(p.face, j));  // an input vertex, exactly
  }
  return p.bary(0) * V.row(F(p.face, 0)) + p.bary(1) * V.row(F(p.face, 1)) +
         p.bary(2) * V.row(F(p.face, 2));
}

void check_inputs(const Mesh& M, const Eigen::MatrixX3d& S, const char* name) {
  if (S.rows() != M.V.rows()) {
    throw Error(ErrorCode::InvalidArgument, std::string("overlay: the sphere map of ") + name +
                                                " has " + std::to_string(S.rows()) + " rows for " +
                                                std::to_string(M.V.rows()) + " vertices");
  }
  if (M.F.rows() < 4) {
    throw Error(ErrorCode::InvalidArgument,
                std::string("overlay: mesh ") + name + " has fewer than 4 faces");
  }
}

/// Refuses a merged mesh of more faces than the budget (0: none). Checked twice, on the
/// prediction (`what` = "about") before anything is allocated and on the exact count ("exactly")
/// as soon as the crossings are known, so an oversized overlay fails before its cells are built.
void check_face_budget(std::int64_t faces, std::int64_t budget, const char* what) {
  if (budget <= 0 || faces <= budget) return;
  throw Error(ErrorCode::TooLarge, std::string("overlay: the merged mesh would have ") + what +
                                       " " + std::to_string(faces) + " faces, over the budget of " +
                                       std::to_string(budget) + " (--max-faces)");
}

/// The most crossings the walks may find before they give up (0: no limit), so a pair far over
/// the budget stops during the walks rather than after them. Faces = 2 V - 4 and
/// V >= nA + nB - (coincident) + K: K > budget / 2 is over it for sure.
std::int64_t crossing_limit(std::int64_t budget) { return budget > 0 ? budget / 2 + 1 : 0; }

/// The two walk sets: every edge of A through B, every edge of B through A.
struct Walks {
  EdgeWalks a, b;
};

/// One walk set, timed. An exception cannot leave an OpenMP section, so it is kept in `error`
/// for the caller to rethrow once both sections are done.
void timed_walk_set(const WalkMesh& walker, const WalkMesh& ground, std::int64_t max_crossings,
                    const ProgressFn& progress, const std::string& stage, EdgeWalks& walks,
                    double& seconds, std::exception_ptr& error) {
  try {
    const Clock::time_point t = Clock::now();
    walks = detail::walk_edges(walker, ground, max_crossings, progress, stage);
    seconds = seconds_since(t);
  } catch (...) {
    error = std::current_exception();
  }
}

/// Both walk sets, on two threads when the meshes are large enough to pay for the second: the
/// sets are independent, each reads both meshes and writes only its own result. A failure of A's
/// walks is reported before one of B's, whichever happened first.
Walks walk_both(const WalkMesh& wa, const WalkMesh& wb, std::int64_t max_crossings,
                const ProgressFn& progress, OverlayStats& st) {
  // Two threads only where OpenMP may use two (--threads 1 means one).
  const bool parallel =
      static_cast<std::int64_t>(wa.adj.vertices) + wb.adj.vertices >= kParallelOverlay &&
      omp_get_max_threads() > 1;
  Walks walks;
  std::exception_ptr walk_error[2];
#pragma omp parallel sections num_threads(2) if (parallel)
  {
#pragma omp section
    timed_walk_set(wa, wb, max_crossings, progress, "walk A", walks.a, st.seconds_walk_a,
                   walk_error[0]);
#pragma omp section
    timed_walk_set(wb, wa, max_crossings, progress, "walk B", walks.b, st.seconds_walk_b,
                   walk_error[1]);
  }
  for (const std::exception_ptr& e : walk_error) {
    if (e) std::rethrow_exception(e);
  }
  return walks;
}

/// The number of crossings K. Each crossing of an edge of A with an edge of B is met by the
/// walks of both edges, so the two sets must count the same.
std::int64_t agreed_crossings(const Walks& walks) {
  const std::int64_t K = walks.a.crossings;
  if (walks.b.crossings != K) {
    broken("the walks of A's edges found " + std::to_string(K) + " crossings, those of B's " +
           std::to_string(walks.b.crossings));
  }
  return K;
}

/// Merged vertex ids: A's vertices keep theirs, B's follow (a vertex of B at a vertex of A is
/// that vertex), then the crossings from crossing_base on.
struct VertexIds {
  std::vector<std::int32_t> of_b;  ///< per vertex of B
  std::int64_t crossing_base = 0;
};

/// Numbers B's vertices and counts the coincident ones and those inside an edge of the other
/// mesh. Coincidence must be seen from both sides: a vertex of B at a vertex of A is only merged
/// when A's walks put that vertex of A at it too.
VertexIds number_vertices(const Walks& walks, std::int32_t nA, std::int32_t nB, OverlayStats& st) {
  VertexIds ids;
  ids.of_b.resize(nB);
  std::int64_t next = nA;
  for (std::int32_t b = 0; b < nB; ++b) {
    const MeshLocation& loc = walks.b.vertex_location[b];
    if (loc.kind == MeshLocation::Vertex) {
      if (!(walks.a.vertex_location[loc.id] == MeshLocation{MeshLocation::Vertex, b})) {
        broken("vertex " + std::to_string(b) + " of B is at vertex " + std::to_string(loc.id) +
               " of A, but not the other way round");
      }
      ids.of_b[b] = loc.id;
      ++st.coincident_vertices;
    } else {
      st.b_on_a_edges += loc.kind == MeshLocation::Edge;
      ids.of_b[b] = static_cast<std::int32_t>(next++);
    }
  }
  for (std::int32_t a = 0; a < nA; ++a) {
    st.a_on_b_edges += walks.a.vertex_location[a].kind == MeshLocation::Edge;
  }
  ids.crossing_base = next;
  return ids;
}

/// The exact merged size, refused over the budget before the cells are allocated; the ids must
/// fit int32 with room for the 2 V - 4 faces.
OverlaySize merged_size(std::int64_t crossing_base, std::int64_t K, std::int64_t budget) {
  const std::int64_t nM = crossing_base + K;
  if (nM > INT32_MAX / 2) broken("more than 2^30 merged vertices");
  const std::int64_t nF = 2 * nM - 4;
  check_face_budget(nF, budget, "exactly");
  return OverlaySize{K, nM, nF};
}

/// A vertex inside an edge of the other mesh is an event of that edge's walk, and vice versa: the
/// events each walk set met must be as many as the vertices the other set located inside edges.
void check_vertex_event_counts(const Walks& walks, const OverlayStats& st) {
  if (walks.a.ground_vertex_events != st.b_on_a_edges ||
      walks.b.ground_vertex_events != st.a_on_b_edges) {
    broken("the walks disagree about vertices lying inside edges");
  }
}

/// A ground vertex met inside walker edge e must be where the other walk set located it: inside
/// e. `walker` and `ground` name the meshes ("A", "B") for the message.
void check_vertex_inside_edge(const EdgeWalks& ground_walks, std::int32_t v, std::int32_t e,
                              const char* walker, const char* ground) {
  if (!(ground_walks.vertex_location[v] == MeshLocation{MeshLocation::Edge, e})) {
    broken("edge " + std::to_string(e) + " of " + walker + " passes through vertex " +
           std::to_string(v) + " of " + ground + ", which is located elsewhere");
  }
}

/// The crossings of A's edges, for looking up the merged id of (ea, eb) from B's walks.
struct CrossingIndex {
  std::vector<std::int64_t> start;                             // per A edge, into entries
  std::vector<std::pair<std::int32_t, std::int32_t>> entries;  // (eb, merged id), sorted by eb
  std::int32_t find(std::int32_t ea, std::int32_t eb) const {
    const auto first = entries.begin() + start[ea], last = entries.begin() + start[ea + 1];
    const auto it = std::lower_bound(first, last, std::make_pair(eb, INT32_MIN));
    return it != last && it->first == eb ? it->second : -1;
  }
};

/// The merged id of every walk event, and the two edges of every crossing.
struct EventIds {
  std::vector<std::int32_t> a, b;                    ///< per event of A's walks, of B's walks
  std::vector<std::int32_t> crossing_a, crossing_b;  ///< per crossing: its edge of A, of B
};

/// Numbers the crossings in the order of A's edges and their events, gives each vertex event of
/// A's walks the merged id of its vertex of B, and indexes the crossings by (ea, eb) for B's walks.
CrossingIndex number_a_events(const Walks& walks, std::int32_t edges_a, const VertexIds& vertices,
                              std::int64_t K, EventIds& ids) {
  CrossingIndex index;
  ids.crossing_a.resize(K);
  ids.crossing_b.resize(K);
  ids.a.assign(walks.a.events.size(), -1);
  index.start.assign(edges_a + 1, 0);
  index.entries.reserve(K);
  std::int64_t x = 0;
  for (std::int32_t ea = 0; ea < edges_a; ++ea) {
    index.start[ea] = static_cast<std::int64_t>(index.entries.size());
    const std::int64_t s0 = walks.a.event_start[ea];
    for (std::int32_t k = 0; k < walks.a.event_count[ea]; ++k) {
      const WalkEvent& ev = walks.a.events[s0 + k];
      if (ev.kind == WalkEvent::Crossing) {
        const std::int32_t id = static_cast<std::int32_t>(vertices.crossing_base + x);
        ids.crossing_a[x] = ea;
        ids.crossing_b[x] = ev.id;
        ++x;
        ids.a[s0 + k] = id;
        index.entries.emplace_back(ev.id, id);
      } else {
        check_vertex_inside_edge(walks.b, ev.id, ea, "A", "B");
        ids.a[s0 + k] = vertices.of_b[ev.id];
      }
    }
    std::sort(index.entries.begin() + index.start[ea], index.entries.end());
  }
  index.start[edges_a] = static_cast<std::int64_t>(index.entries.size());
  return index;
}

/// Gives each event of B's walks its merged id: a crossing the id A's walks gave it (which they
/// must have met), a vertex of A its own id.
void number_b_events(const Walks& walks, std::int32_t edges_b, const CrossingIndex& index,
                     EventIds& ids) {
  ids.b.assign(walks.b.events.size(), -1);
  for (std::int32_t eb = 0; eb < edges_b; ++eb) {
    const std::int64_t s0 = walks.b.event_start[eb];
    for (std::int32_t k = 0; k < walks.b.event_count[eb]; ++k) {
      const WalkEvent& ev = walks.b.events[s0 + k];
      if (ev.kind == WalkEvent::Crossing) {
        ids.b[s0 + k] = index.find(ev.id, eb);
        if (ids.b[s0 + k] < 0) {
          broken("edge " + std::to_string(eb) + " of B crosses edge " + std::to_string(ev.id) +
                 " of A, but not the other way round");
        }
      } else {
        check_vertex_inside_edge(walks.a, ev.id, eb, "B", "A");
        ids.b[s0 + k] = ev.id;
      }
    }
  }
}

/// Both event numberings, A's first: B's crossings are looked up among A's.
EventIds number_events(const Walks& walks, const MeshAdjacency& adjA, const MeshAdjacency& adjB,
                       const VertexIds& vertices, std::int64_t K) {
  EventIds ids;
  const CrossingIndex index = number_a_events(walks, adjA.edge_count, vertices, K, ids);
  number_b_events(walks, adjB.edge_count, index, ids);
  return ids;
}

/// The pieces that run along an edge of the other mesh. Such a piece is a piece of an A edge and
/// of a B edge at once, so both walk sets must count the same number.
std::int64_t agreed_overlapping_pieces(const Walks& walks) {
  const auto along = [](const EdgeWalks& w) {
    return static_cast<std::int64_t>(std::count_if(
        w.spans.begin(), w.spans.end(), [](const WalkSpan& sp) { return sp.along_edge(); }));
  };
  const std::int64_t overlap_a = along(walks.a), overlap_b = along(walks.b);
  if (overlap_a != overlap_b) {
    broken("the walks disagree about overlapping edges (" + std::to_string(overlap_a) + " vs " +
           std::to_string(overlap_b) + " pieces)");
  }
  return overlap_a;
}

/// Calls emit(fa, fb, from, to) for both directed sides of every piece of every edge: each side
/// has the cell (fa, fb) on its left. A piece of a B edge that runs along an A edge is skipped:
/// it is that A edge's piece too, and was emitted there.
template <class Emit>
void for_each_side(const Walks& walks, const MeshAdjacency& adjA, const MeshAdjacency& adjB,
                   const VertexIds& vertices, const EventIds& ids, Emit&& emit) {
  for (std::int32_t ea = 0; ea < adjA.edge_count; ++ea) {
    const std::int32_t fl = adjA.left_face(ea), fr = adjA.right_face(ea);
    const std::int64_t s0 = walks.a.event_start[ea], p0 = walks.a.span_start[ea];
    const std::int32_t n = walks.a.event_count[ea];
    std::int32_t from = adjA.edges[ea][0];
    for (std::int32_t k = 0; k <= n; ++k) {
      const std::int32_t to = k < n ? ids.a[s0 + k] : adjA.edges[ea][1];
      const WalkSpan& sp = walks.a.spans[p0 + k];
      emit(fl, sp.left, from, to);
      emit(fr, sp.right, to, from);
      from = to;
    }
  }
  for (std::int32_t eb = 0; eb < adjB.edge_count; ++eb) {
    const std::int32_t gl = adjB.left_face(eb), gr = adjB.right_face(eb);
    const std::int64_t s0 = walks.b.event_start[eb], p0 = walks.b.span_start[eb];
    const std::int32_t n = walks.b.event_count[eb];
    std::int32_t from = vertices.of_b[adjB.edges[eb][0]];
    for (std::int32_t k = 0; k <= n; ++k) {
      const std::int32_t to = k < n ? ids.b[s0 + k] : vertices.of_b[adjB.edges[eb][1]];
      const WalkSpan& sp = walks.b.spans[p0 + k];
      if (!sp.along_edge()) {
        emit(sp.left, gl, from, to);
        emit(sp.left, gr, to, from);
      }
      from = to;
    }
  }
}

/// Every cell side, bucketed by the face of A: sides[bucket[fa] .. bucket[fa + 1]].
struct CellSides {
  std::vector<std::int64_t> bucket;
  std::vector<Side> sides;
};

/// The cell sides in two passes over the pieces, counting then filling, so the sides take one
/// allocation of exactly their number.
CellSides cell_sides(const Walks& walks, const MeshAdjacency& adjA, const MeshAdjacency& adjB,
                     const VertexIds& vertices, const EventIds& ids) {
  CellSides cs;
  cs.bucket.assign(static_cast<std::size_t>(adjA.faces) + 1, 0);
  for_each_side(
      walks, adjA, adjB, vertices, ids,
      [&](std::int32_t fa, std::int32_t, std::int32_t, std::int32_t) { ++cs.bucket[fa + 1]; });
  for (std::int32_t f = 0; f < adjA.faces; ++f) cs.bucket[f + 1] += cs.bucket[f];
  cs.sides.resize(cs.bucket[adjA.faces]);
  std::vector<std::int64_t> fill(cs.bucket.begin(), cs.bucket.end() - 1);
  for_each_side(walks, adjA, adjB, vertices, ids,
                [&](std::int32_t fa, std::int32_t fb, std::int32_t from, std::int32_t to) {
                  cs.sides[fill[fa]++] = Side{fb, from, to};
                });
  return cs;
}

/// Sorts each face of A's sides by (fb, from), chains every (fa, fb) group into the cell's
/// counter-clockwise boundary and fans it into the nF faces of M.F. Two passes over the faces of
/// A, each in parallel: count the triangles of each face's cells, then write them at their prefix
/// offsets (the output does not depend on the thread count). Takes the sides by value: they are
/// the largest temporary of the overlay, freed before the attributes are allocated.
void build_cells(CellSides cs, std::int32_t faces_a, std::int64_t nF, MergedMesh& M,
                 OverlayStats& st) {
  std::vector<Side>& sides = cs.sides;
  const std::vector<std::int64_t>& bucket = cs.bucket;
  M.F.resize(nF, 3);
  M.cell_face_a.resize(nF);
  M.cell_face_b.resize(nF);
  std::vector<std::int64_t> offset(static_cast<std::size_t>(faces_a) + 1, 0);
#pragma omp parallel for schedule(dynamic, 4096) if (faces_a >= kParallelOverlay)
  for (std::int32_t fa = 0; fa < faces_a; ++fa) {
    const auto first = sides.begin() + bucket[fa], last = sides.begin() + bucket[fa + 1];
    std::sort(first, last, [](const Side& x, const Side& y) {
      return x.fb != y.fb ? x.fb < y.fb : x.from < y.from;
    });
    std::int64_t groups = 0;
    for (auto g = first; g != last; ++g) groups += g == first || g->fb != (g - 1)->fb;
    offset[fa + 1] = (last - first) - 2 * groups;  // a cell of k sides is k - 2 triangles
  }
  for (std::int32_t fa = 0; fa < faces_a; ++fa) offset[fa + 1] += offset[fa];
  if (offset[faces_a] != nF) {
    broken(std::to_string(offset[faces_a]) + " merged faces for " + std::to_string(M.F.rows()) +
           " expected (a closed genus-0 mesh has 2 V - 4)");
  }
  std::string error;
  std::int64_t cells = 0;
  int max_corners = 0;
#pragma omp parallel reduction(+ : cells) reduction(max : max_corners) if (faces_a >= kParallelOverlay)
  {
    std::vector<std::int32_t> cycle;
    std::vector<char> used;
#pragma omp for schedule(dynamic, 4096)
    for (std::int32_t fa = 0; fa < faces_a; ++fa) {
      const auto first = sides.begin() + bucket[fa], last = sides.begin() + bucket[fa + 1];
      std::int64_t nf = offset[fa];
      for (auto g = first; g != last;) {
        auto g_end = g;
        while (g_end != last && g_end->fb == g->fb) ++g_end;
        const std::int64_t k = g_end - g;
        const char* problem = nullptr;
        if (k < 3 || k > 64) problem = "is not a polygon of 3 to 64 sides";
        cycle.assign(1, g->from);
        used.assign(k, 0);
        used[0] = 1;
        std::int32_t cur = g->to;
        while (!problem && cur != cycle[0]) {
          // Sides are sorted by `from` within the group: binary search the next one.
          const auto it = std::lower_bound(
              g, g_end, cur, [](const Side& s, std::int32_t v) { return s.from < v; });
          if (it == g_end || it->from != cur || used[it - g]) {
            problem = "does not close";
            break;
          }
          used[it - g] = 1;
          cycle.push_back(cur);
          cur = it->to;
        }
        if (!problem && static_cast<std::int64_t>(cycle.size()) != k) {
          problem = "has more than one boundary loop";
        }
        if (problem) {
#pragma omp critical(overlay_cells_error)
          if (error.empty()) {
            error = "the cell of face " + std::to_string(fa) + " of A and face " +
                    std::to_string(g->fb) + " of B " + problem + " (" + std::to_string(k) +
                    " sides)";
          }
          break;
        }
        for (std::int64_t i = 1; i + 1 < k; ++i) {
          M.F.row(nf) << cycle[0], cycle[i], cycle[i + 1];
          M.cell_face_a[nf] = fa;
          M.cell_face_b[nf] = g->fb;
          ++nf;
        }
        ++cells;
        max_corners = std::max(max_corners, static_cast<int>(k));
        g = g_end;
      }
    }
  }
  if (!error.empty()) broken(error);
  st.cells = cells;
  st.max_cell_corners = max_corners;
}

/// Records where merged vertex m lies in A and in B, and its positions on both surfaces.
void store_face_points(MergedMesh& M, std::int64_t m, const Mesh& A, const FacePoint& pa,
                       const Mesh& B, const FacePoint& pb) {
  M.face_a[m] = pa.face;
  M.bary_a.row(m) = pa.bary.transpose();
  M.PA.row(m) = blend(A.F, A.V, pa);
  M.face_b[m] = pb.face;
  M.bary_b.row(m) = pb.bary.transpose();
  M.PB.row(m) = blend(B.F, B.V, pb);
}

/// The sphere point where the A arc u -> w crosses the B arc b0 -> b1: of the two antipodal
/// intersections of their great circles, the one on the A arc (on the side of its midpoint).
/// The only point the overlay constructs; no decision is taken on it.
Eigen::Vector3d crossing_point(const Eigen::Vector3d& u, const Eigen::Vector3d& w,
                               const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
  Eigen::Vector3d p = u.cross(w).cross(b0.cross(b1));
  if (p.dot(u + w) < 0) p = -p;
  p.normalize();
  return p;
}

/// The per-vertex attributes of the nM merged vertices: origin, source ids, sphere point, and
/// face, barycentric coordinates and position in A and in B. Each loop writes only its own rows,
/// so each runs in parallel when large.
void vertex_attributes(const Mesh& A, const WalkMesh& wa, const Mesh& B, const WalkMesh& wb,
                       const Walks& walks, const VertexIds& vertices, const EventIds& ids,
                       std::int64_t nM, MergedMesh& M) {
  const std::int32_t nA = wa.adj.vertices, nB = wb.adj.vertices;
  const std::int64_t K = static_cast<std::int64_t>(ids.crossing_a.size());
  M.PA.resize(nM, 3);
  M.PB.resize(nM, 3);
  M.S.resize(nM, 3);
  M.origin.assign(nM, MergedOrigin::VertexA);
  M.source.setConstant(nM, 4, -1);
  M.face_a.assign(nM, -1);
  M.face_b.assign(nM, -1);
  M.bary_a.resize(nM, 3);
  M.bary_b.resize(nM, 3);
#pragma omp parallel for schedule(static) if (nA >= kParallelOverlay)
  for (std::int32_t a = 0; a < nA; ++a) {
    const Eigen::Vector3d x = wa.S.row(a).transpose();
    const MeshLocation& loc = walks.a.vertex_location[a];
    store_face_points(M, a, A, face_point(wa, {MeshLocation::Vertex, a}, x), B,
                      face_point(wb, loc, x));
    M.S.row(a) = wa.S.row(a);
    M.source(a, 0) = a;
    if (loc.kind == MeshLocation::Vertex) {
      M.origin[a] = MergedOrigin::VertexAB;
      M.source(a, 2) = loc.id;
    }
  }
#pragma omp parallel for schedule(static) if (nB >= kParallelOverlay)
  for (std::int32_t b = 0; b < nB; ++b) {
    const MeshLocation& loc = walks.b.vertex_location[b];
    if (loc.kind == MeshLocation::Vertex) continue;  // the vertex of A it coincides with
    const std::int32_t m = vertices.of_b[b];
    const Eigen::Vector3d x = wb.S.row(b).transpose();
    store_face_points(M, m, A, face_point(wa, loc, x), B,
                      face_point(wb, {MeshLocation::Vertex, b}, x));
    M.S.row(m) = wb.S.row(b);
    M.origin[m] = MergedOrigin::VertexB;
    M.source(m, 2) = b;
  }
#pragma omp parallel for schedule(static) if (K >= kParallelOverlay)
  for (std::int64_t x = 0; x < K; ++x) {
    const std::int32_t ea = ids.crossing_a[x], eb = ids.crossing_b[x];
    const auto [a0, a1] = wa.adj.edges[ea];
    const auto [b0, b1] = wb.adj.edges[eb];
    const Eigen::Vector3d p = crossing_point(wa.S.row(a0).transpose(), wa.S.row(a1).transpose(),
                                             wb.S.row(b0).transpose(), wb.S.row(b1).transpose());
    const std::int64_t m = vertices.crossing_base + x;
    store_face_points(M, m, A, face_point(wa, {MeshLocation::Edge, ea}, p), B,
                      face_point(wb, {MeshLocation::Edge, eb}, p));
    M.S.row(m) = p.transpose();
    M.origin[m] = MergedOrigin::Crossing;
    M.source.row(m) << a0, a1, b0, b1;
  }
}

/// The smallest corner angle under which a merged face counts as a sliver (OverlayStats).
constexpr double kSliverDegrees = 1.0;

/// The merged faces whose chord triangle on the sphere has a corner angle under `degrees`.
std::int64_t count_slivers(const MergedMesh& m, double degrees) {
  const double limit = degrees * std::numbers::pi / 180;
  const Eigen::Index nf = m.F.rows();
  std::int64_t slivers = 0;
#pragma omp parallel for schedule(static) reduction(+ : slivers) if (nf >= kParallelOverlay)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d p[3] = {m.S.row(m.F(f, 0)), m.S.row(m.F(f, 1)), m.S.row(m.F(f, 2))};
    double smallest = std::numbers::pi;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      smallest = std::min(smallest, std::atan2(u.cross(w).norm(), u.dot(w)));
    }
    if (smallest < limit) ++slivers;
  }
  return slivers;
}

}  // namespace

OverlaySize predict_overlay_size(std::int64_t vertices_a, std::int64_t vertices_b) {
  OverlaySize s;
  s.crossings = static_cast<std::int64_t>(
      std::llround(6.6 * std::sqrt(static_cast<double>(vertices_a) * vertices_b)));
  s.vertices = vertices_a + vertices_b + s.crossings;
  s.faces = 2 * s.vertices - 4;
  return s;
}

namespace {

/// The total arc length of the edges of a closed mesh's sphere map: half the sum over the faces'
/// sides (each edge is a side of two faces).
double total_arc_length(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = S.row(F(f, k)), b = S.row(F(f, (k + 1) % 3));
      sum += std::atan2(a.cross(b).norm(), a.dot(b));
    }
  }
  return 0.5 * sum;
}

}  // namespace

OverlaySize predict_overlay_size(const Eigen::MatrixX3i& FA, const Eigen::MatrixX3d& SA,
                                 const Eigen::MatrixX3i& FB, const Eigen::MatrixX3d& SB) {
  OverlaySize s;
  const double crossings = total_arc_length(FA, SA) * total_arc_length(FB, SB) /
                           (2 * std::numbers::pi * std::numbers::pi);
  s.crossings = static_cast<std::int64_t>(std::llround(crossings));
  s.vertices = SA.rows() + SB.rows() + s.crossings;
  s.faces = 2 * s.vertices - 4;
  return s;
}

Overlay overlay_sphere_maps(const Mesh& A, const Eigen::MatrixX3d& SA, const Mesh& B,
                            const Eigen::MatrixX3d& SB, const OverlayOptions& options) {
  check_inputs(A, SA, "A");
  check_inputs(B, SB, "B");
  Overlay result;
  OverlayStats& st = result.stats;
  const std::int32_t nA = static_cast<std::int32_t>(A.V.rows());
  const std::int32_t nB = static_cast<std::int32_t>(B.V.rows());
  // The budget's first check takes the counts' lenient estimate: the maps' own expectation may
  // lie above the exact size, and a merged mesh that fits must not be refused on a guess.
  check_face_budget(predict_overlay_size(nA, nB).faces, options.max_faces, "about");
  st.predicted = predict_overlay_size(A.F, SA, B.F, SB);

  // --- 1. The walks.
  const MeshAdjacency adjA = detail::mesh_adjacency(A.F, nA);
  const MeshAdjacency adjB = detail::mesh_adjacency(B.F, nB);
  const WalkMesh wa{A.F, SA, adjA}, wb{B.F, SB, adjB};
  const Walks walks = walk_both(wa, wb, crossing_limit(options.max_faces), options.progress, st);
  const std::int64_t K = agreed_crossings(walks);

  // --- 2. Merged vertex ids, checking that the two walk sets agree; 3. cells.
  Clock::time_point t0 = Clock::now();
  const VertexIds vertices = number_vertices(walks, nA, nB, st);
  const OverlaySize size = merged_size(vertices.crossing_base, K, options.max_faces);
  check_vertex_event_counts(walks, st);
  const EventIds ids = number_events(walks, adjA, adjB, vertices, K);
  st.overlapping_pieces = agreed_overlapping_pieces(walks);
  CellSides sides = cell_sides(walks, adjA, adjB, vertices, ids);
  report_progress(options.progress, "cells", 0.0);
  build_cells(std::move(sides), adjA.faces, size.faces, result.merged, st);
  st.seconds_cells = seconds_since(t0);

  // --- 4. Attributes.
  t0 = Clock::now();
  vertex_attributes(A, wa, B, wb, walks, vertices, ids, size.vertices, result.merged);
  result.merged.FA = A.F;
  result.merged.FB = B.F;
  st.seconds_attributes = seconds_since(t0);
  st.actual = size;
  st.sliver_faces = count_slivers(result.merged, kSliverDegrees);
  report_progress(options.progress, "cells", 1.0);
  return result;
}

}  // namespace spheremorph
