// face_pair.cpp: the exact decision of face_pair.h.
//
// Two layers. The lower one decides whether two closed simplices (a point, a segment with distinct
// ends, a triangle of non-zero area) meet, from the signs of orient3d / orient2d / collinear only.
// The upper one removes what the faces share. With C their common corner positions, the
// intersection Q of the two faces is convex and contains C, so:
// - |C| = 1, the point p: Q holds a point x != p iff it holds the whole segment px, and following
//   the ray from p through x to where Q ends reaches the "far side" of one face (the points of the
//   face where a ray from p leaves it) inside the other face. The far side of a triangle p, a, b is
//   its edge ab; of a segment it is its end away from p, or both ends when p lies between them.
//   So Q != {p} iff the far side of one face meets the other face: a test between simplices that
//   do not contain p, where plain touching is meaningful again.
// - |C| = 2, p and q: a triangle with the edge pq meets the line pq in that edge only, so Q leaves
//   the segment pq only when both faces are triangles in one plane on the same side of pq (a fold),
//   or both are segments along the line reaching past p, or past q, together.
// - |C| = 3: the faces are the same point set, counted when it has an interior.
#include "morph/face_pair.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace spheremorph::detail {
namespace {

bool same_point(const Point3& a, const Point3& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/// orient2d of a, b, c projected along axis k (coordinate k dropped).
int orient2d_along(int k, const Point3& a, const Point3& b, const Point3& c) {
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  return orient2d(a[i], a[j], b[i], b[j], c[i], c[j]);
}

/// An axis along which the projection of the plane through a, b, c is one to one, and the
/// orientation of a, b, c seen along it; sign 0 when they are collinear.
struct Projection {
  int axis = 0;
  int sign = 0;
};
Projection projection_of(const Point3& a, const Point3& b, const Point3& c) {
  // First the axis of the largest component of the rounded normal: its projection shows the
  // triangle least distorted, so the projected tests below separate most often. Any axis with a
  // non-zero exact orientation is one to one on the plane, so the rounding only picks the order.
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double n[3] = {std::abs(uy * vz - uz * vy), std::abs(uz * vx - ux * vz),
                       std::abs(ux * vy - uy * vx)};
  const int first = n[0] >= n[1] ? (n[0] >= n[2] ? 0 : 2) : (n[1] >= n[2] ? 1 : 2);
  for (int i = 0; i < 3; ++i) {
    const int k = (first + i) % 3;
    const int s = orient2d_along(k, a, b, c);
    if (s != 0) return {k, s};
  }
  return {};  // collinear: every 2 x 2 minor of the normal is 0
}

/// x on the closed segment [u, v] (u == v allowed): collinear and inside the segment's box, which
/// on the line through u and v is the segment itself.
bool on_segment(const Point3& x, const Point3& u, const Point3& v) {
  for (int i = 0; i < 3; ++i) {
    if (x[i] < std::min(u[i], v[i]) || x[i] > std::max(u[i], v[i])) return false;
  }
  return collinear(u, v, x);
}

/// x, in the plane of the triangle a, b, c (not collinear), lies in the closed triangle; pr is
/// projection_of(a, b, c).
bool in_triangle_in_plane(const Point3& x, const Point3& a, const Point3& b, const Point3& c,
                          const Projection& pr) {
  return orient2d_along(pr.axis, a, b, x) != -pr.sign &&
         orient2d_along(pr.axis, b, c, x) != -pr.sign &&
         orient2d_along(pr.axis, c, a, x) != -pr.sign;
}

/// x in the closed triangle a, b, c (not collinear).
bool in_triangle(const Point3& x, const Point3& a, const Point3& b, const Point3& c) {
  return orient3d(a, b, c, x) == 0 && in_triangle_in_plane(x, a, b, c, projection_of(a, b, c));
}

/// The closed segments [u, v] and [w, z] (u != v, w != z), known to lie in one plane, meet.
bool segments_meet_in_plane(const Point3& u, const Point3& v, const Point3& w, const Point3& z) {
  const bool w_on_line = collinear(u, v, w), z_on_line = collinear(u, v, z);
  if (w_on_line && z_on_line) {
    // One line: two intervals meet iff an end of one lies in the other.
    return on_segment(w, u, v) || on_segment(z, u, v) || on_segment(u, w, z);
  }
  // One plane, and a projection that is one to one on it, where the 2D test is exact.
  const Projection pr = w_on_line ? projection_of(u, v, z) : projection_of(u, v, w);
  const int k = pr.axis;
  const int o1 = orient2d_along(k, u, v, w), o2 = orient2d_along(k, u, v, z);
  const int o3 = orient2d_along(k, w, z, u), o4 = orient2d_along(k, w, z, v);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_segment(w, u, v)) || (o2 == 0 && on_segment(z, u, v)) ||
         (o3 == 0 && on_segment(u, w, z)) || (o4 == 0 && on_segment(v, w, z));
}

/// The closed segments [u, v] and [w, z] (u != v, w != z) meet.
bool segments_meet(const Point3& u, const Point3& v, const Point3& w, const Point3& z) {
  return orient3d(u, v, w, z) == 0 && segments_meet_in_plane(u, v, w, z);
}

/// The closed segment [u, v] (u != v) meets the closed triangle a, b, c (not collinear).
bool segment_meets_triangle(const Point3& u, const Point3& v, const Point3& a, const Point3& b,
                            const Point3& c) {
  const int su = orient3d(a, b, c, u), sv = orient3d(a, b, c, v);
  if (su == sv && su != 0) return false;
  if (su == 0 && sv == 0) {
    // In the plane: the segment meets the triangle iff an end lies in it or it meets an edge.
    const Projection pr = projection_of(a, b, c);
    return in_triangle_in_plane(u, a, b, c, pr) || in_triangle_in_plane(v, a, b, c, pr) ||
           segments_meet_in_plane(u, v, a, b) || segments_meet_in_plane(u, v, b, c) ||
           segments_meet_in_plane(u, v, c, a);
  }
  // The line uv crosses the plane once, at a point of the segment; it is in the triangle iff the
  // line passes no edge on the wrong side (zeros: through an edge or a corner).
  const int e1 = orient3d(u, v, a, b), e2 = orient3d(u, v, b, c), e3 = orient3d(u, v, c, a);
  const bool positive = e1 > 0 || e2 > 0 || e3 > 0, negative = e1 < 0 || e2 < 0 || e3 < 0;
  return !(positive && negative);
}

/// The three corners of s strictly on one side of the plane through the triangle t.
bool strictly_one_side(const std::array<Point3, 3>& t, const std::array<Point3, 3>& s) {
  const int o0 = orient3d(t[0], t[1], t[2], s[0]);
  if (o0 == 0) return false;
  return orient3d(t[0], t[1], t[2], s[1]) == o0 && orient3d(t[0], t[1], t[2], s[2]) == o0;
}

/// A closed point set of a face: `size` distinct points spanning a point (1), a segment (2) or a
/// triangle of non-zero area (3).
struct Simplex {
  std::array<Point3, 3> p{};
  int size = 0;
};

/// The simplex spanned by `n` distinct points (1 to 3): three collinear points span the segment
/// between the two that the third lies between.
Simplex simplex_of(const Point3* points, int n) {
  Simplex s;
  s.size = n;
  std::copy(points, points + n, s.p.begin());
  if (n == 3 && collinear(s.p[0], s.p[1], s.p[2])) {
    s.size = 2;
    if (on_segment(s.p[0], s.p[1], s.p[2])) {
      s.p[0] = s.p[2];
    } else if (on_segment(s.p[1], s.p[0], s.p[2])) {
      s.p[1] = s.p[2];
    }
  }
  return s;
}

/// Every point of s strictly on the side `side` (+1 or -1) of the line uv seen along `axis`.
bool strictly_on_side(int axis, const Point3& u, const Point3& v, const Simplex& s, int side) {
  for (int i = 0; i < s.size; ++i) {
    if (orient2d_along(axis, u, v, s.p[static_cast<std::size_t>(i)]) != side) return false;
  }
  return true;
}

/// A line of the projection along `axis` through an edge of x (or along x, a segment) has x on
/// one closed side and y strictly on the other. Then the projections are apart, and so are x and
/// y. A cheap sufficient test, exact in both answers it gives: "apart" is proved, "maybe" is
/// settled by the 3D tests. It spares those for faces in one plane (flat regions, the pieces of a
/// face of A at t = 0), where every orient3d is exactly 0 and costs the exact stage.
bool apart_along(int axis, const Simplex& x, const Simplex& y) {
  if (x.size == 2) {
    return strictly_on_side(axis, x.p[0], x.p[1], y, 1) ||
           strictly_on_side(axis, x.p[0], x.p[1], y, -1);
  }
  if (x.size != 3) return false;
  const int s = orient2d_along(axis, x.p[0], x.p[1], x.p[2]);
  if (s == 0) return false;
  for (int i = 0; i < 3; ++i) {
    if (strictly_on_side(axis, x.p[static_cast<std::size_t>(i)],
                         x.p[static_cast<std::size_t>((i + 1) % 3)], y, -s)) {
      return true;
    }
  }
  return false;
}

bool simplices_meet(const Simplex& x, const Simplex& y) {
  if (x.size > y.size) return simplices_meet(y, x);
  if (y.size == 3) {
    const int axis = projection_of(y.p[0], y.p[1], y.p[2]).axis;
    if (apart_along(axis, y, x) || apart_along(axis, x, y)) return false;
  }
  const auto& a = x.p;
  const auto& b = y.p;
  switch (x.size * 3 + y.size) {
    case 4:  // point, point
      return same_point(a[0], b[0]);
    case 5:  // point, segment
      return on_segment(a[0], b[0], b[1]);
    case 6:  // point, triangle
      return in_triangle(a[0], b[0], b[1], b[2]);
    case 8:  // segment, segment
      return segments_meet(a[0], a[1], b[0], b[1]);
    case 9:  // segment, triangle
      return segment_meets_triangle(a[0], a[1], b[0], b[1], b[2]);
    default:  // triangle, triangle: if they meet, an edge of one meets the other (their
              // intersection is convex; a point of it and a point of one outside the other join
              // through the other's boundary, or one triangle lies in the other)
      if (strictly_one_side(a, b) || strictly_one_side(b, a)) return false;
      for (int i = 0; i < 3; ++i) {
        if (segment_meets_triangle(a[i], a[(i + 1) % 3], b[0], b[1], b[2]) ||
            segment_meets_triangle(b[i], b[(i + 1) % 3], a[0], a[1], a[2])) {
          return true;
        }
      }
      return false;
  }
}

/// The distinct corner positions of a face (first appearances, in corner order).
struct Distinct {
  std::array<Point3, 3> p{};
  int n = 0;
  explicit Distinct(const FaceCorners& f) {
    for (const Point3& x : f) {
      if (std::none_of(p.begin(), p.begin() + n, [&](const Point3& y) { return same_point(x, y); }))
        p[static_cast<std::size_t>(n++)] = x;
    }
  }
  bool has(const Point3& x) const {
    return std::any_of(p.begin(), p.begin() + n, [&](const Point3& y) { return same_point(x, y); });
  }
};

/// The far side from p of the face with corners p and `others` (distinct, not p; 0 to 2 of them)
/// meets the face `other`.
bool far_side_meets(const Point3& p, const Point3* others, int n, const Simplex& other) {
  if (n == 0) return false;
  if (n == 1) return simplices_meet(simplex_of(others, 1), other);
  if (on_segment(p, others[0], others[1])) {
    return simplices_meet(simplex_of(others, 1), other) ||
           simplices_meet(simplex_of(others + 1, 1), other);
  }
  return simplices_meet(simplex_of(others, 2), other);
}

/// For two triangles p, a, b and p, c, d: a line of the projection along the best axis of the
/// first through p and a corner has one triangle on one closed side and the other's own corners
/// strictly on the other side. Then the projections meet only at p, and since the projection is
/// one to one on the first triangle's plane, so do the triangles (the same cheap, exact test as
/// apart_along, for the faces around a vertex).
bool apart_at_corner(const Point3& p, const std::array<Point3, 3>& f,
                     const std::array<Point3, 3>& g) {
  const Projection pr = projection_of(p, f[0], f[1]);
  const int k = pr.axis;
  const auto beyond = [&](const Point3& e, const std::array<Point3, 3>& other, int side) {
    return orient2d_along(k, p, e, other[0]) == -side && orient2d_along(k, p, e, other[1]) == -side;
  };
  if (beyond(f[0], g, orient2d_along(k, p, f[0], f[1])) ||
      beyond(f[1], g, orient2d_along(k, p, f[1], f[0]))) {
    return true;
  }
  const int sg = orient2d_along(k, p, g[0], g[1]);
  return sg != 0 && (beyond(g[0], f, sg) || beyond(g[1], f, -sg));
}

}  // namespace

bool faces_meet(const FaceCorners& f, const FaceCorners& g) {
  const Distinct df(f), dg(g);
  // Split each face's positions into the common ones and its own.
  std::array<Point3, 3> common{}, own_f{}, own_g{};
  int nc = 0, nf = 0, ng = 0;
  for (int i = 0; i < df.n; ++i) {
    const Point3& x = df.p[static_cast<std::size_t>(i)];
    if (dg.has(x)) {
      common[static_cast<std::size_t>(nc++)] = x;
    } else {
      own_f[static_cast<std::size_t>(nf++)] = x;
    }
  }
  for (int i = 0; i < dg.n; ++i) {
    const Point3& x = dg.p[static_cast<std::size_t>(i)];
    if (!df.has(x)) own_g[static_cast<std::size_t>(ng++)] = x;
  }
  const Simplex sf = simplex_of(df.p.data(), df.n), sg = simplex_of(dg.p.data(), dg.n);

  if (nc == 0) return simplices_meet(sf, sg);
  if (nc == 1) {
    if (sf.size == 3 && sg.size == 3 && apart_at_corner(common[0], own_f, own_g)) return false;
    return far_side_meets(common[0], own_f.data(), nf, sg) ||
           far_side_meets(common[0], own_g.data(), ng, sf);
  }
  if (nc == 3) return sf.size == 3;

  // Two common corners p, q: each face is the segment pq (nothing to count), a triangle with the
  // edge pq, or a segment along the line pq reaching past p or q.
  if (nf == 0 || ng == 0) return false;
  const Point3 &p = common[0], &q = common[1], &a = own_f[0], &c = own_g[0];
  // (projection_of rather than collinear: it tries the telling axis first, so a face parallel to
  // a coordinate axis does not send an exactly-zero orient2d to the exact stage.)
  const Projection pr = projection_of(p, q, a);
  const bool f_flat = pr.sign == 0, g_flat = projection_of(p, q, c).sign == 0;
  if (f_flat != g_flat) return false;  // the triangle meets the line pq in the segment pq only
  if (!f_flat) {
    // Two triangles on the edge pq: a fold iff coplanar with a and c on the same side of pq. In
    // a projection one to one on the first's plane, sides are kept when they are coplanar, and c
    // projected onto the line pq means they are not: only "same side" needs orient3d.
    return orient2d_along(pr.axis, p, q, c) == pr.sign && orient3d(p, q, a, c) == 0;
  }
  // Two segments on one line, each holding [p, q]: they overlap past it iff they reach past the
  // same end, that is iff the own end of one lies on the other (and not within [p, q]).
  if (on_segment(a, p, q) || on_segment(c, p, q)) return false;
  return on_segment(a, sg.p[0], sg.p[1]) || on_segment(c, sf.p[0], sf.p[1]);
}

}  // namespace spheremorph::detail
