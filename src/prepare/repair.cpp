// repair.cpp: prepare() — the opt-in repairs and the lossless fixes, in order, each reported.
//
// The work happens on a copy of the soup whose vertex_original / face_original are explicit, so
// every step can drop, merge, split or replace elements and the result still names the file's
// own ids (and, through vertex_source / face_source, its lines or byte offsets). Each step is a
// pass over flat arrays (sorting, union-find, breadth-first search with an explicit queue): no
// recursion, no per-face allocation.
#include "spheremorph/prepare/repair.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/numeric.h"
#include "prepare/degenerate_polygons.h"
#include "prepare/duplicate_faces.h"
#include "prepare/fill_holes.h"
#include "prepare/hints.h"
#include "prepare/prepare.h"
#include "prepare/repeats.h"
#include "prepare/soup_edit.h"
#include "prepare/soup_topology.h"
#include "prepare/triangulate.h"
#include "prepare/weld.h"
#include "prepare/weld_guard.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/core/scale_frame.h"

namespace spheremorph {

namespace {

using detail::build_edges;
using detail::count_of;
using detail::FaceCompaction;
using detail::finite;
using detail::fix_repeats;
using detail::Id;
using detail::kBadPolygonHint;
using detail::referenced;
using detail::renumber_vertices;
using detail::RepeatCounts;
using detail::shortest;
using detail::SoupEdges;
using Point = std::array<double, 3>;

// "face 12 (line 20)": an element of the working soup by its original id and source.
std::string face_name(const PolygonSoup& s, std::int64_t f) {
  return "face " + std::to_string(s.original_face(f)) + source_suffix(s, false, f);
}

// "faces 3, 8, 12, ... (40 in all)": original face ids, the first few of `count`.
std::string id_list(const std::vector<std::int64_t>& first, std::int64_t count) {
  std::string s = count == 1 ? "face " : "faces ";
  for (std::size_t i = 0; i < first.size(); ++i) s += (i ? ", " : "") + std::to_string(first[i]);
  if (count > static_cast<std::int64_t>(first.size())) {
    s += ", ... (" + std::to_string(count) + " in all)";
  }
  return s;
}

// Fills vertex_original / face_original with the identity where they are empty.
void make_ids_explicit(PolygonSoup& s) {
  if (s.vertex_original.empty()) {
    s.vertex_original.resize(s.positions.size());
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      s.vertex_original[v] = static_cast<std::int64_t>(v);
    }
  }
  if (s.face_original.empty()) {
    s.face_original.resize(static_cast<std::size_t>(s.face_count()));
    for (std::int64_t f = 0; f < s.face_count(); ++f) s.face_original[f] = f;
  }
}

// Keeps the faces f with keep[f] != 0, in order.
void keep_faces(PolygonSoup& s, const std::vector<std::uint8_t>& keep) {
  FaceCompaction out{s};
  const std::int64_t nf = s.face_count();
  std::int64_t e = 0;  // offsets[f + 1] as read, before the compaction overwrites it
  for (std::int64_t f = 0; f < nf; ++f) {
    const std::int64_t b = e;
    e = s.offsets[f + 1];
    if (keep[f]) out.emit(f, s.indices.begin() + b, s.indices.begin() + e);
  }
  out.finish();
}

// Reverses face f, keeping its first corner: (a, b, c, d) becomes (a, d, c, b).
void reverse_face(PolygonSoup& s, std::int64_t f) {
  std::reverse(s.indices.begin() + s.offsets[f] + 1, s.indices.begin() + s.offsets[f + 1]);
}

// ---- opt-in: split non-manifold vertices and edges ------------------------------------------

struct SplitCounts {
  std::int64_t vertices = 0;  // vertices with more than one fan
  std::int64_t copies = 0;    // vertices added
  std::int64_t nonmanifold_edges = 0;
};

// Gives every fan (corners joined across edges with exactly two faces) but the first of each
// vertex a copy of the vertex. Since no corner is joined across an edge with three or more
// faces, afterwards no edge has more than two faces.
SplitCounts split_nonmanifold(PolygonSoup& s) {
  SplitCounts counts;
  const SoupEdges edges = build_edges(s);
  for (std::int64_t e = 0; e < edges.edge_count(); ++e)
    counts.nonmanifold_edges += edges.edge_size(e) > 2;
  const std::vector<detail::Id> fan = detail::corner_fans(s, edges);
  const auto nc = static_cast<detail::Id>(s.indices.size());
  std::vector<std::uint8_t> has_fan(s.positions.size(), 0);
  std::vector<std::uint8_t> was_split(s.positions.size(), 0);
  std::vector<std::int32_t> fan_vertex(static_cast<std::size_t>(nc), -1);
  for (detail::Id c = 0; c < nc; ++c) {
    if (fan[c] != c) {  // the fan's smallest corner came first
      s.indices[c] = fan_vertex[fan[c]];
      continue;
    }
    const std::int32_t v = s.indices[c];
    if (!has_fan[v]) {
      has_fan[v] = 1;
      fan_vertex[c] = v;
      continue;
    }
    const auto copy = static_cast<std::int32_t>(s.positions.size());
    s.positions.push_back(s.positions[v]);
    s.vertex_original.push_back(s.vertex_original[v]);
    if (!s.vertex_source.empty()) s.vertex_source.push_back(s.vertex_source[v]);
    fan_vertex[c] = copy;
    s.indices[c] = copy;
    ++counts.copies;
    if (!was_split[v]) {
      was_split[v] = 1;
      ++counts.vertices;
    }
  }
  return counts;
}

// ---- opt-in: remove zero-area faces ---------------------------------------------------------

// True when every corner of face f is exactly collinear with its first two distinct positions
// (a face with a non-finite corner is left to validation).
bool zero_area(const PolygonSoup& s, std::int64_t f) {
  const std::int32_t* c = s.face_begin(f);
  const std::int64_t n = s.face_size(f);
  for (std::int64_t k = 0; k < n; ++k) {
    if (!finite(s.positions[c[k]])) return false;
  }
  const Point& p0 = s.positions[c[0]];
  std::int64_t j = 1;
  while (j < n && s.positions[c[j]] == p0) ++j;
  for (std::int64_t k = j + 1; k < n; ++k) {
    if (!collinear(p0, s.positions[c[j]], s.positions[c[k]])) return false;
  }
  return true;
}

std::int64_t remove_degenerate(PolygonSoup& s) {
  const std::int64_t nf = s.face_count();
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(nf), 1);
  std::int64_t dropped = 0;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (zero_area(s, f)) {
      keep[f] = 0;
      ++dropped;
    }
  }
  if (dropped) keep_faces(s, keep);
  return dropped;
}

// ---- opt-in: keep the largest patch ---------------------------------------------------------

struct PatchCounts {
  std::int64_t patches = 0;
  std::int64_t kept = 0;
  std::int64_t dropped = 0;
};

// Keeps the edge-connected patch with the most faces (ties: the one with the smallest face).
PatchCounts keep_largest_patch(PolygonSoup& s) {
  PatchCounts counts;
  const SoupEdges edges = build_edges(s);
  const std::vector<detail::Id> patch = detail::face_patches(s, edges);
  const std::int64_t nf = s.face_count();
  std::vector<std::int64_t> size(static_cast<std::size_t>(nf), 0);
  std::int64_t best = -1;
  for (std::int64_t f = 0; f < nf; ++f) {
    counts.patches += patch[f] == f;
    ++size[patch[f]];
  }
  for (std::int64_t f = 0; f < nf; ++f) {
    if (patch[f] == f && (best < 0 || size[f] > size[best])) best = f;
  }
  if (counts.patches <= 1) return counts;
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(nf), 0);
  for (std::int64_t f = 0; f < nf; ++f) keep[f] = patch[f] == best;
  counts.kept = size[best];
  counts.dropped = nf - size[best];
  keep_faces(s, keep);
  return counts;
}

// ---- opt-in: consistent orientation ---------------------------------------------------------

struct ReorientCounts {
  std::int64_t flipped = 0;
  std::int64_t nonorientable = 0;  // patches left as they were
  std::int64_t first_bad_face = -1;
};

// Breadth-first search over edges with exactly two faces; every face of a patch is turned to
// agree with the patch's first face. A non-orientable patch is left unchanged.
ReorientCounts reorient(PolygonSoup& s) {
  ReorientCounts counts;
  const SoupEdges edges = build_edges(s);
  const std::int64_t nf = s.face_count();
  std::vector<std::int8_t> flip(static_cast<std::size_t>(nf), -1);
  std::vector<detail::Id> queue;
  queue.reserve(static_cast<std::size_t>(nf));
  for (detail::Id seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    const std::size_t begin = queue.size();
    bool orientable = true;
    flip[seed] = 0;
    queue.push_back(seed);
    for (std::size_t head = begin; head < queue.size(); ++head) {
      const detail::Id f = queue[head];
      for (auto c = static_cast<detail::Id>(s.offsets[f]); c < s.offsets[f + 1]; ++c) {
        const detail::Id e = edges.corner_edge[c];
        if (edges.edge_size(e) != 2) continue;
        const detail::Id other =
            edges.edge_corner(e, 0) == c ? edges.edge_corner(e, 1) : edges.edge_corner(e, 0);
        const detail::Id g = edges.corner_face[other];
        const bool same_way = s.indices[other] == s.indices[c];
        const std::int8_t want = static_cast<std::int8_t>(flip[f] ^ (same_way ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          orientable = false;
        }
      }
    }
    if (!orientable) {
      for (std::size_t k = begin; k < queue.size(); ++k) flip[queue[k]] = 0;
      if (counts.nonorientable++ == 0) counts.first_bad_face = seed;
    }
  }
  for (std::int64_t f = 0; f < nf; ++f) {
    if (flip[f] == 1) {
      reverse_face(s, f);
      ++counts.flipped;
    }
  }
  return counts;
}

// ---- lossless: unreferenced vertices --------------------------------------------------------

std::int64_t drop_unreferenced(PolygonSoup& s) {
  const std::vector<std::uint8_t> used = referenced(s);
  const auto nv = static_cast<std::int32_t>(s.positions.size());
  std::vector<std::int32_t> rep(static_cast<std::size_t>(nv));
  std::int64_t dropped = 0;
  for (std::int32_t v = 0; v < nv; ++v) {
    rep[v] = used[v] ? v : -1;
    dropped += !used[v];
  }
  if (dropped) renumber_vertices(s, rep);
  return dropped;
}

// ---- lossless: triangulate polygons ---------------------------------------------------------

struct TriangulateCounts {
  std::int64_t polygons = 0;          // polygons triangulated
  std::int64_t triangles = 0;         // triangles they gave
  std::int64_t failed = 0;            // polygons left as they are
  std::vector<std::string> failures;  // the first few, "face 12 (line 20), a polygon of ..."
};

// At most this many polygons that cannot be triangulated are named in the BAD_POLYGON problem.
constexpr std::size_t kMaxPolygonFailures = 5;

// Replaces every face of more than 3 corners by its triangles, which keep the face's original
// id and source. Diagonals that are already edges of the mesh, or of an earlier polygon's
// triangles, are avoided where possible, so that no edge gets more than two faces (two quads
// folded onto each other across two sides, as in suzanne_open.obj, would otherwise both take
// the diagonal they share). A polygon without a valid triangulation stays as it is and is
// counted in `failed`.
TriangulateCounts triangulate_all(PolygonSoup& s) {
  TriangulateCounts counts;
  const std::int64_t nf = s.face_count();
  std::int64_t extra = 0;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (s.face_size(f) > 3) extra += s.face_size(f) - 3;
  }
  if (extra == 0) return counts;
  PolygonSoup out;
  out.indices.reserve(static_cast<std::size_t>(3 * nf + 3 * extra));
  out.offsets.reserve(static_cast<std::size_t>(nf + extra + 1));
  out.face_original.reserve(static_cast<std::size_t>(nf + extra));
  if (!s.face_source.empty()) out.face_source.reserve(static_cast<std::size_t>(nf + extra));
  detail::PolygonScratch scratch;
  std::vector<std::array<std::int32_t, 3>> tris;
  const SoupEdges edges = build_edges(s);
  detail::EdgeKeySet diagonals(static_cast<std::size_t>(extra));
  const std::function<bool(std::int32_t, std::int32_t)> diagonal_ok = [&](std::int32_t a,
                                                                          std::int32_t b) {
    return !edges.has_edge(a, b) && !diagonals.contains(detail::edge_key(a, b));
  };
  for (std::int64_t f = 0; f < nf; ++f) {
    const auto n = static_cast<std::int32_t>(s.face_size(f));
    const std::int32_t* c = s.face_begin(f);
    tris.clear();
    if (n == 3) {
      tris.push_back({c[0], c[1], c[2]});
    } else {
      const detail::PolygonFailure why =
          detail::triangulate_polygon(s.positions, c, n, tris, scratch, diagonal_ok);
      if (why != detail::PolygonFailure::None) {
        ++counts.failed;
        if (counts.failures.size() < kMaxPolygonFailures) {
          counts.failures.push_back(
              face_name(s, f) + ", a polygon of " + std::to_string(n) + " corners: " +
              (why == detail::PolygonFailure::NoPlane
                   ? "its corners are collinear or its shape cancels out (no plane)"
                   : "its corners overlap in its plane"));
        }
        out.add_face(c, n);  // left as it is
        out.face_original.push_back(s.face_original[f]);
        if (!s.face_source.empty()) out.face_source.push_back(s.face_source[f]);
        continue;
      }
      ++counts.polygons;
      counts.triangles += n - 2;
      for (const auto& t : tris) {
        for (int k = 0; k < 3; ++k) {
          const std::int32_t a = t[k];
          const std::int32_t b = t[(k + 1) % 3];
          if (!edges.has_edge(a, b)) diagonals.insert(detail::edge_key(a, b));
        }
      }
    }
    for (const auto& t : tris) {
      out.add_face(t.data(), 3);
      out.face_original.push_back(s.face_original[f]);
      if (!s.face_source.empty()) out.face_source.push_back(s.face_source[f]);
    }
  }
  s.indices = std::move(out.indices);
  s.offsets = std::move(out.offsets);
  s.face_original = std::move(out.face_original);
  s.face_source = std::move(out.face_source);
  return counts;
}

// The BAD_POLYGON problem for the polygons triangulate_all left as they are.
Diagnostic polygon_problem(const TriangulateCounts& r) {
  const char* what = " cannot be split into triangles of non-zero area (left untriangulated): ";
  std::string m;
  if (r.failed == 1) {
    const std::size_t colon = r.failures.front().find(": ");
    m = r.failures.front().substr(0, colon) + "," + what + r.failures.front().substr(colon + 2);
  } else {
    m = std::to_string(r.failed) + " polygons" + what;
    for (std::size_t i = 0; i < r.failures.size(); ++i) {
      if (i) m += "; ";
      m += r.failures[i];
    }
    if (r.failed > static_cast<std::int64_t>(r.failures.size())) {
      m += "; ... (" + std::to_string(r.failed) + " in all)";
    }
  }
  return Diagnostic{ErrorCode::BadPolygon, m + kBadPolygonHint};
}

// A hint naming the repair that may fix a problem, when it was not asked for.
std::string repair_hint(ErrorCode code, const RepairOptions& o) {
  switch (code) {
    case ErrorCode::NotClosed:
      return o.fill_holes ? "" : " (the repair --fill-holes may close it)";
    case ErrorCode::NonManifoldEdge:
    case ErrorCode::NonManifoldVertex:
      return o.split_nonmanifold ? "" : " (the repair --split-nonmanifold may fix it)";
    case ErrorCode::Components:
      return o.largest_component ? "" : " (the repair --largest-component keeps the largest piece)";
    case ErrorCode::InconsistentOrientation:
      return o.reorient ? "" : " (the repair --reorient may fix it)";
    case ErrorCode::ZeroArea:
      return o.remove_degenerate ? "" : " (the repair --remove-degenerate drops such faces)";
    case ErrorCode::BadPolygon:
    case ErrorCode::DuplicateFace:
    case ErrorCode::ZeroVolume:
      return "";  // their messages say what to try
    default:
      break;
  }
  return "";
}

}  // namespace

namespace detail {

void check_input(const PolygonSoup& soup, const RepairOptions& options) {
  if (std::isnan(options.weld_epsilon) || options.weld_epsilon < 0 ||
      std::isinf(options.weld_epsilon)) {
    throw Error(ErrorCode::InvalidArgument, "the weld distance must be a finite number >= 0, not " +
                                                shortest(options.weld_epsilon));
  }
  if (soup.offsets.empty() || soup.offsets.front() != 0 ||
      soup.offsets.back() != static_cast<std::int64_t>(soup.indices.size()) ||
      !std::is_sorted(soup.offsets.begin(), soup.offsets.end())) {
    throw Error(ErrorCode::InvalidArgument, "prepare: the soup's face offsets are inconsistent",
                Location{soup.name});
  }
  const auto sized = [](std::size_t got, std::size_t want) { return got == 0 || got == want; };
  const auto nf = static_cast<std::size_t>(soup.face_count());
  if (!sized(soup.vertex_source.size(), soup.positions.size()) ||
      !sized(soup.vertex_original.size(), soup.positions.size()) ||
      !sized(soup.face_source.size(), nf) || !sized(soup.face_original.size(), nf)) {
    throw Error(ErrorCode::InvalidArgument,
                "prepare: the soup's per-vertex or per-face source or original-id arrays do not "
                "match its " +
                    std::to_string(soup.positions.size()) + " vertices and " + std::to_string(nf) +
                    " faces",
                Location{soup.name});
  }
  for (std::size_t c = 0; c < soup.indices.size(); ++c) {
    if (soup.indices[c] < 0 || soup.indices[c] >= soup.vertex_count()) {
      throw Error(ErrorCode::BadIndex,
                  "prepare: corner " + std::to_string(c) + " has vertex index " +
                      std::to_string(soup.indices[c]) + ", out of range [0, " +
                      std::to_string(soup.vertex_count()) + ")",
                  Location{soup.name});
    }
  }
  // The topology arrays use 32-bit ids; splitting may add up to one vertex per corner.
  constexpr std::size_t kMaxIds = std::numeric_limits<std::int32_t>::max() / 2;
  if (soup.indices.size() > kMaxIds || soup.positions.size() > kMaxIds ||
      soup.offsets.size() > kMaxIds) {
    throw Error(ErrorCode::TooLarge,
                "prepare: " + std::to_string(soup.indices.size()) + " corners and " +
                    std::to_string(soup.positions.size()) + " vertices are more than " +
                    std::to_string(kMaxIds) + " (the most the repairs handle)",
                Location{soup.name});
  }
}

PolygonSoup apply_fixes(const PolygonSoup& soup, const RepairOptions& asked,
                        std::vector<FixNote>& fixes, std::vector<Diagnostic>* problems) {
  check_input(soup, asked);
  const RepairOptions options = effective_options(asked);
  PolygonSoup s = soup;
  make_ids_explicit(s);
  // The repairs that build geometry (hole filling, splitting polygons, epsilon welding) compare
  // areas and squared lengths: they work in the soup's power-of-two frame (core/scale_frame.h),
  // which is exact, and the result is scaled back at the end.
  const ScaleFrame frame = scale_frame_of(s.positions);
  scale_into(s.positions, frame);
  const auto note = [&fixes](const char* step, std::int64_t count, std::string message) {
    fixes.push_back(FixNote{step, count, std::move(message)});
  };

  // Welding first, so that the topological repairs see the connectivity the positions mean.
  if (options.weld_epsilon > 0) {
    if (const std::int64_t n = weld_within(s, std::ldexp(options.weld_epsilon, -frame.exponent))) {
      note("weld_epsilon", n,
           "welded " + count_of(n, "vertex", "vertices") + " closer than " +
               shortest(options.weld_epsilon) + " to another");
    }
  }
  {
    const detail::GuardedWeld r = detail::weld_exact(s);
    if (r.merged)
      note("weld", r.merged, "welded " + std::to_string(r.merged) + " exactly equal positions");
    if (r.left) {
      std::string m = "left " + count_of(r.left, "vertex", "vertices") + " unwelded at " +
                      count_of(r.kept_apart + r.per_sheet, "position") +
                      " where one vertex would make the mesh non-manifold (";
      if (r.pinch) m += "pinched at " + std::to_string(r.pinch);
      if (r.pinch && r.edge) m += ", ";
      if (r.edge) m += "on an edge of more than two faces at " + std::to_string(r.edge);
      m += "): " + std::to_string(r.kept_apart) + " kept apart, " + std::to_string(r.per_sheet) +
           " welded into one vertex per sheet of faces; ";
      for (std::size_t i = 0; i < r.examples.size(); ++i) m += (i ? "; " : "") + r.examples[i];
      if (r.kept_apart + r.per_sheet > static_cast<std::int64_t>(r.examples.size())) m += "; ...";
      note("weld_left", r.left, m);
    }
  }
  {
    const RepeatCounts r = fix_repeats(s);
    if (r.collapsed) {
      note("collapse_repeating", r.collapsed,
           "removed consecutive repeated corners from " + count_of(r.collapsed, "face"));
    }
    if (r.dropped) {
      note("drop_repeating", r.dropped,
           "dropped " + count_of(r.dropped, "face") +
               " with fewer than 3 distinct corners or a repeated corner");
    }
  }
  if (options.remove_duplicate_faces) {
    const detail::DuplicateCounts r = detail::remove_duplicate_faces(s);
    if (r.copies + r.back_to_back) {
      note("remove_duplicate_faces", r.copies + r.back_to_back,
           "dropped " + count_of(r.copies + r.back_to_back, "duplicate face") + " (" +
               std::to_string(r.back_to_back) + " as back-to-back pairs, " +
               std::to_string(r.copies) +
               " extra copies): " + id_list(r.first_dropped, r.copies + r.back_to_back));
    }
  }
  if (options.split_nonmanifold) {
    const SplitCounts r = split_nonmanifold(s);
    if (r.copies) {
      std::string m =
          "split " + count_of(r.vertices, "non-manifold vertex", "non-manifold vertices");
      if (r.nonmanifold_edges) {
        m += " (" + count_of(r.nonmanifold_edges, "non-manifold edge") + ")";
      }
      note("split_nonmanifold", r.copies,
           m + " into fans of their own: " + count_of(r.copies, "new vertex", "new vertices"));
    }
  }
  if (options.remove_degenerate) {
    if (const std::int64_t n = remove_degenerate(s)) {
      note("remove_degenerate", n, "dropped " + count_of(n, "zero-area face"));
    }
  }
  if (options.split_degenerate_polygons) {
    const detail::DegenerateCounts r = detail::split_degenerate_polygons(s);
    if (r.split) {
      note("split_degenerate_polygons", r.split,
           "split " + count_of(r.split, "polygon") + " without a valid triangulation into " +
               count_of(r.triangles, "triangle") +
               " of non-zero area (a fan; it may fold): " + id_list(r.split_faces, r.split));
    }
    if (r.dropped) {
      note("drop_degenerate_polygons", r.dropped,
           "dropped " + count_of(r.dropped, "polygon") +
               " that no fan splits into triangles of non-zero area" +
               (options.fill_holes ? "" : " (--fill-holes closes the holes left)") + ": " +
               id_list(r.dropped_faces, r.dropped));
    }
  }
  if (options.largest_component) {
    const PatchCounts r = keep_largest_patch(s);
    if (r.dropped) {
      note("largest_component", r.dropped,
           "kept the largest of " + std::to_string(r.patches) + " edge-connected patches (" +
               count_of(r.kept, "face") + "); dropped " + count_of(r.dropped, "face"));
    }
  }
  if (options.reorient) {
    const ReorientCounts r = reorient(s);
    if (r.flipped) {
      note("reorient", r.flipped,
           "flipped " + count_of(r.flipped, "face") + " to agree with their neighbours");
    }
    if (r.nonorientable) {
      note("reorient", 0,
           "could not reorient " +
               count_of(r.nonorientable, "non-orientable patch", "non-orientable patches") +
               " (the first has " + face_name(s, r.first_bad_face) + ")");
    }
  }
  if (options.fill_holes) {
    const detail::HoleFillReport r = detail::fill_holes(s);
    if (r.filled) {
      std::string m = "filled " + count_of(r.filled, "hole") + " (" +
                      count_of(r.filled_edges, "boundary edge") + ") with " +
                      count_of(r.triangles, "triangle");
      if (r.centroids) m += " and " + count_of(r.centroids, "centroid vertex", "centroid vertices");
      note("fill_holes", r.triangles, m);
    }
    if (r.failed) {
      std::string m = "left " + count_of(r.failed, "hole") + " open: " + r.failures.front();
      if (r.failed > 1) m += "; ...";
      note("fill_holes", 0, m);
    }
  }

  if (const std::int64_t n = drop_unreferenced(s)) {
    note("drop_unreferenced", n,
         "dropped " + count_of(n, "unreferenced vertex", "unreferenced vertices"));
  }
  {
    const TriangulateCounts r = triangulate_all(s);
    if (r.polygons) {
      note("triangulate", r.polygons,
           "triangulated " + count_of(r.polygons, "polygon") + " into " +
               count_of(r.triangles, "triangle"));
    }
    if (r.failed) {
      note("triangulate", 0,
           "left " + count_of(r.failed, "polygon") + " untriangulated: " + r.failures.front());
      if (problems) problems->push_back(polygon_problem(r));
    }
  }
  scale_back(s.positions, frame);
  return s;
}

bool flip_if_inward(PolygonSoup& soup, ValidationReport& report, std::vector<FixNote>& fixes) {
  if (report.orientation != Orientation::Inward) return false;
  for (std::int64_t f = 0; f < soup.face_count(); ++f) reverse_face(soup, f);
  fixes.push_back(FixNote{
      "flip", soup.face_count(),
      "flipped all " + std::to_string(soup.face_count()) + " faces: the mesh was oriented inward"});
  // Validated again rather than patched: whatever the flip changes (the volume's sign, the
  // orientation and its warning, the direction of sampled edges) is then exactly what validate()
  // says about the flipped soup.
  report = validate(soup);
  return true;
}

void add_polygon_problems(ValidationReport& report, const std::vector<Diagnostic>& problems) {
  if (problems.empty()) return;
  auto& list = report.problems;
  // validate() names the untriangulated polygons that have no fan too: the fix's own problem,
  // with the reason and location of each, replaces it.
  list.erase(std::remove_if(list.begin(), list.end(),
                            [](const Diagnostic& d) { return d.code == ErrorCode::BadPolygon; }),
             list.end());
  // BAD_POLYGON comes before the topological problems in validate()'s order.
  const auto later = [](const Diagnostic& d) {
    switch (d.code) {
      case ErrorCode::Components:
      case ErrorCode::NotClosed:
      case ErrorCode::NonManifoldEdge:
      case ErrorCode::NonManifoldVertex:
      case ErrorCode::NonOrientable:
      case ErrorCode::InconsistentOrientation:
      case ErrorCode::Genus:
      case ErrorCode::ZeroVolume:
        return true;
      default:
        return false;
    }
  };
  list.insert(std::find_if(list.begin(), list.end(), later), problems.begin(), problems.end());
}

}  // namespace detail

RepairOptions auto_repair_options() {
  RepairOptions o;
  o.remove_duplicate_faces = true;
  o.split_nonmanifold = true;
  o.remove_degenerate = true;
  o.split_degenerate_polygons = true;
  o.largest_component = true;
  o.reorient = true;
  o.fill_holes = true;
  return o;
}

RepairOptions effective_options(const RepairOptions& options) {
  RepairOptions o = options;
  if (!o.auto_repair) return o;
  const RepairOptions a = auto_repair_options();
  o.remove_duplicate_faces = o.remove_duplicate_faces || a.remove_duplicate_faces;
  o.split_nonmanifold = o.split_nonmanifold || a.split_nonmanifold;
  o.remove_degenerate = o.remove_degenerate || a.remove_degenerate;
  o.split_degenerate_polygons = o.split_degenerate_polygons || a.split_degenerate_polygons;
  o.largest_component = o.largest_component || a.largest_component;
  o.reorient = o.reorient || a.reorient;
  o.fill_holes = o.fill_holes || a.fill_holes;
  return o;
}

PrepareResult prepare(const PolygonSoup& soup, const RepairOptions& options) {
  detail::check_input(soup, options);  // the one place where prepare() throws
  PrepareResult result;
  result.before = validate(soup);
  std::vector<Diagnostic> polygon_problems;
  result.soup = detail::apply_fixes(soup, options, result.fixes, &polygon_problems);
  result.after = validate(result.soup);
  detail::flip_if_inward(result.soup, result.after, result.fixes);
  detail::add_polygon_problems(result.after, polygon_problems);
  return result;
}

Mesh prepare_usable_mesh(const PolygonSoup& soup, const RepairOptions& options,
                         std::vector<FixNote>* fixes) {
  PrepareResult result = prepare(soup, options);
  if (fixes) *fixes = result.fixes;
  if (!result.usable()) {
    const Diagnostic& first = result.after.problems.front();
    throw Error(first.code,
                "not usable after the fixes: " + first.message +
                    repair_hint(first.code, effective_options(options)),
                Location{soup.name});
  }
  return to_mesh(result.soup);
}

}  // namespace spheremorph
