// sphere_pose.cpp: B posed onto A through the sphere maps, and the rotation of B's sphere that
// poses it best (sphere_pose.h).
#include "spheremorph/features/sphere_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/convex_hull.h"
#include "core/laplacian.h"
#include "core/nearest.h"
#include "core/rotation_fit.h"
#include "core/sparse_ldlt.h"
#include "features/geometry.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

double surface_area(const Mesh& m) { return detail::moments(m).area; }

/// A's vertices (evenly by index) whose distance to the posed samples the fit averages.
constexpr Eigen::Index kFitRowsOfA = 1000;

/// How well one pose lies on A (SpherePose::fit), how far its edges are from B's own turned
/// edges (SpherePose::stretch), and what the search minimises (fit + stretch_weight · stretch).
/// A pose that could not be solved scores infinity.
struct PoseFit {
  double fit = std::numeric_limits<double>::infinity();
  double stretch = std::numeric_limits<double>::infinity();
  double score = std::numeric_limits<double>::infinity();
};

/// What every pose of B onto A shares, whatever the rotation: the samples, the patches, the
/// factorised system and the search trees.
class Poser {
 public:
  Poser(const Mesh& A, const Eigen::MatrixX3d& S_a, const Mesh& B, const Eigen::MatrixX3d& S_b,
        const SpherePoseOptions& o)
      : A_(A),
        B_(B),
        S_b_(S_b),
        hold_(o.hold),
        stretch_weight_(o.stretch_weight),
        rows_(detail::sample_rows(B.V.rows(), o.samples)),
        edges_(detail::unique_edges(B.F)),
        sphere_a_(S_a),
        near_a_(A.V) {
    scale_ = std::sqrt(surface_area(A) / surface_area(B));
    root_a_ = std::sqrt(surface_area(A));
    choose_patches(o);
    detail::SparseMatrix M = detail::uniform_laplacian(B.F, B.V.rows());
    for (const Eigen::Index b : rows_) M.coeffRef(b, b) += hold_;
    solver_.compute(M);
    if (solver_.info() != Eigen::Success) {
      throw Error(ErrorCode::Internal, "sphere pose: the edge system could not be factorised");
    }
  }

  /// The fit and stretch of the pose for rotation R, and the pose itself into `*keep` when it is
  /// not null.
  PoseFit fit(const Eigen::Matrix3d& R, Eigen::MatrixX3d* keep = nullptr) const {
    const Eigen::Index n = static_cast<Eigen::Index>(rows_.size());
    Eigen::MatrixX3d partner(n, 3);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::RowVector3d p = S_b_.row(rows_[static_cast<std::size_t>(k)]) * R.transpose();
      partner.row(k) = A_.V.row(sphere_a_.nearest(p));
    }
    std::vector<Eigen::Matrix3d> turn(patches_.size());
    for (std::size_t p = 0; p < patches_.size(); ++p)
      turn[p] = patch_rotation(patches_[p], partner);
    Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(B_.V.rows(), 3);
    std::vector<Eigen::RowVector3d> turned(edges_.size());  // each edge of B, turned and scaled
    for (std::size_t q = 0; q < edges_.size(); ++q) {
      const auto& [i, j] = edges_[q];
      const Eigen::Matrix3d Rij = turn[nearest_patch_[static_cast<std::size_t>(i)]] +
                                  turn[nearest_patch_[static_cast<std::size_t>(j)]];
      turned[q] = (0.5 * scale_) * (B_.V.row(i) - B_.V.row(j)) * Rij.transpose();
      rhs.row(i) += turned[q];
      rhs.row(j) -= turned[q];
    }
    for (Eigen::Index k = 0; k < n; ++k) {
      rhs.row(rows_[static_cast<std::size_t>(k)]) += hold_ * partner.row(k);
    }
    const Eigen::MatrixX3d X = solver_.solve(rhs);
    if (!X.allFinite()) return {};
    Eigen::MatrixX3d sampled(n, 3);
    for (Eigen::Index k = 0; k < n; ++k) sampled.row(k) = X.row(rows_[static_cast<std::size_t>(k)]);
    if (keep != nullptr) *keep = X;
    double misfit = 0, length = 0;
    for (std::size_t q = 0; q < edges_.size(); ++q) {
      const auto& [i, j] = edges_[q];
      misfit += ((X.row(i) - X.row(j)) - turned[q]).squaredNorm();
      length += turned[q].squaredNorm();
    }
    PoseFit out;
    out.fit = 0.5 *
              (detail::mean_nearest_distance(sampled, near_a_, n) +
               detail::mean_nearest_distance(A_.V, sampled, kFitRowsOfA)) /
              root_a_;
    out.stretch = length > 0 ? std::sqrt(misfit / length) : 0;
    out.score = out.fit + stretch_weight_ * out.stretch;
    return out;
  }

 private:
  /// Patch centres by farthest-point sampling of the samples on B's sphere, each patch the
  /// samples within the radius, and each vertex's nearest centre.
  void choose_patches(const SpherePoseOptions& o) {
    const std::size_t n = rows_.size();
    const int count = std::min<int>(o.patches, static_cast<int>(n));
    std::vector<double> gap(n, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> centres = {0};
    while (static_cast<int>(centres.size()) < count) {
      const Eigen::RowVector3d c = S_b_.row(rows_[centres.back()]);
      std::size_t far = 0;
      for (std::size_t k = 0; k < n; ++k) {
        gap[k] = std::min(gap[k], (S_b_.row(rows_[k]) - c).squaredNorm());
        if (gap[k] > gap[far]) far = k;
      }
      centres.push_back(far);
    }
    const double cos_radius = std::cos(o.radius * std::numbers::pi / 180);
    Eigen::MatrixX3d centre_points(static_cast<Eigen::Index>(centres.size()), 3);
    for (std::size_t p = 0; p < centres.size(); ++p) {
      const Eigen::RowVector3d c = S_b_.row(rows_[centres[p]]);
      centre_points.row(static_cast<Eigen::Index>(p)) = c;
      std::vector<Eigen::Index> members;
      for (std::size_t k = 0; k < n; ++k) {
        if (S_b_.row(rows_[k]).dot(c) >= cos_radius)
          members.push_back(static_cast<Eigen::Index>(k));
      }
      patches_.push_back(std::move(members));
    }
    const detail::NearestRows near_centre(centre_points);
    nearest_patch_.resize(static_cast<std::size_t>(B_.V.rows()));
    for (Eigen::Index v = 0; v < B_.V.rows(); ++v) {
      nearest_patch_[static_cast<std::size_t>(v)] =
          static_cast<std::size_t>(near_centre.nearest(S_b_.row(v)));
    }
  }

  /// The rotation that best carries the patch's vertices of B onto their partners (Kabsch).
  Eigen::Matrix3d patch_rotation(const std::vector<Eigen::Index>& members,
                                 const Eigen::MatrixX3d& partner) const {
    if (members.size() < 3) return Eigen::Matrix3d::Identity();
    Eigen::RowVector3d mb = Eigen::RowVector3d::Zero(), mc = Eigen::RowVector3d::Zero();
    for (const Eigen::Index k : members) {
      mb += B_.V.row(rows_[static_cast<std::size_t>(k)]);
      mc += partner.row(k);
    }
    mb /= static_cast<double>(members.size());
    mc /= static_cast<double>(members.size());
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (const Eigen::Index k : members) {
      H += (partner.row(k) - mc).transpose() * (B_.V.row(rows_[static_cast<std::size_t>(k)]) - mb);
    }
    return detail::rotation_from_correlation(H);
  }

  const Mesh& A_;
  const Mesh& B_;
  const Eigen::MatrixX3d& S_b_;
  double hold_, stretch_weight_, scale_ = 1, root_a_ = 1;
  std::vector<Eigen::Index> rows_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::vector<Eigen::Index>> patches_;
  std::vector<std::size_t> nearest_patch_;
  detail::NearestRows sphere_a_, near_a_;
  detail::SparseLDLT solver_;
};

/// `n` rotations spread evenly over SO(3): the super-Fibonacci spiral (Alexa, CVPR 2022).
std::vector<Eigen::Matrix3d> spread_rotations(int n) {
  constexpr double phi = std::numbers::sqrt2, psi = 1.533751168755204288118041;
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < n; ++i) {
    const double s = i + 0.5, t = s / n, d = 2 * std::numbers::pi * s;
    const double r = std::sqrt(t), q = std::sqrt(1 - t);
    const double a = d / phi, b = d / psi;
    out.push_back(
        Eigen::Quaterniond(q * std::cos(b), r * std::sin(a), r * std::cos(a), q * std::sin(b))
            .normalized()
            .toRotationMatrix());
  }
  return out;
}

/// The scores of every rotation, in parallel (each independent: the same bits for any thread
/// count).
std::vector<double> scores(const Poser& poser, const std::vector<Eigen::Matrix3d>& turns) {
  std::vector<double> out(turns.size());
  const std::int64_t n = static_cast<std::int64_t>(turns.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t k = 0; k < n; ++k) {
    out[static_cast<std::size_t>(k)] = poser.fit(turns[static_cast<std::size_t>(k)]).score;
  }
  return out;
}

/// B's proxy for the search (SpherePoseOptions::proxy_vertices): `count` of its vertices, evenly
/// by index, with the triangles of their points' convex hull on B's sphere, and those points.
struct Proxy {
  Mesh mesh;
  Eigen::MatrixX3d S;
};

Proxy proxy_of(const Mesh& B, const Eigen::MatrixX3d& S_b, int count) {
  const std::vector<Eigen::Index> rows = detail::sample_rows(B.V.rows(), count);
  Eigen::MatrixX3d points(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k)
    points.row(static_cast<Eigen::Index>(k)) = S_b.row(rows[k]);
  const detail::ConvexHull hull = detail::convex_hull(points, true);
  // Every point on the sphere is a vertex of the hull but for rounding; one that is not is left
  // out, so that every vertex of the proxy has faces.
  std::vector<int> index(rows.size(), -1);
  for (std::size_t k = 0; k < hull.vertices.size(); ++k)
    index[static_cast<std::size_t>(hull.vertices[k])] = static_cast<int>(k);
  Proxy p;
  const auto n = static_cast<Eigen::Index>(hull.vertices.size());
  p.mesh.V.resize(n, 3);
  p.S.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index row =
        rows[static_cast<std::size_t>(hull.vertices[static_cast<std::size_t>(k)])];
    p.mesh.V.row(k) = B.V.row(row);
    p.S.row(k) = S_b.row(row);
  }
  p.mesh.F.resize(static_cast<Eigen::Index>(hull.triangles.size()), 3);
  for (std::size_t f = 0; f < hull.triangles.size(); ++f) {
    for (int c = 0; c < 3; ++c)
      p.mesh.F(static_cast<Eigen::Index>(f), c) =
          index[static_cast<std::size_t>(hull.triangles[f][static_cast<std::size_t>(c)])];
  }
  return p;
}

/// `out`'s fit, stretch and score from one evaluation.
void set_fit(SpherePose& out, const PoseFit& f) {
  out.fit = f.fit;
  out.stretch = f.stretch;
  out.score = f.score;
}

}  // namespace

SpherePose pose_on_spheres(const Mesh& A, const Eigen::MatrixX3d& S_a, const Mesh& B,
                           const Eigen::MatrixX3d& S_b, const Eigen::Matrix3d& R,
                           const SpherePoseOptions& options) {
  const Poser poser(A, S_a, B, S_b, options);
  SpherePose out;
  out.rotation = R;
  set_fit(out, poser.fit(R, &out.X));
  out.evaluations = 1;
  return out;
}

SpherePose search_sphere_pose(const Mesh& A, const Eigen::MatrixX3d& S_a, const Mesh& B,
                              const Eigen::MatrixX3d& S_b, const SpherePoseOptions& options) {
  if (options.samples < 8 || options.patches < 1 || !(options.radius > 0) || !(options.hold > 0) ||
      options.candidates < 1 || options.refined < 1 || !(options.stretch_weight >= 0) ||
      !std::isfinite(options.stretch_weight) || options.proxy_vertices < 100) {
    throw Error(ErrorCode::InvalidArgument,
                "sphere pose options: samples >= 8, patches >= 1, radius > 0, hold > 0, "
                "candidates >= 1, refined >= 1, a finite stretch_weight >= 0 and "
                "proxy_vertices >= 100");
  }
  // A large B is searched on its proxy, and posed whole at the chosen turn only.
  const bool by_proxy = B.V.rows() > options.proxy_vertices;
  const Proxy proxy = by_proxy ? proxy_of(B, S_b, options.proxy_vertices) : Proxy{};
  const Poser poser(A, S_a, by_proxy ? proxy.mesh : B, by_proxy ? proxy.S : S_b, options);
  SpherePose out;
  const std::vector<Eigen::Matrix3d> turns = spread_rotations(options.candidates);
  const std::vector<double> f = scores(poser, turns);
  out.evaluations = static_cast<int>(turns.size());
  std::vector<std::size_t> order(turns.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return f[x] < f[y]; });

  double best = std::numeric_limits<double>::infinity();
  const std::size_t refined =
      std::min<std::size_t>(static_cast<std::size_t>(options.refined), order.size());
  for (std::size_t c = 0; c < refined; ++c) {
    Eigen::Matrix3d R = turns[order[c]];
    double here = f[order[c]];
    for (const double degrees : {12.0, 6.0, 3.0, 1.5}) {
      const double step = degrees * std::numbers::pi / 180;
      for (int moves = 0; moves < 6; ++moves) {
        std::vector<Eigen::Matrix3d> next;
        for (int axis = 0; axis < 3; ++axis) {
          for (const double sign : {-1.0, 1.0}) {
            next.push_back(Eigen::AngleAxisd(sign * step, Eigen::Vector3d::Unit(axis)) * R);
          }
        }
        const std::vector<double> g = scores(poser, next);
        out.evaluations += static_cast<int>(next.size());
        const std::size_t k =
            static_cast<std::size_t>(std::min_element(g.begin(), g.end()) - g.begin());
        if (!(g[k] < here)) break;
        here = g[k];
        R = next[k];
      }
    }
    if (here < best) {
      best = here;
      out.rotation = R;
    }
  }
  set_fit(out, poser.fit(out.rotation, by_proxy ? nullptr : &out.X));
  ++out.evaluations;
  // The runner-up: the best candidate that is another turn altogether.
  out.runner_up_score = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < turns.size(); ++k) {
    const double degrees =
        Eigen::AngleAxisd(turns[k] * out.rotation.transpose()).angle() * 180 / std::numbers::pi;
    if (degrees > 60) out.runner_up_score = std::min(out.runner_up_score, f[k]);
  }
  out.ambiguity = std::isfinite(out.runner_up_score) && out.runner_up_score > 0
                      ? std::min(1.0, out.score / out.runner_up_score)
                      : 1.0;
  if (!std::isfinite(out.runner_up_score)) out.runner_up_score = 0;
  if (by_proxy) {
    // The ambiguity stays the proxy's (both of its scores are); the pose, its fit, stretch and
    // score are the whole B's at the chosen turn.
    const Poser whole(A, S_a, B, S_b, options);
    set_fit(out, whole.fit(out.rotation, &out.X));
    ++out.evaluations;
  }
  return out;
}

}  // namespace spheremorph
