// fill_holes.cpp: closing boundary loops with triangles (minimum-area programme, centroid fan).
#include "prepare/fill_holes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/numeric.h"
#include "prepare/soup_topology.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {

namespace {

using Point = std::array<double, 3>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Weight of the squared side lengths against the area in the programme's cost.
constexpr double kLengthWeight = 1e-3;
// Loops left open that are described one by one in the report.
constexpr std::size_t kMaxFailureLines = 5;

double squared_length(const double d[3]) { return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; }

// The cost of triangle (a, b, c), or infinity when it has exactly zero area. A floating-point
// cross product far above its rounding error proves a non-zero area; otherwise the exact
// predicate decides.
double triangle_cost(const Point& a, const Point& b, const Point& c) {
  const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double e3[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const double x[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  const double cross2 = squared_length(x);
  const double l1 = squared_length(e1);
  const double l2 = squared_length(e2);
  if (!(cross2 > 1e-24 * l1 * l2) && collinear(a, b, c)) return kInfinity;
  return 0.5 * std::sqrt(cross2) + kLengthWeight * (l1 + l2 + squared_length(e3));
}

// Appends the fan of triangles (h[i], h[i+1], c) over a new vertex c at the centroid of the loop
// `hole` (vertex ids, in fill order). Returns false, changing nothing, when the loop repeats a
// vertex (the fan would give an edge four faces) or a triangle would have zero area.
bool fan_to_centroid(PolygonSoup& soup, const std::vector<std::int32_t>& hole,
                     std::vector<std::array<std::int32_t, 3>>& tris) {
  const std::int32_t n = static_cast<std::int32_t>(hole.size());
  std::vector<std::int32_t> sorted(hole);
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  Point c{0, 0, 0};
  for (std::int32_t v : hole) {
    for (int k = 0; k < 3; ++k) c[k] += soup.positions[v][k];
  }
  for (int k = 0; k < 3; ++k) c[k] /= n;
  for (std::int32_t i = 0; i < n; ++i) {
    const Point& a = soup.positions[hole[i]];
    const Point& b = soup.positions[hole[(i + 1) % n]];
    if (triangle_cost(a, b, c) == kInfinity) return false;
  }
  const auto id = static_cast<std::int32_t>(soup.positions.size());
  soup.positions.push_back(c);
  if (!soup.vertex_original.empty()) soup.vertex_original.push_back(-1);
  if (!soup.vertex_source.empty()) soup.vertex_source.push_back(-1);
  for (std::int32_t i = 0; i < n; ++i) tris.push_back({hole[i], hole[(i + 1) % n], id});
  return true;
}

}  // namespace

bool triangulate_hole(const std::vector<Point>& points,
                      const std::function<bool(std::int32_t, std::int32_t)>& diagonal_ok,
                      std::vector<std::array<std::int32_t, 3>>& out) {
  const auto n = static_cast<std::int32_t>(points.size());
  if (n < 3) return false;
  const auto at = [n](std::int32_t i, std::int32_t j) {
    return static_cast<std::size_t>(i) * n + j;
  };
  const std::size_t cells = static_cast<std::size_t>(n) * n;
  // cost[i][j]: the best cost of the sub-polygon i..j closed by the chord (i, j); cost_t is its
  // transpose, so that both reads of the inner loop run along memory.
  std::vector<double> cost(cells, kInfinity), cost_t(cells, kInfinity);
  std::vector<std::int32_t> choice(cells, -1);
  for (std::int32_t i = 0; i + 1 < n; ++i) {
    cost[at(i, i + 1)] = 0;
    cost_t[at(i + 1, i)] = 0;
  }
  // Per row i: the corners relative to corner i (structure of arrays, so the inner loop over
  // the apex m is a plain vectorisable pass), then a scalar pass picks the cheapest apex.
  std::vector<double> ex(n), ey(n), ez(n), len1(n), partial(n), cross2(n);
  for (std::int32_t i = n - 3; i >= 0; --i) {
    for (std::int32_t m = i; m < n; ++m) {
      ex[m] = points[m][0] - points[i][0];
      ey[m] = points[m][1] - points[i][1];
      ez[m] = points[m][2] - points[i][2];
      len1[m] = ex[m] * ex[m] + ey[m] * ey[m] + ez[m] * ez[m];
    }
    const double* left = &cost[at(i, 0)];
    for (std::int32_t j = i + 2; j < n; ++j) {
      const bool chord_is_side = i == 0 && j == n - 1;
      if (!chord_is_side && !diagonal_ok(i, j)) continue;
      const double* right = &cost_t[at(j, 0)];
      const double fx = ex[j], fy = ey[j], fz = ez[j], len2 = len1[j];
      for (std::int32_t m = i + 1; m < j; ++m) {
        const double cx = ey[m] * fz - ez[m] * fy;
        const double cy = ez[m] * fx - ex[m] * fz;
        const double cz = ex[m] * fy - ey[m] * fx;
        const double dx = ex[m] - fx, dy = ey[m] - fy, dz = ez[m] - fz;
        cross2[m] = cx * cx + cy * cy + cz * cz;
        partial[m] =
            left[m] + right[m] + kLengthWeight * (len1[m] + len2 + dx * dx + dy * dy + dz * dz);
      }
      // The square roots are taken here, not above, since std::sqrt may set errno and so
      // would keep the loop above from being vectorised. Apexes whose cross product is not far
      // above its rounding error may be exactly collinear: they are left out of this pass and
      // looked at (exactly) only when one would beat the best apex found.
      double best = kInfinity, best_doubtful = kInfinity;
      std::int32_t best_m = -1;
      for (std::int32_t m = i + 1; m < j; ++m) {
        const double t = partial[m] + 0.5 * std::sqrt(cross2[m]);
        const bool doubtful = !(cross2[m] > 1e-24 * len1[m] * len2);
        best_doubtful = doubtful && t < best_doubtful ? t : best_doubtful;
        if (!doubtful && t < best) {
          best = t;
          best_m = m;
        }
      }
      if (best_doubtful <= best) {  // rare: redo the row with the exact test
        best = kInfinity;
        best_m = -1;
        for (std::int32_t m = i + 1; m < j; ++m) {
          const double t = partial[m] + 0.5 * std::sqrt(cross2[m]);
          if (!(t < best)) continue;  // also skips infinite sub-chains
          if (!(cross2[m] > 1e-24 * len1[m] * len2) && collinear(points[i], points[m], points[j])) {
            continue;
          }
          best = t;
          best_m = m;
        }
      }
      cost[at(i, j)] = best;
      cost_t[at(j, i)] = best;
      choice[at(i, j)] = best_m;
    }
  }
  if (choice[at(0, n - 1)] < 0) return false;
  std::vector<std::array<std::int32_t, 2>> stack{{0, n - 1}};
  const std::size_t first = out.size();
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const std::int32_t m = choice[at(i, j)];
    if (m < 0) {  // cannot happen when the root has a choice; keep `out` as it was
      out.resize(first);
      return false;
    }
    out.push_back({i, m, j});
    stack.push_back({i, m});
    stack.push_back({m, j});
  }
  return true;
}

HoleFillReport fill_holes(PolygonSoup& soup, std::int32_t max_programme_loop) {
  HoleFillReport report;
  const SoupEdges edges = build_edges(soup);
  const std::vector<Id> fan = corner_fans(soup, edges);
  const auto nc = static_cast<Id>(soup.indices.size());
  const std::int64_t original_faces = soup.face_count();

  // The boundary half-edge leaving each fan (-1: none, -2: more than one).
  std::vector<Id> leaving(static_cast<std::size_t>(nc), -1);
  for (Id e = 0; e < edges.edge_count(); ++e) {
    if (edges.edge_size(e) != 1) continue;
    const Id c = edges.edge_corner(e);
    Id& slot = leaving[fan[c]];
    slot = slot == -1 ? c : -2;
  }

  if (soup.face_original.empty()) {
    soup.face_original.resize(static_cast<std::size_t>(original_faces));
    for (std::int64_t f = 0; f < original_faces; ++f) soup.face_original[f] = f;
  }
  if (soup.vertex_original.empty()) {
    soup.vertex_original.resize(soup.positions.size());
    for (std::size_t v = 0; v < soup.positions.size(); ++v) {
      soup.vertex_original[v] = static_cast<std::int64_t>(v);
    }
  }

  const auto fail = [&](const std::string& why) {
    ++report.failed;
    if (report.failures.size() < kMaxFailureLines) report.failures.push_back(why);
  };
  const auto vertex_name = [&](std::int32_t v) {
    return "vertex " + std::to_string(soup.vertex_original[v]) + source_suffix(soup, true, v);
  };

  EdgeKeySet added;  // diagonals of earlier fills
  // Per boundary corner: 1 + the number of the walk that reached it (0: not yet reached).
  std::vector<Id> walk_of(static_cast<std::size_t>(nc), 0);
  std::vector<std::uint8_t> walk_failed;
  std::vector<Id> chain;
  std::vector<std::int32_t> hole;
  std::vector<Point> points;
  std::vector<std::array<std::int32_t, 3>> local, tris;
  for (Id c0 = 0; c0 < nc; ++c0) {
    if (walk_of[c0] || edges.edge_size(edges.corner_edge[c0]) != 1) continue;
    const auto walk = static_cast<Id>(walk_failed.size());
    walk_failed.push_back(0);
    chain.clear();
    bool followed = false;
    bool joins_failed = false;  // ran into the part of a boundary an earlier walk gave up on
    for (Id c = c0;;) {
      walk_of[c] = walk + 1;
      chain.push_back(c);
      const Id next = leaving[fan[next_corner(soup, edges, c)]];
      if (next == c0) {
        followed = true;
        break;
      }
      if (next < 0) break;
      if (walk_of[next]) {
        joins_failed = walk_of[next] != walk + 1 && walk_failed[walk_of[next] - 1];
        break;
      }
      c = next;
    }
    const std::int32_t start_vertex = soup.indices[c0];
    if (!followed) {
      walk_failed[walk] = 1;
      if (joins_failed) continue;  // the same broken boundary: already reported
      ++report.loops;
      fail(
          "the boundary through " + vertex_name(start_vertex) +
          " cannot be followed (its faces disagree in orientation or meet at a non-manifold edge)");
      continue;
    }
    ++report.loops;
    const auto n = static_cast<std::int32_t>(chain.size());
    bool one_face = true;
    for (Id c : chain) one_face = one_face && edges.corner_face[c] == edges.corner_face[c0];
    if (one_face) {
      fail("the loop of " + std::to_string(n) + " edges through " + vertex_name(start_vertex) +
           " is the open side of a single face");
      continue;
    }
    // The fill turns against the faces of the loop: the loop's vertices in reverse.
    hole.resize(n);
    points.resize(n);
    bool all_finite = true;
    for (std::int32_t k = 0; k < n; ++k) {
      hole[k] = soup.indices[chain[n - 1 - k]];
      points[k] = soup.positions[hole[k]];
      all_finite = all_finite && finite(points[k]);
    }
    if (!all_finite) {
      fail("the loop of " + std::to_string(n) + " edges through " + vertex_name(start_vertex) +
           " has a non-finite position");
      continue;
    }
    tris.clear();
    bool done = false;
    if (n <= max_programme_loop) {
      local.clear();
      const auto ok = [&](std::int32_t i, std::int32_t j) {
        const std::int32_t a = hole[i];
        const std::int32_t b = hole[j];
        return a != b && !edges.has_edge(a, b) && !added.contains(edge_key(a, b));
      };
      if (triangulate_hole(points, ok, local)) {
        // A loop that repeats a vertex could use one vertex pair twice: check the diagonals.
        std::vector<std::uint64_t> diagonals;
        for (const auto& t : local) {
          for (int k = 0; k < 3; ++k) {
            const std::int32_t i = t[k];
            const std::int32_t j = t[(k + 1) % 3];
            const bool side =
                j == i + 1 || i == j + 1 || (std::min(i, j) == 0 && std::max(i, j) == n - 1);
            if (!side) diagonals.push_back(edge_key(hole[i], hole[j]));
          }
        }
        std::sort(diagonals.begin(), diagonals.end());
        // Each diagonal has two triangles, so each key must be listed exactly twice.
        bool reused = diagonals.size() % 2 != 0;
        for (std::size_t k = 0; k + 1 < diagonals.size() && !reused; k += 2) {
          reused = diagonals[k] != diagonals[k + 1] ||
                   (k + 2 < diagonals.size() && diagonals[k + 2] == diagonals[k]);
        }
        if (!reused) {
          for (const auto& t : local) tris.push_back({hole[t[0]], hole[t[1]], hole[t[2]]});
          for (std::size_t k = 0; k < diagonals.size(); k += 2) added.insert(diagonals[k]);
          done = true;
        }
      }
    }
    if (!done && fan_to_centroid(soup, hole, tris)) {
      ++report.centroids;
      done = true;
    }
    if (!done) {
      fail("the loop of " + std::to_string(n) + " edges through " + vertex_name(start_vertex) +
           " has no triangulation without zero-area triangles or repeated edges");
      continue;
    }
    for (const auto& t : tris) {
      soup.add_face(t.data(), 3);
      soup.face_original.push_back(-1);
      if (!soup.face_source.empty()) soup.face_source.push_back(-1);
    }
    ++report.filled;
    report.filled_edges += n;
    report.triangles += static_cast<std::int64_t>(tris.size());
  }
  return report;
}

}  // namespace spheremorph::detail
