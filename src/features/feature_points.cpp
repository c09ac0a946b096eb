// feature_points.cpp: Definition 2 of the paper, the vertices where I has a local extremum, per
// region.
//
// "Local" needs a scale to mean anything on a fine mesh (a 1-ring extremum is often noise), so a
// vertex counts when it is the extremum of I among the vertices of its region within
// extremum_radius × √area along the mesh's edges. Maxima are the concave extrema; they must reach
// half the concavity threshold. Minima are the convex tips: on the hull I is 0 over whole
// patches, so among (nearly) equal values the vertex farthest from the mesh's centroid wins
// (I is compared in steps of 1e-4 √area). Each region keeps its strongest points of each kind:
// maxima by I, minima by distance from the centroid.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "features/steps.h"

namespace spheremorph::detail {
namespace {

/// The order of candidates: a vertex beats another when its key is larger.
struct Keys {
  const Eigen::VectorXd& intensity;
  const Eigen::VectorXd& from_centre;
  double step;
  /// Concave: larger I wins, then the lower index.
  std::tuple<double, std::int32_t> max_key(std::int32_t v) const { return {intensity[v], -v}; }
  /// Convex: smaller I (in steps) wins, then farther from the centroid, then the lower index.
  std::tuple<double, double, std::int32_t> min_key(std::int32_t v) const {
    return {-std::floor(intensity[v] / step), from_centre[v], -v};
  }
};

/// The vertices of v's region within `radius` of v along edges (Dijkstra), v included.
class Ball {
 public:
  explicit Ball(std::size_t n) : dist_(n, std::numeric_limits<double>::infinity()) {}
  template <typename Visit>
  bool all(const Mesh& mesh, const Surface& s, const Eigen::VectorXi& region, std::int32_t v,
           double radius, Visit visit) {
    using Item = std::pair<double, std::int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> todo;
    bool ok = true;
    dist_[static_cast<std::size_t>(v)] = 0;
    touched_.push_back(v);
    todo.emplace(0.0, v);
    while (!todo.empty() && ok) {
      const auto [d, u] = todo.top();
      todo.pop();
      if (d > dist_[static_cast<std::size_t>(u)]) continue;
      if (u != v && !visit(u)) ok = false;
      for (std::int32_t i = s.offset[u]; i < s.offset[u + 1]; ++i) {
        const std::int32_t w = s.neighbour[static_cast<std::size_t>(i)];
        if (region[w] != region[v]) continue;
        const double dw = d + (mesh.V.row(u) - mesh.V.row(w)).norm();
        if (dw > radius || dw >= dist_[static_cast<std::size_t>(w)]) continue;
        if (dist_[static_cast<std::size_t>(w)] == std::numeric_limits<double>::infinity()) {
          touched_.push_back(w);
        }
        dist_[static_cast<std::size_t>(w)] = dw;
        todo.emplace(dw, w);
      }
    }
    for (const std::int32_t u : touched_) {
      dist_[static_cast<std::size_t>(u)] = std::numeric_limits<double>::infinity();
    }
    touched_.clear();
    return ok;
  }

 private:
  std::vector<double> dist_;
  std::vector<std::int32_t> touched_;
};

}  // namespace

void feature_points(const Mesh& mesh, const Surface& s, const FeatureOptions& options,
                    Features& out) {
  const Eigen::MatrixX3d& V = mesh.V;
  const Eigen::VectorXd& I = out.concavity.intensity;
  const double root_area = std::sqrt(s.area);
  const Eigen::Vector3d centre =
      (V.transpose() * s.vertex_area) / std::max(s.vertex_area.sum(), 1e-300);
  Eigen::VectorXd from_centre(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    from_centre[v] = (V.row(v).transpose() - centre).norm();
  const Keys keys{I, from_centre, 1e-4 * root_area};
  const double min_max = 0.5 * options.concavity_threshold * root_area;
  const double radius = options.extremum_radius * root_area;

  std::vector<FeaturePoint> maxima, minima;
  Ball ball(static_cast<std::size_t>(V.rows()));
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(V.rows()); ++v) {
    bool ring_max = I[v] >= min_max, ring_min = true;
    for (std::int32_t i = s.offset[v]; i < s.offset[v + 1]; ++i) {
      const std::int32_t w = s.neighbour[static_cast<std::size_t>(i)];
      if (out.region[w] != out.region[v]) continue;
      if (keys.max_key(w) > keys.max_key(v)) ring_max = false;
      if (keys.min_key(w) > keys.min_key(v)) ring_min = false;
    }
    if (ring_max && ball.all(mesh, s, out.region, v, radius,
                             [&](std::int32_t u) { return keys.max_key(u) < keys.max_key(v); })) {
      maxima.push_back({v, out.region[v], true, I[v]});
    }
    if (ring_min && ball.all(mesh, s, out.region, v, radius,
                             [&](std::int32_t u) { return keys.min_key(u) < keys.min_key(v); })) {
      minima.push_back({v, out.region[v], false, I[v]});
    }
  }
  std::stable_sort(maxima.begin(), maxima.end(), [](const FeaturePoint& a, const FeaturePoint& b) {
    return std::tie(a.region, b.intensity) < std::tie(b.region, a.intensity);
  });
  std::stable_sort(minima.begin(), minima.end(), [&](const FeaturePoint& a, const FeaturePoint& b) {
    if (a.region != b.region) return a.region < b.region;
    return from_centre[a.vertex] > from_centre[b.vertex];
  });
  out.points.clear();
  std::size_t i = 0, j = 0;
  for (std::int32_t r = 0; r < static_cast<std::int32_t>(out.regions.size()); ++r) {
    for (int kept = 0; i < maxima.size() && maxima[i].region == r; ++i) {
      if (kept++ < options.max_points_per_region) out.points.push_back(maxima[i]);
    }
    for (int kept = 0; j < minima.size() && minima[j].region == r; ++j) {
      if (kept++ < options.max_points_per_region) out.points.push_back(minima[j]);
    }
  }
}

}  // namespace spheremorph::detail
