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

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <type_traits>

#include "core/mesh_adjacency.h"
#include "core/stopwatch.h"
#include "overlay/overlay_walk.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/progress.h"

namespace spheremorph {

static_assert(std::is_same_v<decltype(OverlayOptions::progress), ProgressFn>,
              "the overlay reports through the library's one progress type");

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

/// Below this many items a loop runs on one thread: waking a team costs more than it saves.
constexpr std::int64_t kParallelMin = 32768;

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
Eigen::Vector3d sphere_corner(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S, std::int32_t f,
                              int j) {
  return S.row(F(f, j % 3)).transpose();
}

/// Barycentric coordinates of sphere point x in mesh M at location loc, by central projection.
/// The walk located x exactly, so negative coordinates can only be rounding: they are set to 0
/// and the rest renormalised.
FacePoint face_point(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S, const MeshAdjacency& adj,
                     const MeshLocation& loc, const Eigen::Vector3d& x) {
  FacePoint p{-1, Eigen::Vector3d::Zero()};
  if (loc.kind == MeshLocation::Vertex) {
    const std::int32_t h = adj.vertex_face[loc.id];
    p.face = h / 3;
    p.bary(h % 3) = 1;
  } else if (loc.kind == MeshLocation::Edge) {
    const std::int32_t h = adj.edge_face[loc.id];
    p.face = h / 3;
    const int j = h % 3;
    const double t =
        chord_parameter(x, sphere_corner(F, S, p.face, j), sphere_corner(F, S, p.face, j + 1));
    p.bary(j) = 1 - t;
    p.bary((j + 1) % 3) = t;
  } else {
    p.face = loc.id;
    const Eigen::Vector3d a = sphere_corner(F, S, p.face, 0), b = sphere_corner(F, S, p.face, 1),
                          c = sphere_corner(F, S, p.face, 2);
    Eigen::Vector3d w(x.dot(b.cross(c)), x.dot(c.cross(a)), x.dot(a.cross(b)));
    w = w.cwiseMax(0.0);
    const double sum = w.sum();
    p.bary = sum > 0 ? Eigen::Vector3d(w / sum) : Eigen::Vector3d::Constant(1.0 / 3);
  }
  return p;
}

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

/// Sorts each face of A's sides by (fb, from), chains every (fa, fb) group into the cell's
/// counter-clockwise boundary and fans it into M.F. Two passes over the faces of A, each in
/// parallel: count the triangles of each face's cells, then write them at their prefix offsets
/// (the output does not depend on the thread count).
void build_cells(std::vector<Side>& sides, const std::vector<std::int64_t>& bucket,
                 std::int32_t faces_a, MergedMesh& M, OverlayStats& st) {
  const std::int64_t nF = M.F.rows();
  std::vector<std::int64_t> offset(static_cast<std::size_t>(faces_a) + 1, 0);
#pragma omp parallel for schedule(dynamic, 4096) if (faces_a >= kParallelMin)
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
#pragma omp parallel reduction(+ : cells) reduction(max : max_corners) if (faces_a >= kParallelMin)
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

}  // namespace

const char* merged_origin_name(MergedOrigin origin) {
  switch (origin) {
    case MergedOrigin::VertexA:
      return "vertex_a";
    case MergedOrigin::VertexB:
      return "vertex_b";
    case MergedOrigin::VertexAB:
      return "vertex_ab";
    case MergedOrigin::Crossing:
      return "crossing";
  }
  return "unknown";
}

OverlaySize predict_overlay_size(std::int64_t vertices_a, std::int64_t vertices_b) {
  OverlaySize s;
  s.crossings = static_cast<std::int64_t>(
      std::llround(6.6 * std::sqrt(static_cast<double>(vertices_a) * vertices_b)));
  s.vertices = vertices_a + vertices_b + s.crossings;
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
  st.predicted = predict_overlay_size(nA, nB);
  const std::int64_t budget = options.max_faces;
  auto over_budget = [&](std::int64_t faces, const char* what) {
    throw Error(ErrorCode::TooLarge, std::string("overlay: the merged mesh would have ") + what +
                                         " " + std::to_string(faces) +
                                         " faces, over the budget of " + std::to_string(budget) +
                                         " (--max-faces)");
  };
  if (budget > 0 && st.predicted.faces > budget) over_budget(st.predicted.faces, "about");
  // Faces = 2 V - 4 and V >= nA + nB - (coincident) + K: K > budget / 2 is over it for sure.
  const std::int64_t max_crossings = budget > 0 ? budget / 2 + 1 : 0;

  Clock::time_point t0 = Clock::now();
  const MeshAdjacency adjA = detail::mesh_adjacency(A.F, nA);
  const MeshAdjacency adjB = detail::mesh_adjacency(B.F, nB);
  const WalkMesh wa{A.F, SA, adjA}, wb{B.F, SB, adjB};
  // The two walk sets are independent: one thread each.
  const bool parallel = static_cast<std::int64_t>(nA) + nB >= kParallelMin;
  EdgeWalks walksA, walksB;
  std::exception_ptr walk_error[2];
#pragma omp parallel sections num_threads(2) if (parallel)
  {
#pragma omp section
    {
      try {
        const Clock::time_point t = Clock::now();
        walksA = detail::walk_edges(wa, wb, max_crossings, options.progress, "walk A");
        st.seconds_walk_a = seconds_since(t);
      } catch (...) {
        walk_error[0] = std::current_exception();
      }
    }
#pragma omp section
    {
      try {
        const Clock::time_point t = Clock::now();
        walksB = detail::walk_edges(wb, wa, max_crossings, options.progress, "walk B");
        st.seconds_walk_b = seconds_since(t);
      } catch (...) {
        walk_error[1] = std::current_exception();
      }
    }
  }
  for (const std::exception_ptr& e : walk_error) {
    if (e) std::rethrow_exception(e);
  }
  const std::int64_t K = walksA.crossings;
  if (walksB.crossings != K) {
    broken("the walks of A's edges found " + std::to_string(K) + " crossings, those of B's " +
           std::to_string(walksB.crossings));
  }

  // --- 2. Merged vertex ids.
  t0 = Clock::now();
  std::vector<std::int32_t> mB(nB);
  std::int64_t next = nA;
  for (std::int32_t b = 0; b < nB; ++b) {
    const MeshLocation& loc = walksB.vertex_location[b];
    if (loc.kind == MeshLocation::Vertex) {
      if (!(walksA.vertex_location[loc.id] == MeshLocation{MeshLocation::Vertex, b})) {
        broken("vertex " + std::to_string(b) + " of B is at vertex " + std::to_string(loc.id) +
               " of A, but not the other way round");
      }
      mB[b] = loc.id;
      ++st.coincident_vertices;
    } else {
      st.b_on_a_edges += loc.kind == MeshLocation::Edge;
      mB[b] = static_cast<std::int32_t>(next++);
    }
  }
  for (std::int32_t a = 0; a < nA; ++a) {
    st.a_on_b_edges += walksA.vertex_location[a].kind == MeshLocation::Edge;
  }
  const std::int64_t crossing_base = next;
  const std::int64_t nM = crossing_base + K;
  if (nM > INT32_MAX / 2) broken("more than 2^30 merged vertices");
  const std::int64_t nF = 2 * nM - 4;
  if (budget > 0 && nF > budget) over_budget(nF, "exactly");
  // A vertex inside an edge of the other mesh is an event of that edge's walk, and vice versa.
  if (walksA.ground_vertex_events != st.b_on_a_edges ||
      walksB.ground_vertex_events != st.a_on_b_edges) {
    broken("the walks disagree about vertices lying inside edges");
  }

  CrossingIndex index;
  std::vector<std::int32_t> crossing_a(K), crossing_b(K);   // edges of each crossing
  std::vector<std::int32_t> idA(walksA.events.size(), -1);  // merged id of each A-walk event
  index.start.assign(adjA.edge_count + 1, 0);
  index.entries.reserve(K);
  {
    std::int64_t x = 0;
    for (std::int32_t ea = 0; ea < adjA.edge_count; ++ea) {
      index.start[ea] = static_cast<std::int64_t>(index.entries.size());
      const std::int64_t s0 = walksA.event_start[ea];
      for (std::int32_t k = 0; k < walksA.event_count[ea]; ++k) {
        const WalkEvent& ev = walksA.events[s0 + k];
        if (ev.kind == WalkEvent::Crossing) {
          const std::int32_t id = static_cast<std::int32_t>(crossing_base + x);
          crossing_a[x] = ea;
          crossing_b[x] = ev.id;
          ++x;
          idA[s0 + k] = id;
          index.entries.emplace_back(ev.id, id);
        } else {
          if (!(walksB.vertex_location[ev.id] == MeshLocation{MeshLocation::Edge, ea})) {
            broken("edge " + std::to_string(ea) + " of A passes through vertex " +
                   std::to_string(ev.id) + " of B, which is located elsewhere");
          }
          idA[s0 + k] = mB[ev.id];
        }
      }
      std::sort(index.entries.begin() + index.start[ea], index.entries.end());
    }
    index.start[adjA.edge_count] = static_cast<std::int64_t>(index.entries.size());
  }
  std::vector<std::int32_t> idB(walksB.events.size(), -1);
  for (std::int32_t eb = 0; eb < adjB.edge_count; ++eb) {
    const std::int64_t s0 = walksB.event_start[eb];
    for (std::int32_t k = 0; k < walksB.event_count[eb]; ++k) {
      const WalkEvent& ev = walksB.events[s0 + k];
      if (ev.kind == WalkEvent::Crossing) {
        idB[s0 + k] = index.find(ev.id, eb);
        if (idB[s0 + k] < 0) {
          broken("edge " + std::to_string(eb) + " of B crosses edge " + std::to_string(ev.id) +
                 " of A, but not the other way round");
        }
      } else {
        if (!(walksA.vertex_location[ev.id] == MeshLocation{MeshLocation::Edge, eb})) {
          broken("edge " + std::to_string(eb) + " of B passes through vertex " +
                 std::to_string(ev.id) + " of A, which is located elsewhere");
        }
        idB[s0 + k] = ev.id;
      }
    }
  }

  // --- 3. Cell sides, bucketed by the face of A (two passes: count, then fill).
  std::vector<std::int64_t> bucket(static_cast<std::size_t>(adjA.faces) + 1, 0);
  std::vector<Side> sides;
  std::int64_t overlap_a = 0, overlap_b = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int64_t> fill;
    if (pass == 1) {
      for (std::int32_t f = 0; f < adjA.faces; ++f) bucket[f + 1] += bucket[f];
      sides.resize(bucket[adjA.faces]);
      fill.assign(bucket.begin(), bucket.end() - 1);
    }
    auto emit = [&](std::int32_t fa, std::int32_t fb, std::int32_t from, std::int32_t to) {
      if (pass == 0) {
        ++bucket[fa + 1];
      } else {
        sides[fill[fa]++] = Side{fb, from, to};
      }
    };
    for (std::int32_t ea = 0; ea < adjA.edge_count; ++ea) {
      const std::int32_t fl = adjA.left_face(ea), fr = adjA.right_face(ea);
      const std::int64_t s0 = walksA.event_start[ea], p0 = walksA.span_start[ea];
      const std::int32_t n = walksA.event_count[ea];
      std::int32_t from = adjA.edges[ea][0];
      for (std::int32_t k = 0; k <= n; ++k) {
        const std::int32_t to = k < n ? idA[s0 + k] : adjA.edges[ea][1];
        const WalkSpan& sp = walksA.spans[p0 + k];
        if (pass == 0) overlap_a += sp.along_edge();
        emit(fl, sp.left, from, to);
        emit(fr, sp.right, to, from);
        from = to;
      }
    }
    for (std::int32_t eb = 0; eb < adjB.edge_count; ++eb) {
      const std::int32_t gl = adjB.left_face(eb), gr = adjB.right_face(eb);
      const std::int64_t s0 = walksB.event_start[eb], p0 = walksB.span_start[eb];
      const std::int32_t n = walksB.event_count[eb];
      std::int32_t from = mB[adjB.edges[eb][0]];
      for (std::int32_t k = 0; k <= n; ++k) {
        const std::int32_t to = k < n ? idB[s0 + k] : mB[adjB.edges[eb][1]];
        const WalkSpan& sp = walksB.spans[p0 + k];
        if (sp.along_edge()) {
          overlap_b += pass == 0;  // the same piece as one of A's, emitted there
        } else {
          emit(sp.left, gl, from, to);
          emit(sp.left, gr, to, from);
        }
        from = to;
      }
    }
  }
  if (overlap_a != overlap_b) {
    broken("the walks disagree about overlapping edges (" + std::to_string(overlap_a) + " vs " +
           std::to_string(overlap_b) + " pieces)");
  }
  st.overlapping_pieces = overlap_a;
  report_progress(options.progress, "cells", 0.0);

  // Chain each (fa, fb) group into its boundary cycle and fan it.
  MergedMesh& M = result.merged;
  M.F.resize(nF, 3);
  M.cell_face_a.resize(nF);
  M.cell_face_b.resize(nF);
  build_cells(sides, bucket, adjA.faces, M, st);
  std::vector<Side>().swap(sides);
  st.seconds_cells = seconds_since(t0);

  // --- 4. Attributes.
  t0 = Clock::now();
  M.PA.resize(nM, 3);
  M.PB.resize(nM, 3);
  M.S.resize(nM, 3);
  M.origin.assign(nM, MergedOrigin::VertexA);
  M.source.setConstant(nM, 4, -1);
  M.face_a.assign(nM, -1);
  M.face_b.assign(nM, -1);
  M.bary_a.resize(nM, 3);
  M.bary_b.resize(nM, 3);
  auto store = [&](std::int64_t m, const FacePoint& pa, const FacePoint& pb) {
    M.face_a[m] = pa.face;
    M.bary_a.row(m) = pa.bary.transpose();
    M.PA.row(m) = blend(A.F, A.V, pa);
    M.face_b[m] = pb.face;
    M.bary_b.row(m) = pb.bary.transpose();
    M.PB.row(m) = blend(B.F, B.V, pb);
  };
#pragma omp parallel for schedule(static) if (nA >= kParallelMin)
  for (std::int32_t a = 0; a < nA; ++a) {
    const Eigen::Vector3d x = SA.row(a).transpose();
    const FacePoint pa = face_point(A.F, SA, adjA, {MeshLocation::Vertex, a}, x);
    const MeshLocation& loc = walksA.vertex_location[a];
    store(a, pa, face_point(B.F, SB, adjB, loc, x));
    M.S.row(a) = SA.row(a);
    M.source(a, 0) = a;
    if (loc.kind == MeshLocation::Vertex) {
      M.origin[a] = MergedOrigin::VertexAB;
      M.source(a, 2) = loc.id;
    }
  }
#pragma omp parallel for schedule(static) if (nB >= kParallelMin)
  for (std::int32_t b = 0; b < nB; ++b) {
    const MeshLocation& loc = walksB.vertex_location[b];
    if (loc.kind == MeshLocation::Vertex) continue;  // the vertex of A it coincides with
    const std::int32_t m = mB[b];
    const Eigen::Vector3d x = SB.row(b).transpose();
    store(m, face_point(A.F, SA, adjA, loc, x),
          face_point(B.F, SB, adjB, {MeshLocation::Vertex, b}, x));
    M.S.row(m) = SB.row(b);
    M.origin[m] = MergedOrigin::VertexB;
    M.source(m, 2) = b;
  }
#pragma omp parallel for schedule(static) if (K >= kParallelMin)
  for (std::int64_t x = 0; x < K; ++x) {
    const std::int32_t ea = crossing_a[x], eb = crossing_b[x];
    const auto [a0, a1] = adjA.edges[ea];
    const auto [b0, b1] = adjB.edges[eb];
    const Eigen::Vector3d u = SA.row(a0).transpose(), w = SA.row(a1).transpose();
    Eigen::Vector3d p =
        u.cross(w).cross(Eigen::Vector3d(SB.row(b0).transpose()).cross(SB.row(b1).transpose()));
    if (p.dot(u + w) < 0) p = -p;
    p.normalize();
    const std::int64_t m = crossing_base + x;
    store(m, face_point(A.F, SA, adjA, {MeshLocation::Edge, ea}, p),
          face_point(B.F, SB, adjB, {MeshLocation::Edge, eb}, p));
    M.S.row(m) = p.transpose();
    M.origin[m] = MergedOrigin::Crossing;
    M.source.row(m) << a0, a1, b0, b1;
  }
  st.seconds_attributes = seconds_since(t0);
  st.actual = OverlaySize{K, nM, nF};
  report_progress(options.progress, "cells", 1.0);
  return result;
}

}  // namespace spheremorph
