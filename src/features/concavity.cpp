// concavity.cpp: Definition 1 of the paper, the distance of each vertex to the convex hull.
//
// The hull comes from Qhull (core/convex_hull.h). Every vertex of the mesh lies in the closed hull,
// and for a point p inside a convex polytope {x : n_k·x + o_k ≤ 0} the distance to its surface is
// exactly min_k −(n_k·p + o_k): the ball of that radius lies in every half-space, and the foot of
// the perpendicular on the nearest plane is a boundary point. Evaluating every facet for every
// vertex is O(#V·#H); instead the vertices are cut into blocks of nearby ones (sorted along a
// Morton curve) and, per block, only the facets that can be the nearest anywhere in the block's
// bounding ball are kept: with c the ball's centre and r its radius, facet k can win only when
// d_k(c) − r ≤ min_j d_j(c) + r.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/convex_hull.h"
#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/features/features.h"

namespace spheremorph {
namespace {

/// Interleaves the low 21 bits of x, y, z.
std::uint64_t morton(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint64_t a) {
    a &= 0x1fffff;
    a = (a | a << 32) & 0x1f00000000ffffULL;
    a = (a | a << 16) & 0x1f0000ff0000ffULL;
    a = (a | a << 8) & 0x100f00f00f00f00fULL;
    a = (a | a << 4) & 0x10c30c30c30c30c3ULL;
    a = (a | a << 2) & 0x1249249249249249ULL;
    return a;
  };
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

/// The vertices in Morton order of their positions (ties by index).
std::vector<std::int32_t> morton_order(const Eigen::MatrixX3d& V) {
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const double extent = std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  const double scale = double((1u << 21) - 1) / extent;
  std::vector<std::pair<std::uint64_t, std::int32_t>> keys(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    std::array<std::uint32_t, 3> q{};
    for (int k = 0; k < 3; ++k) q[k] = static_cast<std::uint32_t>((V(v, k) - lo[k]) * scale);
    keys[static_cast<std::size_t>(v)] = {morton(q[0], q[1], q[2]), static_cast<std::int32_t>(v)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::int32_t> order(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].second;
  return order;
}

constexpr std::size_t kBlock = 64;

}  // namespace

Concavity concavity_intensity(const Mesh& mesh) {
  const Eigen::MatrixX3d& V = mesh.V;
  if (V.rows() < 4) {
    throw Error(ErrorCode::InvalidArgument,
                "concavity needs at least 4 vertices, the mesh has " + std::to_string(V.rows()));
  }
  Concavity out;
  const auto t0 = detail::Clock::now();
  const detail::ConvexHull hull = detail::convex_hull(V);
  out.seconds_hull = detail::seconds_since(t0);
  out.hull_facets = static_cast<std::int64_t>(hull.planes.size());
  out.hull_vertices = static_cast<std::int64_t>(hull.vertices.size());

  const auto t1 = detail::Clock::now();
  out.intensity = Eigen::VectorXd::Zero(V.rows());
  const std::vector<std::int32_t> order = morton_order(V);
  const std::int64_t blocks = static_cast<std::int64_t>((order.size() + kBlock - 1) / kBlock);
  const auto depth = [&](const std::array<double, 4>& h, const Eigen::Vector3d& p) {
    return -(h[0] * p.x() + h[1] * p.y() + h[2] * p.z() + h[3]);
  };
#pragma omp parallel for schedule(dynamic, 16) if (blocks > 64)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * kBlock;
    const std::size_t end = std::min(order.size(), begin + kBlock);
    Eigen::Vector3d lo = V.row(order[begin]).transpose(), hi = lo;
    for (std::size_t i = begin; i < end; ++i) {
      lo = lo.cwiseMin(V.row(order[i]).transpose());
      hi = hi.cwiseMax(V.row(order[i]).transpose());
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    const double radius = 0.5 * (hi - lo).norm();
    double best_at_centre = std::numeric_limits<double>::infinity();
    for (const auto& h : hull.planes) best_at_centre = std::min(best_at_centre, depth(h, centre));
    std::vector<const std::array<double, 4>*> near;
    for (const auto& h : hull.planes) {
      if (depth(h, centre) - radius <= best_at_centre + radius) near.push_back(&h);
    }
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d p = V.row(order[i]).transpose();
      double d = std::numeric_limits<double>::infinity();
      for (const auto* h : near) d = std::min(d, depth(*h, p));
      out.intensity[order[i]] = std::max(d, 0.0);
    }
  }
  for (const std::int32_t v : hull.vertices) out.intensity[v] = 0;
  out.seconds_distance = detail::seconds_since(t1);
  return out;
}

}  // namespace spheremorph
