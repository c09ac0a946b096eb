// weld_guard.cpp: the lossless weld of exactly equal positions, applied only where it keeps the
// mesh manifold (see weld_guard.h).
//
// Each round welds the positions as they stand (all of them at first) in a trial copy of the
// faces, drops the faces that would repeat an index (as apply_fixes does next), and looks at the
// vertices the weld made: a merged vertex with more than one fan of faces (pinched) or on an edge
// with more than two faces is a merge that broke the mesh. Such a position is demoted: welded
// into one vertex per fan of the trial (the sheets that meet there: a seam that continues a sheet
// is still closed, two sheets that only touch stay two), and when even that is not manifold, left
// apart. A position with a vertex that is non-manifold before any weld is not the weld's doing
// and is welded as it always was. Two trials and one baseline on real meshes; nothing at all for
// a mesh without equal positions.
#include "prepare/weld_guard.h"

#include <algorithm>

#include "core/numeric.h"
#include "prepare/repeats.h"
#include "prepare/soup_edit.h"
#include "prepare/soup_topology.h"
#include "prepare/weld.h"

namespace spheremorph::detail {

namespace {

enum : std::uint8_t { kPinched = 1, kOnBadEdge = 2 };

// The faces of `s` with index v replaced by rep[v], after the fix for repeated indices; per
// corner, the vertex of `s` it came from.
struct Trial {
  PolygonSoup soup;
  std::vector<std::int32_t> from;
};

Trial trial_weld(const PolygonSoup& s, const std::vector<std::int32_t>& rep) {
  Trial t;
  t.soup.positions.resize(s.positions.size());  // only the count matters to the topology
  t.soup.offsets = s.offsets;
  t.soup.face_original = s.face_original;
  t.from = s.indices;
  t.soup.indices.resize(s.indices.size());
  for (std::size_t c = 0; c < s.indices.size(); ++c) t.soup.indices[c] = rep[s.indices[c]];
  fix_repeats(t.soup, &t.from);
  return t;
}

// Per vertex of the trial: kPinched and kOnBadEdge flags; and per corner its fan.
struct Manifoldness {
  std::vector<std::uint8_t> bad;
  std::vector<Id> fan;
};

Manifoldness manifoldness(const PolygonSoup& s) {
  Manifoldness m;
  const SoupEdges edges = build_edges(s);
  m.bad.assign(s.positions.size(), 0);
  for (Id e = 0; e < edges.edge_count(); ++e) {
    if (edges.edge_size(e) <= 2) continue;
    m.bad[edges.edge_keys[e] >> 32] |= kOnBadEdge;
    m.bad[edges.edge_keys[e] & 0xFFFFFFFFu] |= kOnBadEdge;
  }
  m.fan = corner_fans(s, edges);
  std::vector<std::uint8_t> seen(s.positions.size(), 0);
  for (Id c = 0; c < static_cast<Id>(s.indices.size()); ++c) {
    if (m.fan[c] != c) continue;
    const std::int32_t v = s.indices[c];
    if (seen[v]) m.bad[v] |= kPinched;
    seen[v] = 1;
  }
  return m;
}

enum class State : std::uint8_t { Welded, PerSheet, Apart };

}  // namespace

GuardedWeld weld_exact(PolygonSoup& s) {
  GuardedWeld out;
  const std::vector<std::int32_t> root = exact_classes(s);
  const auto nv = static_cast<std::int32_t>(s.positions.size());
  // Positions shared by more than one vertex: group g, its smallest vertex roots[g].
  std::vector<std::int32_t> group(static_cast<std::size_t>(nv), -1);
  std::vector<std::int32_t> roots;
  std::int64_t plain = 0;  // vertices a weld of every position merges away
  for (std::int32_t v = 0; v < nv; ++v) {
    if (root[v] == v) continue;
    ++plain;
    if (group[root[v]] < 0) {
      group[root[v]] = static_cast<std::int32_t>(roots.size());
      roots.push_back(root[v]);
    }
    group[v] = group[root[v]];
  }
  if (roots.empty()) return out;
  const std::size_t ng = roots.size();

  std::vector<std::uint8_t> excused(ng, 0);  // a vertex of it is non-manifold before any weld
  std::vector<std::int32_t> rep(static_cast<std::size_t>(nv));
  for (std::int32_t v = 0; v < nv; ++v) rep[v] = v;
  {
    const Manifoldness m = manifoldness(trial_weld(s, rep).soup);
    for (std::int32_t v = 0; v < nv; ++v) {
      if (group[v] >= 0 && m.bad[v]) excused[group[v]] = 1;
    }
  }
  std::vector<State> state(ng, State::Welded);
  std::vector<std::uint8_t> why(ng, 0);
  rep = root;
  std::vector<std::uint8_t> demote(ng);
  for (;;) {
    const Trial t = trial_weld(s, rep);
    const Manifoldness m = manifoldness(t.soup);
    std::fill(demote.begin(), demote.end(), 0);
    bool any = false;
    for (std::int32_t w = 0; w < nv; ++w) {
      const std::int32_t g = group[w];
      if (!m.bad[w] || g < 0 || excused[g] || state[g] == State::Apart) continue;
      demote[g] = 1;
      why[g] |= m.bad[w];
      any = true;
    }
    if (!any) break;
    // One vertex per fan for the positions welded whole until now: members whose corners share a
    // fan of the trial are one sheet.
    DisjointSets<std::int32_t> sheets(nv);
    std::vector<std::int32_t> fan_member(t.soup.indices.size(), -1);
    for (std::size_t c = 0; c < t.soup.indices.size(); ++c) {
      const std::int32_t g = group[t.soup.indices[c]];
      if (g < 0 || !demote[g] || state[g] != State::Welded) continue;
      std::int32_t& first = fan_member[m.fan[c]];
      if (first < 0) {
        first = t.from[c];
      } else {
        sheets.unite(first, t.from[c]);
      }
    }
    for (std::int32_t v = 0; v < nv; ++v) {
      const std::int32_t g = group[v];
      if (g < 0 || !demote[g]) continue;
      rep[v] = state[g] == State::Welded ? sheets.find(v) : v;
    }
    for (std::size_t g = 0; g < ng; ++g) {
      if (!demote[g]) continue;
      state[g] = state[g] == State::Welded ? State::PerSheet : State::Apart;
    }
  }

  for (std::int32_t v = 0; v < nv; ++v) {
    out.merged += rep[v] != v;
    // A position split into sheets of one vertex each is kept apart, whatever the round said.
    if (group[v] >= 0 && state[group[v]] == State::PerSheet && rep[v] != v) {
      state[group[v]] = State::Welded;  // marked for the moment: some of it merged
    }
  }
  for (std::size_t g = 0; g < ng; ++g) {
    if (state[g] == State::PerSheet) state[g] = State::Apart;
  }
  // Positions welded whole since the start, and those partly welded, are told apart by `why`.
  for (std::size_t g = 0; g < ng; ++g) {
    if (state[g] == State::Welded && why[g]) state[g] = State::PerSheet;
  }
  out.left = plain - out.merged;
  std::vector<std::string> members(ng);  // for the first few positions not welded whole
  for (std::size_t g = 0; g < ng; ++g) {
    if (state[g] == State::Welded) continue;
    ++(state[g] == State::Apart ? out.kept_apart : out.per_sheet);
    out.pinch += (why[g] & kPinched) != 0;
    out.edge += (why[g] & kOnBadEdge) != 0;
  }
  constexpr std::size_t kExamples = 3;
  constexpr int kMembers = 6;
  std::vector<int> listed(ng, 0);
  std::vector<std::size_t> order;  // groups not welded whole, by their smallest vertex
  for (std::size_t g = 0; g < ng && order.size() < kExamples; ++g) {
    if (state[g] != State::Welded) order.push_back(g);
  }
  for (std::int32_t v = 0; v < nv; ++v) {
    const std::int32_t g = group[v];
    if (g < 0 || state[g] == State::Welded || listed[g] > kMembers) continue;
    if (std::find(order.begin(), order.end(), static_cast<std::size_t>(g)) == order.end()) continue;
    std::string& text = members[g];
    if (listed[g]++ == kMembers) {
      text += ", ...";
      continue;
    }
    text += (text.empty() ? "vertices " : ", ") + std::to_string(s.original_vertex(v)) +
            source_suffix(s, true, v);
  }
  for (const std::size_t g : order) {
    out.examples.push_back(
        members[g] + (state[g] == State::Apart ? " (kept apart)" : " (one vertex per sheet)"));
  }
  if (out.merged) renumber_vertices(s, rep);
  return out;
}

}  // namespace spheremorph::detail
