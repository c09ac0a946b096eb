// correspondence.cpp: alignment of B onto A from the top nodes of the region graphs, then the
// region and feature-point pairs (correspondence.h).
#include "spheremorph/features/correspondence.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>

#include "core/nearest.h"
#include "core/stopwatch.h"
#include "features/geometry.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {

Eigen::MatrixX3d Similarity::apply(const Eigen::MatrixX3d& P) const {
  return ((P * rotation.transpose()) * scale).rowwise() + translation.transpose();
}

namespace {

constexpr int kSamples = 256;

/// Up to kSamples vertices, evenly spaced in index.
Eigen::MatrixX3d samples(const Mesh& m) {
  const std::vector<Eigen::Index> rows = detail::sample_rows(m.V.rows(), kSamples);
  Eigen::MatrixX3d S(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    S.row(static_cast<Eigen::Index>(i)) = m.V.row(rows[i]);
  return S;
}

/// Regions in the order of the top-node choice: degree, then area, then id.
std::vector<std::int32_t> by_degree(const Features& f) {
  std::vector<std::int32_t> order(f.regions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t x, std::int32_t y) {
    const FeatureRegion &a = f.regions[static_cast<std::size_t>(x)],
                        &b = f.regions[static_cast<std::size_t>(y)];
    return std::tie(b.degree, b.area_share) < std::tie(a.degree, a.area_share);
  });
  return order;
}

}  // namespace

Correspondence match_features(const Mesh& a, const Features& fa, const Mesh& b, const Features& fb,
                              const CorrespondenceOptions& options) {
  if (options.max_candidates < 3 || !(options.max_region_distance >= 0) ||
      !(options.max_point_distance >= 0)) {
    throw Error(ErrorCode::InvalidArgument,
                "correspondence options: max_candidates must be >= 3 and the distances >= 0");
  }
  if (fa.region.size() != a.V.rows() || fb.region.size() != b.V.rows() || fa.regions.empty() ||
      fb.regions.empty()) {
    throw Error(ErrorCode::InvalidArgument, "match_features: the features are not of these meshes");
  }
  const auto t0 = detail::Clock::now();
  Correspondence out;
  const double root_a = std::sqrt(fa.area);
  const Eigen::MatrixX3d sample_a = samples(a), sample_b = samples(b);
  const detail::NearestRows near_a(sample_a);
  const double area_ratio = fb.area / fa.area;

  auto score_of = [&](const Similarity& T, double residual) {
    const Eigen::MatrixX3d moved = T.apply(sample_b);
    const double chamfer = 0.5 * (detail::mean_nearest_distance(moved, near_a, moved.rows()) +
                                  detail::mean_nearest_distance(sample_a, moved, sample_a.rows()));
    const double area_term = std::abs(std::log(T.scale * T.scale * area_ratio));
    return (residual + chamfer / root_a) * (1 + area_term);
  };

  const std::vector<std::int32_t> order_a = by_degree(fa), order_b = by_degree(fb);
  double best = std::numeric_limits<double>::infinity();
  if (fa.regions.size() >= 3 && fb.regions.size() >= 3) {
    const std::vector<std::int32_t> top(order_a.begin(), order_a.begin() + 3);
    const int third = fb.regions[static_cast<std::size_t>(order_b[2])].degree;
    std::vector<std::int32_t> cand;
    for (const std::int32_t r : order_b) {
      if (fb.regions[static_cast<std::size_t>(r)].degree < third ||
          static_cast<int>(cand.size()) == options.max_candidates) {
        break;
      }
      cand.push_back(r);
    }
    Eigen::Matrix3Xd dst(3, 3), src(3, 3);
    for (int k = 0; k < 3; ++k) dst.col(k) = fa.regions[static_cast<std::size_t>(top[k])].centroid;
    const std::size_t n = cand.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        for (std::size_t k = 0; k < n; ++k) {
          if (i == j || j == k || i == k) continue;
          const std::int32_t pick[3] = {cand[i], cand[j], cand[k]};
          for (int m = 0; m < 3; ++m)
            src.col(m) = fb.regions[static_cast<std::size_t>(pick[m])].centroid;
          const Similarity T = detail::similarity_of(src, dst);
          if (!std::isfinite(T.scale) || !(T.scale > 0)) continue;
          double sq = 0;
          for (int m = 0; m < 3; ++m)
            sq += (T.apply(Eigen::Vector3d(src.col(m))) - dst.col(m)).squaredNorm();
          const double residual = std::sqrt(sq / 3) / root_a;
          const double score = score_of(T, residual);
          ++out.candidates;
          if (score < best) {
            best = score;
            out.b_to_a = T;
            out.residual = residual;
            out.top_a = top;
            out.top_b = {pick[0], pick[1], pick[2]};
          }
        }
      }
    }
  }
  if (!std::isfinite(best)) {
    // Moments: centroids, principal axes in the four proper sign choices.
    out.by_moments = true;
    const detail::Moments ma = detail::moments(a), mb = detail::moments(b);
    const double signs[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    for (const auto& sg : signs) {
      Similarity T;
      T.scale = std::sqrt(fa.area / fb.area);
      T.rotation =
          ma.axes * Eigen::Vector3d(sg[0], sg[1], sg[2]).asDiagonal() * mb.axes.transpose();
      T.translation = ma.centre - T.scale * (T.rotation * mb.centre);
      const double score = score_of(T, 0);
      ++out.candidates;
      if (score < best) {
        best = score;
        out.b_to_a = T;
      }
    }
    out.top_a = {order_a[0]};
    out.top_b = {order_b[0]};
  }
  out.score = best;
  const Similarity& T = out.b_to_a;

  // Region pairs: the top nodes, then eq. 6 × (1 + |degree difference|), greedy, one to one.
  std::vector<bool> used_a(fa.regions.size(), false), used_b(fb.regions.size(), false);
  for (std::size_t k = 0; k < out.top_a.size(); ++k) {
    out.regions.push_back({out.top_a[k], out.top_b[k], 0.0, true});
    used_a[static_cast<std::size_t>(out.top_a[k])] =
        used_b[static_cast<std::size_t>(out.top_b[k])] = true;
  }
  std::vector<std::tuple<double, std::int32_t, std::int32_t>> costs;
  for (std::size_t i = 0; i < fa.regions.size(); ++i) {
    if (used_a[i]) continue;
    const FeatureRegion& ra = fa.regions[i];
    for (std::size_t j = 0; j < fb.regions.size(); ++j) {
      if (used_b[j]) continue;
      const FeatureRegion& rb = fb.regions[j];
      const double d = (ra.centroid - T.apply(rb.centroid)).norm() / root_a;
      if (d > options.max_region_distance) continue;
      const double area_a = ra.area_share * fa.area;
      const double area_b = rb.area_share * fb.area * T.scale * T.scale;
      const double ratio = std::max(area_a, area_b) / std::max(std::min(area_a, area_b), 1e-300);
      const double cost = d * ratio * (1 + std::abs(ra.degree - rb.degree));
      costs.emplace_back(cost, static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  }
  std::sort(costs.begin(), costs.end());
  for (const auto& [cost, i, j] : costs) {
    if (used_a[static_cast<std::size_t>(i)] || used_b[static_cast<std::size_t>(j)]) continue;
    used_a[static_cast<std::size_t>(i)] = used_b[static_cast<std::size_t>(j)] = true;
    out.regions.push_back({i, j, cost, false});
  }

  // Point pairs: mutual nearest of the same kind within each region pair.
  for (std::size_t r = 0; r < out.regions.size(); ++r) {
    const RegionPair& rp = out.regions[r];
    for (const bool kind : {true, false}) {
      std::vector<std::int32_t> pa, pb;
      for (const FeaturePoint& p : fa.points) {
        if (p.region == rp.a && p.maximum == kind) pa.push_back(p.vertex);
      }
      for (const FeaturePoint& p : fb.points) {
        if (p.region == rp.b && p.maximum == kind) pb.push_back(p.vertex);
      }
      std::vector<Eigen::Vector3d> moved;
      for (const std::int32_t v : pb) moved.push_back(T.apply(Eigen::Vector3d(b.V.row(v))));
      auto nearest_b = [&](const Eigen::Vector3d& p) {
        std::size_t best_j = 0;
        for (std::size_t j = 1; j < moved.size(); ++j) {
          if ((moved[j] - p).squaredNorm() < (moved[best_j] - p).squaredNorm()) best_j = j;
        }
        return best_j;
      };
      for (std::size_t i = 0; i < pa.size() && !moved.empty(); ++i) {
        const Eigen::Vector3d p = a.V.row(pa[i]);
        const std::size_t j = nearest_b(p);
        std::size_t back = 0;
        for (std::size_t k = 1; k < pa.size(); ++k) {
          if ((Eigen::Vector3d(a.V.row(pa[k])) - moved[j]).squaredNorm() <
              (Eigen::Vector3d(a.V.row(pa[back])) - moved[j]).squaredNorm()) {
            back = k;
          }
        }
        const double d = (moved[j] - p).norm() / root_a;
        if (back == i && d <= options.max_point_distance) {
          out.points.push_back({pa[i], pb[j], static_cast<std::int32_t>(r), d});
        }
      }
    }
  }
  out.seconds = detail::seconds_since(t0);
  return out;
}

}  // namespace spheremorph
