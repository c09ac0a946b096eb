// overlay_walk.cpp: the exact edge walk of the overlay (detail/overlay_walk.h).
//
// Conventions. Points are sphere vectors; orient(a, b, c) = orient_sphere(a, b, c) > 0 when c lies
// to the left of the arc a -> b seen from outside. C is the great circle of the walked arc r -> s;
// side(x) = orient(r, s, x). Ground faces are exactly positive, with every angle below 180°, so
// "x is inside the wedge at v between v -> a and v -> b" is orient(v, a, x) > 0 > orient(v, b, x).
// Arcs are shorter than 180° (a certified map keeps edges below 120°): a minor arc meets a great
// circle at most once unless it lies on it, which is what every step below relies on.
//
// The walk is a loop over four states:
//   at a ground vertex v        (r is v, or the arc passes through v),
//   inside a face entered across one of its edges at an interior point,
//   at the start r inside a face, at the start r inside an edge.
// Each state decides, with at most a few predicates, whether s lies in the current face (or on its
// boundary) or where the arc leaves it: across an edge (a crossing event), through a vertex (a
// ground-vertex event), or along an edge.
#include "overlay/overlay_walk.h"

#include <algorithm>
#include <deque>
#include <string>

#include "core/points.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {
namespace {

using P3 = Point3;

int orient(const P3& a, const P3& b, const P3& c) { return orient_sphere(a, b, c); }

[[noreturn]] void contradiction(const std::string& what, std::int32_t r, std::int32_t s) {
  throw Error(ErrorCode::Internal, "overlay walk of edge (" + std::to_string(r) + ", " +
                                       std::to_string(s) + "): " + what +
                                       " (are both sphere maps certified bijective?)");
}

/// Where x lies in face f of `ground`, given o[j] = orient(corner j, corner j + 1, x) for its
/// three edges, none negative: inside f, at the corner between the two edges whose circles pass
/// through x, or inside the one edge that does. The walk's end and the scan that starts each walk
/// set must classify a point the same way, so both ask here.
MeshLocation location_in_face(const WalkMesh& ground, std::int32_t f, const int o[3]) {
  if (o[0] != 0 && o[1] != 0 && o[2] != 0) return {MeshLocation::Face, f};
  for (int j = 0; j < 3; ++j) {
    if (o[j] == 0 && o[(j + 1) % 3] == 0) return {MeshLocation::Vertex, ground.F(f, (j + 1) % 3)};
  }
  for (int j = 0; j < 3; ++j) {
    if (o[j] == 0) return {MeshLocation::Edge, ground.adj.edge_of[3 * f + j]};
  }
  return {MeshLocation::Face, f};  // unreachable: some o[j] is 0
}

/// One arc r -> s through the ground mesh.
class ArcWalk {
 public:
  ArcWalk(const WalkMesh& ground, std::vector<WalkEvent>& events, std::vector<WalkSpan>& spans)
      : g_(ground), events_(events), spans_(spans) {}

  /// Appends the events and all spans (events + 1) of the arc; returns s's location.
  MeshLocation walk(const P3& r, const P3& s, MeshLocation start, std::int32_t rid,
                    std::int32_t sid) {
    r_ = r;
    s_ = s;
    rid_ = rid;
    sid_ = sid;
    steps_ = 0;
    // The states hand over to each other through `Step` rather than by calling each other, so an
    // arc through many vertices needs no deep recursion.
    Step next = start.kind == MeshLocation::Vertex ? at_vertex(start.id)
                : start.kind == MeshLocation::Edge ? on_edge(start.id)
                                                   : in_face(start.id);
    for (;;) {
      switch (next.kind) {
        case Step::Done:
          return next.end;
        case Step::AtVertex:
          next = at_vertex(next.id);
          break;
        case Step::Entered:
          next = entered(next.id, next.local_edge);
          break;
      }
    }
  }

 private:
  /// What a state decided: the walk ended at `end`, or goes on at vertex `id`, or inside face
  /// `id` entered across its local edge `local_edge`.
  struct Step {
    enum Kind : std::int8_t { Done, AtVertex, Entered } kind;
    MeshLocation end{};
    std::int32_t id = -1;
    int local_edge = -1;
  };
  static Step done(MeshLocation end) { return {Step::Done, end}; }
  static Step go_vertex(std::int32_t v) { return {Step::AtVertex, {}, v}; }
  static Step go_enter(std::int32_t f, int k) { return {Step::Entered, {}, f, k}; }

  std::int32_t corner(std::int32_t f, int j) const { return g_.F(f, j % 3); }
  P3 pt(std::int32_t v) const { return point_of(g_.S, v); }
  std::int32_t edge(std::int32_t f, int j) const { return g_.adj.edge_of[3 * f + j % 3]; }
  void span(std::int32_t left, std::int32_t right) { spans_.push_back({left, right}); }
  void event(WalkEvent::Kind kind, std::int32_t id) { events_.push_back({kind, id}); }
  /// The arc leaves face f across the interior of its local edge j: a crossing, and the walk goes
  /// on in the face beyond, entered across that edge.
  Step cross(std::int32_t f, int j) {
    event(WalkEvent::Crossing, edge(f, j));
    const std::int32_t h = 3 * f + j % 3;
    return go_enter(g_.adj.neighbour[h], g_.adj.neighbour_at[h]);
  }
  /// The arc runs along ground edge e up to its end `to`: it ends at `to`, or inside e when
  /// `ends_short()` (asked only when s is not `to`), or passes through `to`, an event, and goes
  /// on from there.
  template <class EndsShort>
  Step along_edge_to(std::int32_t to, const P3& pto, std::int32_t e, EndsShort ends_short) {
    if (same_ray(s_, pto)) return done({MeshLocation::Vertex, to});
    if (ends_short()) return done({MeshLocation::Edge, e});
    event(WalkEvent::GroundVertex, to);
    return go_vertex(to);
  }
  void step() {
    // A bijective ground map is crossed in at most #F + #V steps by one arc.
    if (++steps_ > static_cast<std::int64_t>(g_.adj.faces) + g_.adj.vertices + 8) {
      contradiction("it does not end", rid_, sid_);
    }
  }

  /// At ground vertex v (r itself, or a vertex inside the arc whose event is already recorded).
  Step at_vertex(std::int32_t v) {
    step();
    const P3 pv = pt(v);
    const std::int32_t first = g_.adj.vertex_face[v];
    std::int32_t h = first;  // 3 f + i with v at corner i of f
    std::int64_t guard = 0;
    for (;;) {
      const std::int32_t f = h / 3;
      const int i = h % 3;
      const std::int32_t a = corner(f, i + 1), b = corner(f, i + 2);
      const P3 pa = pt(a), pb = pt(b);
      const int oa = orient(pv, pa, s_);
      if (oa == 0 && orient(pv, s_, pb) > 0) {
        // The arc runs along the edge v -> a (local edge i of f; f on its left).
        span(f, g_.adj.neighbour[3 * f + i]);
        return along_edge_to(a, pa, edge(f, i), [&] { return orient(s_, pa, pb) > 0; });
      }
      if (oa > 0 && orient(pv, pb, s_) < 0) {
        // Into the interior of f; it leaves f across the opposite edge a -> b, or ends in f.
        span(f, f);
        const int o = orient(pa, pb, s_);
        if (o > 0) return done({MeshLocation::Face, f});
        if (o == 0) return done({MeshLocation::Edge, edge(f, i + 1)});
        return cross(f, i + 1);
      }
      // The next face counter-clockwise around v shares the edge v -> b (local edge i + 2).
      const std::int32_t hn = 3 * f + (i + 2) % 3;
      const std::int32_t g = g_.adj.neighbour[hn];
      const int at = g_.adj.neighbour_at[hn];  // in g the edge runs v -> b: v is corner `at`
      h = 3 * g + at;
      if (h == first || ++guard > g_.adj.faces) {
        contradiction("no face around ground vertex " + std::to_string(v) + " holds its direction",
                      rid_, sid_);
      }
    }
  }

  /// Inside face f, entered across its local edge k at an interior point of that edge; corner k
  /// (u) lies left of C and corner k + 1 (w) right of it.
  Step entered(std::int32_t f, int k) {
    for (;;) {
      step();
      const std::int32_t w = corner(f, k + 1), c = corner(f, k + 2);
      const P3 pc = pt(c);
      const int oc = orient(r_, s_, pc);
      span(f, f);
      int exit;  // local edge the arc leaves across
      if (oc > 0) {
        exit = (k + 1) % 3;  // w (right) -> c (left)
      } else if (oc < 0) {
        exit = (k + 2) % 3;  // c (right) -> u (left)
      } else {
        // The arc heads for the corner c.
        if (same_ray(s_, pc)) return done({MeshLocation::Vertex, c});
        if (orient(pt(w), pc, s_) > 0) return done({MeshLocation::Face, f});
        event(WalkEvent::GroundVertex, c);
        return go_vertex(c);
      }
      const int o = orient(pt(corner(f, exit)), pt(corner(f, exit + 1)), s_);
      if (o > 0) return done({MeshLocation::Face, f});
      if (o == 0) return done({MeshLocation::Edge, edge(f, exit)});
      event(WalkEvent::Crossing, edge(f, exit));
      const std::int32_t h = 3 * f + exit;
      k = g_.adj.neighbour_at[h];
      f = g_.adj.neighbour[h];
    }
  }

  /// r strictly inside face f.
  Step in_face(std::int32_t f) {
    step();
    P3 p[3];
    int o[3], negative = 0;
    for (int j = 0; j < 3; ++j) p[j] = pt(corner(f, j));
    for (int j = 0; j < 3; ++j) {
      o[j] = orient(p[j], p[(j + 1) % 3], s_);
      negative += o[j] < 0;
    }
    if (negative == 0) {  // s is in f too (or on its boundary)
      span(f, f);
      return done(location_in_face(g_, f, o));
    }
    int side[3];
    for (int j = 0; j < 3; ++j) side[j] = orient(r_, s_, p[j]);
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      if (side[j] < 0 && side[j1] > 0) {
        span(f, f);
        return cross(f, j);
      }
      if (side[j] == 0 && side[j1] > 0 && side[j2] < 0) {
        span(f, f);
        event(WalkEvent::GroundVertex, corner(f, j));
        return go_vertex(corner(f, j));
      }
    }
    contradiction("no way out of ground face " + std::to_string(f), rid_, sid_);
  }

  /// r strictly inside ground edge e.
  Step on_edge(std::int32_t e) {
    step();
    const std::int32_t h = g_.adj.edge_face[e];
    const std::int32_t f = h / 3;
    const int j = h % 3;
    const std::int32_t u = corner(f, j), w = corner(f, j + 1), c = corner(f, j + 2);
    const std::int32_t g = g_.adj.neighbour[h];
    const P3 pu = pt(u), pw = pt(w), pc = pt(c);
    if (orient(r_, s_, pu) == 0) {
      // C is the edge's great circle: the arc runs along the edge, towards w or towards u.
      if (orient(r_, s_, pc) > 0) {
        span(f, g);
        return along_edge_to(w, pw, e, [&] { return orient(s_, pw, pc) > 0; });
      }
      span(g, f);
      return along_edge_to(u, pu, e, [&] { return orient(pu, s_, pc) > 0; });
    }
    const int o = orient(pu, pw, s_);
    if (o > 0) return go_enter(f, j);
    if (o < 0) return go_enter(g, g_.adj.neighbour_at[h]);
    contradiction("its end lies on the great circle of ground edge " + std::to_string(e), rid_,
                  sid_);
  }

  const WalkMesh& g_;
  std::vector<WalkEvent>& events_;
  std::vector<WalkSpan>& spans_;
  P3 r_{}, s_{};
  std::int32_t rid_ = -1, sid_ = -1;
  std::int64_t steps_ = 0;
};

}  // namespace

MeshLocation locate_by_scan(const WalkMesh& ground, const Eigen::Vector3d& x) {
  const P3 px = point_of(x);
  for (std::int32_t f = 0; f < ground.adj.faces; ++f) {
    int o[3];
    bool inside = true;
    for (int j = 0; j < 3 && inside; ++j) {
      o[j] = orient(point_of(ground.S, ground.F(f, j)),
                    point_of(ground.S, ground.F(f, (j + 1) % 3)), px);
      inside = o[j] >= 0;
    }
    if (inside) return location_in_face(ground, f, o);
  }
  throw Error(ErrorCode::Internal,
              "overlay: a point lies in no face of the other sphere map (is it certified?)");
}

EdgeWalks walk_edges(const WalkMesh& walker, const WalkMesh& ground, std::int64_t max_crossings,
                     const ProgressFn& progress, const std::string& stage) {
  const std::int32_t nv = walker.adj.vertices, ne = walker.adj.edge_count;
  EdgeWalks out;
  out.event_start.assign(ne, -1);
  out.event_count.assign(ne, 0);
  out.span_start.assign(ne, -1);
  out.vertex_location.assign(nv, MeshLocation{MeshLocation::Face, -1});
  out.events.reserve(static_cast<std::size_t>(ne) * 3);
  out.spans.reserve(static_cast<std::size_t>(ne) * 4);
  std::vector<char> located(nv, 0);
  std::vector<WalkEvent> events;
  std::vector<WalkSpan> spans;
  ArcWalk arc(ground, events, spans);

  // Breadth-first over walker vertices; each edge is walked once, from its first reached end.
  std::vector<std::int32_t> queue;
  queue.reserve(nv);
  out.vertex_location[0] = locate_by_scan(ground, walker.S.row(0).transpose());
  located[0] = 1;
  queue.push_back(0);
  std::int64_t walked = 0;
  report_progress(progress, stage, 0.0);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int32_t u = queue[head];
    const P3 pu = point_of(walker.S, u);
    // The edges at u: around u face by face (counter-clockwise), the edge to the next corner.
    const std::int32_t first = walker.adj.vertex_face[u];
    std::int32_t h = first;
    do {
      const std::int32_t f = h / 3;
      const int i = h % 3;
      const std::int32_t e = walker.adj.edge_of[h];
      if (out.event_start[e] < 0) {
        const std::int32_t w = walker.F(f, (i + 1) % 3);
        events.clear();
        spans.clear();
        const MeshLocation end = arc.walk(pu, point_of(walker.S, w), out.vertex_location[u], u, w);
        if (spans.size() != events.size() + 1) {
          contradiction("spans and events disagree", u, w);
        }
        if (located[w]) {
          if (!(out.vertex_location[w] == end)) {
            contradiction("two walks disagree about where vertex " + std::to_string(w) + " lies", u,
                          w);
          }
        } else {
          out.vertex_location[w] = end;
          located[w] = 1;
          queue.push_back(w);
        }
        // Store in the canonical direction of e (reversed when walked w <- u the other way).
        const bool reversed = walker.adj.edges[e][0] != u;
        out.event_start[e] = static_cast<std::int64_t>(out.events.size());
        out.event_count[e] = static_cast<std::int32_t>(events.size());
        out.span_start[e] = static_cast<std::int64_t>(out.spans.size());
        if (reversed) {
          std::reverse(events.begin(), events.end());
          std::reverse(spans.begin(), spans.end());
          for (WalkSpan& sp : spans) std::swap(sp.left, sp.right);
        }
        for (const WalkEvent& ev : events) {
          (ev.kind == WalkEvent::Crossing ? out.crossings : out.ground_vertex_events) += 1;
        }
        out.events.insert(out.events.end(), events.begin(), events.end());
        out.spans.insert(out.spans.end(), spans.begin(), spans.end());
        if (max_crossings > 0 && out.crossings > max_crossings) {
          throw Error(ErrorCode::TooLarge, "overlay: more than " + std::to_string(max_crossings) +
                                               " edge crossings (over the merged-face budget)");
        }
        if (progress && (++walked & 0xFFFF) == 0) {
          progress(stage, static_cast<double>(walked) / ne, "");
        }
      }
      // Next face counter-clockwise around u: across local edge i + 2 (from the corner before u).
      const std::int32_t hn = 3 * f + (i + 2) % 3;
      h = 3 * walker.adj.neighbour[hn] + walker.adj.neighbour_at[hn];
    } while (h != first);
  }
  if (static_cast<std::int32_t>(queue.size()) != nv) {
    throw Error(ErrorCode::Internal, "overlay: the walker mesh is not connected");
  }
  report_progress(progress, stage, 1.0);
  return out;
}

}  // namespace spheremorph::detail
