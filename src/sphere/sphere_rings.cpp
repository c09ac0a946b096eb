// sphere_rings.cpp: one-rings in CSR form, a greedy colouring, and the flip-free vertex move.
#include "sphere/sphere_rings.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/points.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {

VertexRings vertex_rings(const Eigen::MatrixX3i& F, std::int64_t vertex_count) {
  VertexRings r;
  r.offset.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++r.offset[static_cast<std::size_t>(F(f, k)) + 1];
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(vertex_count); ++v) {
    r.offset[v + 1] += r.offset[v];
  }
  r.pairs.resize(static_cast<std::size_t>(F.rows()) * 3);
  r.faces.resize(r.pairs.size());
  std::vector<std::int64_t> fill(r.offset.begin(), r.offset.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto slot = static_cast<std::size_t>(fill[static_cast<std::size_t>(F(f, k))]++);
      r.pairs[slot] = {F(f, (k + 1) % 3), F(f, (k + 2) % 3)};
      r.faces[slot] = static_cast<int>(f);
    }
  }
  return r;
}

Colouring colour_vertices(const VertexRings& rings) {
  const int n = rings.size();
  std::vector<int> colour(static_cast<std::size_t>(n), -1);
  std::vector<int> seen;  // seen[c] == v marks colour c as taken by a neighbour of v
  int classes = 0;
  for (int v = 0; v < n; ++v) {
    for (auto s = rings.offset[v]; s < rings.offset[v + 1]; ++s) {
      for (int u : rings.pairs[static_cast<std::size_t>(s)]) {
        const int c = colour[static_cast<std::size_t>(u)];
        if (c >= 0) seen[static_cast<std::size_t>(c)] = v;
      }
    }
    int c = 0;
    while (c < classes && seen[static_cast<std::size_t>(c)] == v) ++c;
    if (c == classes) {
      ++classes;
      seen.push_back(-1);
    }
    colour[static_cast<std::size_t>(v)] = c;
  }
  Colouring out;
  out.class_offset.assign(static_cast<std::size_t>(classes) + 1, 0);
  for (int c : colour) ++out.class_offset[static_cast<std::size_t>(c) + 1];
  for (int c = 0; c < classes; ++c) out.class_offset[c + 1] += out.class_offset[c];
  out.vertices.resize(static_cast<std::size_t>(n));
  std::vector<std::int64_t> fill(out.class_offset.begin(), out.class_offset.end() - 1);
  for (int v = 0; v < n; ++v) {
    out.vertices[static_cast<std::size_t>(fill[static_cast<std::size_t>(colour[v])]++)] = v;
  }
  return out;
}

namespace {

/// The cosine of the longest edge arc a move may create: 120 degrees.
constexpr double kMaxEdgeCos = -0.5;

}  // namespace

double move_towards(int v, const Eigen::Vector3d& target, Eigen::MatrixX3d& S,
                    const VertexRings& rings, double floor, std::int64_t* blocking) {
  const auto begin = rings.offset[static_cast<std::size_t>(v)];
  const auto count =
      static_cast<std::size_t>(rings.offset[static_cast<std::size_t>(v) + 1] - begin);
  const double t = move_towards(v, target, S, rings.pairs.data() + begin, count, floor, blocking);
  if (blocking && *blocking >= 0) *blocking += begin;
  return t;
}

double move_towards(int v, const Eigen::Vector3d& target, Eigen::MatrixX3d& S,
                    const std::array<int, 2>* pairs, std::size_t count, double floor,
                    std::int64_t* blocking, double shrink) {
  if (blocking) *blocking = -1;
  const Eigen::Vector3d p = S.row(v).transpose();
  Eigen::Vector3d m = target;
  const double c = p.dot(m);
  if (c < 0) {
    // Aim at the point 90 degrees away on the great circle towards the target: the chord then
    // stays at least 1/sqrt(2) from the centre, and the angle to the target still decreases.
    const Eigen::Vector3d w = m - c * p;
    const double n = w.norm();
    if (!(n > 1e-300)) return 0;  // the target is antipodal: no direction is better than another
    m = w / n;
  }
  const Eigen::Vector3d d = m - p;
  if (!(d.squaredNorm() > 1e-28)) return 0;  // already there (to rounding)
  // Each incident face's orientation along the chord p + t d is linear in t:
  // det(p + t d, a, b) = g + t (d · (a x b)). Normalising the point only scales it by
  // 1 / |p + t d| >= 1, so keeping the linear value above the floor keeps the real one above it.
  double t = 1;
  for (std::size_t s = 0; s < count; ++s) {
    const auto& [a, b] = pairs[s];
    const Eigen::Vector3d n = S.row(a).transpose().cross(S.row(b).transpose());
    const double g = p.dot(n), dg = d.dot(n);
    if (dg < 0) {
      // A positive face may shrink to `shrink` times its value or to the floor, whichever is
      // smaller; a folded (or flat) face may not get worse at all.
      const double lower = g > 0 ? std::min(floor, shrink * g) : g;
      const double limit = std::max(0.0, (g - lower) / -dg);
      if (limit < t) {
        t = limit;
        if (blocking) *blocking = static_cast<std::int64_t>(s);
      }
    }
  }
  // Rounding in the bound and in the normalisation can still fold a face that was at its limit;
  // the exact predicate decides, and a failed move retreats (halving) a few times before giving up.
  for (int attempt = 0; attempt < 4 && t > 0; ++attempt, t *= 0.5) {
    const Eigen::Vector3d q = (p + t * d).normalized();
    bool accept = true;
    for (std::size_t s = 0; s < count && accept; ++s) {
      const auto& [a, b] = pairs[s];
      const Eigen::Vector3d pa = S.row(a).transpose(), pb = S.row(b).transpose();
      // Keep the edges at v shorter than kMaxEdgeCos allows (or no longer than they are): a face
      // with nearly antipodal corners has an ill-defined area, and the map would be useless there.
      if (q.dot(pa) < std::min(kMaxEdgeCos, p.dot(pa))) {
        accept = false;
      } else if (orient_sphere(point_of(p), point_of(pa), point_of(pb)) > 0) {
        accept = orient_sphere(point_of(q), point_of(pa), point_of(pb)) > 0;  // stays positive
      } else {
        const Eigen::Vector3d n = pa.cross(pb);
        accept = q.dot(n) >= p.dot(n);  // a folded face does not get worse
      }
    }
    if (accept) {
      if (q == p) return 0;
      S.row(v) = q.transpose();
      return t;
    }
  }
  return 0;
}

}  // namespace spheremorph::detail
