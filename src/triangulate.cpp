// triangulate.cpp: one polygon into triangles, by a fan when convex and ear clipping otherwise,
// with exact orientation tests in the coordinate plane of the polygon's Newell normal.
#include "detail/triangulate.h"

#include <algorithm>
#include <cmath>

#include "spheremorph/predicates.h"

namespace spheremorph::detail {

namespace {

// At most this many start corners are tried before ear clipping gives up.
constexpr std::int32_t kMaxEarWalks = 16;

// The polygon projected to 2D, with the orientation sign of the projection.
class Projected {
 public:
  Projected(const std::vector<double>& u, const std::vector<double>& v, int sign)
      : u_(u), v_(v), sign_(sign) {}

  // +1 when corners i, j, k turn the way of the polygon, -1 the other way, 0 when collinear.
  int orient(std::int32_t i, std::int32_t j, std::int32_t k) const {
    return sign_ * orient2d(u_[i], v_[i], u_[j], v_[j], u_[k], v_[k]);
  }

 private:
  const std::vector<double>& u_;
  const std::vector<double>& v_;
  int sign_;
};

// A test of a new diagonal between two corners of the polygon (by corner number), or null.
using DiagonalTest = std::function<bool(std::int32_t, std::int32_t)>;

// True when the triangle (p, i, q) of the ring is an ear: strictly convex, and no other corner of
// the ring lies inside it or on its sides.
bool is_ear(const Projected& poly, const PolygonScratch& s, std::int32_t p, std::int32_t i,
            std::int32_t q) {
  if (poly.orient(p, i, q) <= 0) return false;
  for (std::int32_t r = s.next[q]; r != p; r = s.next[r]) {
    if (poly.orient(p, i, r) >= 0 && poly.orient(i, q, r) >= 0 && poly.orient(q, p, r) >= 0) {
      return false;
    }
  }
  return true;
}

// Ear clipping with the walk starting at corner `start`. Appends n - 2 triangles of corner
// numbers to `tris` and returns true, or returns false (tris then holds a partial result).
// Ears whose diagonal `allowed` rejects are skipped.
bool clip_ears(const Projected& poly, std::int32_t n, std::int32_t start, PolygonScratch& s,
               std::vector<std::array<std::int32_t, 3>>& tris, const DiagonalTest& allowed) {
  s.prev.resize(n);
  s.next.resize(n);
  for (std::int32_t i = 0; i < n; ++i) {
    s.prev[i] = i == 0 ? n - 1 : i - 1;
    s.next[i] = i + 1 == n ? 0 : i + 1;
  }
  std::int32_t remaining = n;
  std::int32_t cur = start;
  std::int32_t stalled = 0;  // corners tested since the last ear
  while (remaining > 3) {
    const std::int32_t p = s.prev[cur];
    const std::int32_t q = s.next[cur];
    if ((!allowed || allowed(p, q)) && is_ear(poly, s, p, cur, q)) {
      tris.push_back({p, cur, q});
      s.next[p] = q;
      s.prev[q] = p;
      --remaining;
      stalled = 0;
      cur = q;
    } else {
      cur = q;
      if (++stalled >= remaining) return false;
    }
  }
  const std::int32_t p = s.prev[cur];
  const std::int32_t q = s.next[cur];
  if (poly.orient(p, cur, q) <= 0) return false;
  tris.push_back({p, cur, q});
  return true;
}

}  // namespace

PolygonFailure triangulate_polygon(
    const std::vector<std::array<double, 3>>& positions, const std::int32_t* corners,
    std::int32_t n, std::vector<std::array<std::int32_t, 3>>& out, PolygonScratch& scratch,
    const std::function<bool(std::int32_t, std::int32_t)>& diagonal_ok) {
  const auto fan = [&] {
    for (std::int32_t k = 1; k + 1 < n; ++k)
      out.push_back({corners[0], corners[k], corners[k + 1]});
  };
  for (std::int32_t i = 0; i < n; ++i) {
    const auto& p = positions[corners[i]];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      fan();
      return PolygonFailure::None;
    }
  }
  if (n == 3) {
    fan();
    return PolygonFailure::None;
  }

  // Newell normal, relative to corner 0 for accuracy.
  const auto& o = positions[corners[0]];
  double normal[3] = {0, 0, 0};
  for (std::int32_t i = 0; i < n; ++i) {
    const auto& pa = positions[corners[i]];
    const auto& pb = positions[corners[i + 1 == n ? 0 : i + 1]];
    const double a[3] = {pa[0] - o[0], pa[1] - o[1], pa[2] - o[2]};
    const double b[3] = {pb[0] - o[0], pb[1] - o[1], pb[2] - o[2]};
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
  }
  if (!(std::fabs(normal[axis]) > 0)) return PolygonFailure::NoPlane;

  // Drop the dominant axis; (axis+1, axis+2) is right-handed about it.
  const int ua = (axis + 1) % 3;
  const int va = (axis + 2) % 3;
  scratch.u.resize(n);
  scratch.v.resize(n);
  for (std::int32_t i = 0; i < n; ++i) {
    scratch.u[i] = positions[corners[i]][ua];
    scratch.v[i] = positions[corners[i]][va];
  }
  const Projected poly(scratch.u, scratch.v, normal[axis] > 0 ? 1 : -1);

  bool convex = true;
  for (std::int32_t i = 0; i < n && convex; ++i) {
    convex = poly.orient(i == 0 ? n - 1 : i - 1, i, i + 1 == n ? 0 : i + 1) > 0;
  }
  for (std::int32_t k = 2; k + 1 < n && convex && diagonal_ok; ++k) {
    convex = diagonal_ok(corners[0], corners[k]);  // the fan's diagonals must be allowed
  }
  if (convex) {
    fan();
    return PolygonFailure::None;
  }

  std::vector<std::array<std::int32_t, 3>>& local = scratch.triangles;
  const std::int32_t walks = std::min(n, kMaxEarWalks);
  const DiagonalTest allowed = diagonal_ok ? DiagonalTest([&](std::int32_t p, std::int32_t q) {
    return diagonal_ok(corners[p], corners[q]);
  })
                                           : DiagonalTest();
  for (int pass = allowed ? 0 : 1; pass < 2; ++pass) {
    for (std::int32_t start = 0; start < walks; ++start) {
      local.clear();
      if (clip_ears(poly, n, start, scratch, local, pass == 0 ? allowed : DiagonalTest())) {
        for (const auto& t : local) out.push_back({corners[t[0]], corners[t[1]], corners[t[2]]});
        return PolygonFailure::None;
      }
    }
  }
  return PolygonFailure::NoEar;
}

}  // namespace spheremorph::detail
