// triangulate.cpp: one polygon into triangles, by a fan when convex and ear clipping otherwise,
// with exact orientation tests in the coordinate plane of the polygon's Newell normal. The ear
// test looks only at blocking corners near the ear, found in a uniform grid (see triangulate.h).
#include "prepare/triangulate.h"

#include <algorithm>
#include <cmath>

#include "spheremorph/core/predicates.h"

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

// Per-corner flags in PolygonScratch::flags.
constexpr std::uint8_t kClipped = 1;  // no longer in the ring
constexpr std::uint8_t kReflex = 2;   // not strictly convex in the current ring
constexpr std::uint8_t kShared = 4;   // another corner has the same projected position

// A uniform grid over the bounding box of the projected corners, about one corner per cell, that
// lists every corner; the ear test asks it for the corners in a triangle's bounding box. Cells
// only filter: the containment test itself is exact, and a corner is found whenever it lies in
// the box (cell numbers are clamped, and monotone in the coordinates).
class CornerGrid {
 public:
  // Fills scratch.cell_start / cell_corner for the n corners of scratch.u, scratch.v.
  CornerGrid(PolygonScratch& s, std::int32_t n) : s_(s) {
    u0_ = *std::min_element(s.u.begin(), s.u.begin() + n);
    v0_ = *std::min_element(s.v.begin(), s.v.begin() + n);
    const double du = *std::max_element(s.u.begin(), s.u.begin() + n) - u0_;
    const double dv = *std::max_element(s.v.begin(), s.v.begin() + n) - v0_;
    // Square-ish cells, about n of them; a side of zero extent gets one row or column.
    const double cells = static_cast<double>(n);
    double cu = 1, cv = 1;
    if (du > 0 && dv > 0) {
      cu = std::sqrt(cells * du / dv);
      cv = std::sqrt(cells * dv / du);
    } else if (du > 0) {
      cu = cells;
    } else if (dv > 0) {
      cv = cells;
    }
    const double most = 2.0 * cells;  // keeps each count finite and the grid O(n)
    cols_ = static_cast<std::int32_t>(std::clamp(std::ceil(cu), 1.0, most));
    rows_ = static_cast<std::int32_t>(std::clamp(std::ceil(cv), 1.0, std::max(1.0, most / cols_)));
    su_ = du > 0 ? cols_ / du : 0;
    sv_ = dv > 0 ? rows_ / dv : 0;
    if (!std::isfinite(su_)) su_ = 0;  // an extent so small that its inverse overflows
    if (!std::isfinite(sv_)) sv_ = 0;
    s.cell_start.assign(static_cast<std::size_t>(cols_) * rows_ + 1, 0);
    for (std::int32_t i = 0; i < n; ++i) ++s.cell_start[cell(i) + 1];
    for (std::size_t k = 1; k < s.cell_start.size(); ++k) s.cell_start[k] += s.cell_start[k - 1];
    s.cell_corner.resize(n);
    std::vector<std::int32_t>& fill = s.prev;  // reused: clip_ears initialises it afterwards
    fill.assign(s.cell_start.begin(), s.cell_start.end() - 1);
    for (std::int32_t i = 0; i < n; ++i) s.cell_corner[fill[cell(i)]++] = i;
  }

  // Calls visit(r) for every corner r whose cell meets the bounding box of corners a, b, c, until
  // visit returns false; returns false when it did.
  template <class Visit>
  bool each_near(std::int32_t a, std::int32_t b, std::int32_t c, Visit visit) const {
    const std::int32_t c0 = col(std::min({s_.u[a], s_.u[b], s_.u[c]}));
    const std::int32_t c1 = col(std::max({s_.u[a], s_.u[b], s_.u[c]}));
    const std::int32_t r0 = row(std::min({s_.v[a], s_.v[b], s_.v[c]}));
    const std::int32_t r1 = row(std::max({s_.v[a], s_.v[b], s_.v[c]}));
    for (std::int32_t r = r0; r <= r1; ++r) {
      const std::size_t first = static_cast<std::size_t>(r) * cols_ + c0;
      const std::int32_t* begin = s_.cell_corner.data() + s_.cell_start[first];
      const std::int32_t* end = s_.cell_corner.data() + s_.cell_start[first + (c1 - c0) + 1];
      for (const std::int32_t* k = begin; k < end; ++k) {  // cells c0..c1 of a row are adjacent
        if (!visit(*k)) return false;
      }
    }
    return true;
  }

 private:
  std::int32_t col(double u) const { return clamp_cell((u - u0_) * su_, cols_); }
  std::int32_t row(double v) const { return clamp_cell((v - v0_) * sv_, rows_); }
  static std::int32_t clamp_cell(double t, std::int32_t count) {
    if (!(t > 0)) return 0;  // also NaN
    return t >= count ? count - 1 : static_cast<std::int32_t>(t);
  }
  std::size_t cell(std::int32_t i) const {
    return static_cast<std::size_t>(row(s_.v[i])) * cols_ + col(s_.u[i]);
  }

  const PolygonScratch& s_;
  double u0_ = 0, v0_ = 0, su_ = 0, sv_ = 0;
  std::int32_t cols_ = 1, rows_ = 1;
};

// Marks the corners whose projected position another corner shares (kShared), clearing the other
// flags. O(n log n).
void mark_shared(PolygonScratch& s, std::int32_t n) {
  s.flags.assign(n, 0);
  std::vector<std::int32_t>& order = s.next;  // reused: clip_ears initialises it afterwards
  order.resize(n);
  for (std::int32_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&s](std::int32_t a, std::int32_t b) {
    return s.u[a] < s.u[b] || (s.u[a] == s.u[b] && s.v[a] < s.v[b]);
  });
  for (std::int32_t k = 1; k < n; ++k) {
    const std::int32_t a = order[k - 1], b = order[k];
    if (s.u[a] == s.u[b] && s.v[a] == s.v[b]) {
      s.flags[a] |= kShared;
      s.flags[b] |= kShared;
    }
  }
}

// Sets or clears kReflex for corner i of the ring.
void update_reflex(const Projected& poly, PolygonScratch& s, std::int32_t i) {
  if (poly.orient(s.prev[i], i, s.next[i]) > 0) {
    s.flags[i] &= static_cast<std::uint8_t>(~kReflex);
  } else {
    s.flags[i] |= kReflex;
  }
}

// True when the triangle (p, i, q) of the ring is an ear: strictly convex, and no blocking corner
// of the ring (not strictly convex, or at a shared position) lies inside it or on its sides.
// For a simple polygon this is the classical test against every corner: a corner inside an ear
// candidate implies a reflex one inside it.
bool is_ear(const Projected& poly, const PolygonScratch& s, const CornerGrid& grid, std::int32_t p,
            std::int32_t i, std::int32_t q) {
  if (poly.orient(p, i, q) <= 0) return false;
  return grid.each_near(p, i, q, [&](std::int32_t r) {
    const std::uint8_t f = s.flags[r];
    if ((f & kClipped) || !(f & (kReflex | kShared)) || r == p || r == i || r == q) return true;
    return !(poly.orient(p, i, r) >= 0 && poly.orient(i, q, r) >= 0 && poly.orient(q, p, r) >= 0);
  });
}

// Ear clipping with the walk starting at corner `start`. Appends n - 2 triangles of corner
// numbers to `tris` and returns true, or returns false (tris then holds a partial result).
// Ears whose diagonal `allowed` rejects are skipped.
bool clip_ears(const Projected& poly, const CornerGrid& grid, std::int32_t n, std::int32_t start,
               PolygonScratch& s, std::vector<std::array<std::int32_t, 3>>& tris,
               const DiagonalTest& allowed) {
  s.prev.resize(n);
  s.next.resize(n);
  for (std::int32_t i = 0; i < n; ++i) {
    s.prev[i] = i == 0 ? n - 1 : i - 1;
    s.next[i] = i + 1 == n ? 0 : i + 1;
    s.flags[i] &= kShared;
  }
  for (std::int32_t i = 0; i < n; ++i) update_reflex(poly, s, i);
  std::int32_t remaining = n;
  std::int32_t cur = start;
  std::int32_t stalled = 0;  // corners tested since the last ear
  while (remaining > 3) {
    const std::int32_t p = s.prev[cur];
    const std::int32_t q = s.next[cur];
    if ((!allowed || allowed(p, q)) && is_ear(poly, s, grid, p, cur, q)) {
      tris.push_back({p, cur, q});
      s.next[p] = q;
      s.prev[q] = p;
      s.flags[cur] |= kClipped;
      update_reflex(poly, s, p);
      update_reflex(poly, s, q);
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

  mark_shared(scratch, n);
  const CornerGrid grid(scratch, n);
  std::vector<std::array<std::int32_t, 3>>& local = scratch.triangles;
  const std::int32_t walks = std::min(n, kMaxEarWalks);
  const DiagonalTest allowed = diagonal_ok ? DiagonalTest([&](std::int32_t p, std::int32_t q) {
    return diagonal_ok(corners[p], corners[q]);
  })
                                           : DiagonalTest();
  for (int pass = allowed ? 0 : 1; pass < 2; ++pass) {
    for (std::int32_t start = 0; start < walks; ++start) {
      local.clear();
      if (clip_ears(poly, grid, n, start, scratch, local, pass == 0 ? allowed : DiagonalTest())) {
        for (const auto& t : local) out.push_back({corners[t[0]], corners[t[1]], corners[t[2]]});
        return PolygonFailure::None;
      }
    }
  }
  return PolygonFailure::NoEar;
}

}  // namespace spheremorph::detail
