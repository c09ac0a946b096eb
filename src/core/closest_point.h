// closest_point.h: the point of a triangle nearest a point in space, with its barycentric
// coordinates; for pairs that pull B's vertices to points of A's surface rather than to A's
// vertices (features/feature_map.cpp).
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace spheremorph::detail {

struct TrianglePoint {
  Eigen::Vector3d point;
  /// Weights of the corners a, b, c: non-negative, summing to 1 up to rounding.
  Eigen::Vector3d barycentric;
};

/// The point of triangle abc nearest p. The nearest point lies in the region of the plane
/// nearest a corner, an edge or the interior; each region is told by the signs of the projections
/// of p's offsets from the corners on the edge directions, corners first, then edges, then the
/// interior. A degenerate triangle (a segment or a point) gives a point of its corners' hull.
inline TrianglePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const auto at = [&](double u, double v) {  // the point a + u·ab + v·ac
    return TrianglePoint{a + u * ab + v * ac, Eigen::Vector3d(std::max(0.0, 1 - u - v), u, v)};
  };
  const Eigen::Vector3d pa = p - a, pb = p - b, pc = p - c;
  const double ab_a = ab.dot(pa), ac_a = ac.dot(pa);  // along the edges from a
  if (ab_a <= 0 && ac_a <= 0) return at(0, 0);
  const double ab_b = ab.dot(pb), ac_b = ac.dot(pb);  // the same offsets from b
  if (ab_b >= 0 && ac_b <= ab_b) return at(1, 0);
  const double ab_c = ab.dot(pc), ac_c = ac.dot(pc);  // and from c
  if (ac_c >= 0 && ab_c <= ac_c) return at(0, 1);
  // The edges: p projects inside an edge and lies outside the triangle across it (the signed
  // area of the sub-triangle opposite the edge's far corner is not positive).
  const double area_c = ab_a * ac_b - ab_b * ac_a;  // weight of c, times twice the area
  if (area_c <= 0 && ab_a >= 0 && ab_b <= 0) return at(ab_a / (ab_a - ab_b), 0);
  const double area_b = ab_c * ac_a - ab_a * ac_c;  // weight of b
  if (area_b <= 0 && ac_a >= 0 && ac_c <= 0) return at(0, ac_a / (ac_a - ac_c));
  const double area_a = ab_b * ac_c - ab_c * ac_b;  // weight of a
  if (area_a <= 0 && ac_b - ab_b >= 0 && ab_c - ac_c >= 0) {
    const double t = (ac_b - ab_b) / ((ac_b - ab_b) + (ab_c - ac_c));  // from b towards c
    return at(1 - t, t);
  }
  const double sum = area_a + area_b + area_c;
  if (!(sum > 0)) return at(0, 0);
  return at(std::clamp(area_b / sum, 0.0, 1.0), std::clamp(area_c / sum, 0.0, 1.0));
}

}  // namespace spheremorph::detail
