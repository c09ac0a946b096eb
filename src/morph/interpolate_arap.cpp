// interpolate_arap.cpp: ArapInterpolator (interpolate_arap.h).
#include "spheremorph/morph/interpolate_arap.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/laplacian.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "core/vertex_normals.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

/// Regularisation of a ring's frame towards the global similarity, relative to the ring's own
/// squared edge length: small enough not to bend a ring that has extent, large enough to decide a
/// ring that has none (all its vertices at one point).
constexpr double kRegularisation = 1e-3;

/// A local rotation may take the other branch (beyond 180°) only when it is this large: nearer to
/// the identity the shortest way is the only sensible one, and a walk allowed to switch anywhere
/// drifts onto the long way round through noisy regions.
constexpr double kBranchAngle = 2 * std::numbers::pi / 3;

Vec3 row(const Eigen::MatrixX3d& P, Eigen::Index i) { return P.row(i).transpose(); }

/// The rotation vector (axis × angle, angle in [0, π]) of a rotation matrix.
Vec3 rotation_vector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 rotation_of(const Vec3& w) {
  const double angle = w.norm();
  if (!(angle > 0)) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

/// The proper rotation nearest to M (Kabsch / polar): U diag(1, 1, ±1) Vᵀ of M's SVD, and the
/// symmetric stretch S with M = R S.
void polar(const Mat3& M, Mat3& R, Mat3& S) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  R = svd.matrixU() * D * svd.matrixV().transpose();
  S = svd.matrixV() * D * svd.singularValues().asDiagonal() * svd.matrixV().transpose();
}

/// Per-vertex areas: a third of each incident face's area.
Eigen::VectorXd vertex_areas(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(P.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 p = row(P, F(f, 0)), q = row(P, F(f, 1)), r = row(P, F(f, 2));
    const double third = (q - p).cross(r - p).norm() / 6;
    for (int k = 0; k < 3; ++k) a[F(f, k)] += third;
  }
  return a;
}

Vec3 weighted_centroid(const Eigen::MatrixX3d& P, const Eigen::VectorXd& w) {
  return (P.transpose() * w) / w.sum();
}

}  // namespace

struct ArapInterpolator::State {
  Eigen::MatrixX3d PA, PB;
  std::vector<std::array<int, 2>> edges;  ///< i < j
  Eigen::MatrixX3d edge_a;                ///< per edge: PA(j) − PA(i)
  Eigen::VectorXd weight;                 ///< per vertex, for the centroid
  Vec3 centre_a, centre_b;
  double scale = 1;
  Vec3 global;                                                ///< log R
  std::vector<Vec3> local;                                    ///< ω_i, branch chosen
  std::vector<Mat3> stretch;                                  ///< S_i / s
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;  ///< the Laplacian without vertex 0
  Eigen::MatrixX3d correction_a, correction_b;

  /// The least-squares positions of the edge targets at t, centroid on the line (no correction).
  Eigen::MatrixX3d fit(double t) const;
};

Eigen::MatrixX3d ArapInterpolator::State::fit(double t) const {
  const Eigen::Index n = PA.rows();
  const double s = std::pow(scale, t);
  const Mat3 R = rotation_of(t * global);
  std::vector<Mat3> T(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (n > detail::kParallelArapFrame)
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    T[k] = s * R * rotation_of(t * local[k]) * ((1 - t) * Mat3::Identity() + t * stretch[k]);
  }
  // The divergence of the edge targets (serial: the sums' order is fixed).
  Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(n, 3);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [i, j] = edges[e];
    const Vec3 a = edge_a.row(static_cast<Eigen::Index>(e)).transpose();
    const Vec3 target = 0.5 * (T[static_cast<std::size_t>(i)] + T[static_cast<std::size_t>(j)]) * a;
    b.row(j) += target.transpose();
    b.row(i) -= target.transpose();
  }
  Eigen::MatrixX3d P = Eigen::MatrixX3d::Zero(n, 3);
  P.bottomRows(n - 1) = solver.solve(b.bottomRows(n - 1));  // vertex 0 stays at the origin
  const Vec3 shift = (1 - t) * centre_a + t * centre_b - weighted_centroid(P, weight);
  P.rowwise() += shift.transpose();
  return P;
}

ArapInterpolator::ArapInterpolator(const MergedMesh& merged)
    : ArapInterpolator(merged.F, merged.PA, merged.PB) {}

ArapInterpolator::~ArapInterpolator() = default;

ArapInterpolator::ArapInterpolator(const Eigen::MatrixX3i& F, Eigen::MatrixX3d PA,
                                   Eigen::MatrixX3d PB)
    : state_(std::make_unique<State>()) {
  const detail::Clock::time_point start = detail::Clock::now();
  State& st = *state_;
  const Eigen::Index n = PA.rows();
  if (PB.rows() != n)
    throw Error(ErrorCode::InvalidArgument, "arap: the merged mesh has " + std::to_string(n) +
                                                " positions on A but " + std::to_string(PB.rows()) +
                                                " on B");
  if (!PA.allFinite() || !PB.allFinite())
    throw Error(ErrorCode::InvalidArgument, "arap: a position is not finite");
  if (F.rows() == 0 || n < 2) throw Error(ErrorCode::InvalidArgument, "arap: the mesh has no edge");
  if (F.minCoeff() < 0 || F.maxCoeff() >= n)
    throw Error(ErrorCode::InvalidArgument, "arap: a face index is not a vertex");
  st.PA = std::move(PA);
  st.PB = std::move(PB);

  st.edges = detail::unique_edges(F);  // each once, in a fixed order
  const auto m = static_cast<Eigen::Index>(st.edges.size());
  st.edge_a.resize(m, 3);
  Eigen::MatrixX3d edge_b(m, 3);
  for (Eigen::Index e = 0; e < m; ++e) {
    const auto [i, j] = st.edges[static_cast<std::size_t>(e)];
    st.edge_a.row(e) = st.PA.row(j) - st.PA.row(i);
    edge_b.row(e) = st.PB.row(j) - st.PB.row(i);
  }

  // 1. The global similarity.
  const Eigen::VectorXd area_a = vertex_areas(F, st.PA), area_b = vertex_areas(F, st.PB);
  st.weight =
      0.5 * (area_a / std::max(area_a.sum(), 1e-300) + area_b / std::max(area_b.sum(), 1e-300));
  if (!(st.weight.sum() > 0)) st.weight.setOnes();
  st.centre_a = weighted_centroid(st.PA, st.weight);
  st.centre_b = weighted_centroid(st.PB, st.weight);
  st.scale = area_a.sum() > 0 && area_b.sum() > 0 ? std::sqrt(area_b.sum() / area_a.sum()) : 1.0;
  Mat3 H = Mat3::Zero();
  for (Eigen::Index v = 0; v < n; ++v)
    H += st.weight[v] * (row(st.PB, v) - st.centre_b) * (row(st.PA, v) - st.centre_a).transpose();
  Mat3 R_global, ignored;
  polar(H, R_global, ignored);
  st.global = rotation_vector(R_global);

  // 2. Per vertex: the ring's best linear map, its rotation relative to the global one, its
  // stretch.
  Eigen::MatrixX3d normal_a(n, 3), normal_b(n, 3);
  {
    const std::vector<float> na = detail::unit_vertex_normals(st.PA, F);
    const std::vector<float> nb = detail::unit_vertex_normals(st.PB, F);
    for (Eigen::Index v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c) {
        normal_a(v, c) = na[static_cast<std::size_t>(v * 3 + c)];
        normal_b(v, c) = nb[static_cast<std::size_t>(v * 3 + c)];
      }
  }
  std::vector<Mat3> X(static_cast<std::size_t>(n), Mat3::Zero()), Y = X;
  std::vector<double> la(static_cast<std::size_t>(n), 0), lb = la;
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (Eigen::Index e = 0; e < m; ++e) {
    const Vec3 a = st.edge_a.row(e).transpose(), b = edge_b.row(e).transpose();
    for (const int v : st.edges[static_cast<std::size_t>(e)]) {
      const auto k = static_cast<std::size_t>(v);
      X[k] += a * a.transpose();  // the same for both ends: the sign of the edge cancels
      Y[k] += b * a.transpose();
      la[k] += a.squaredNorm();
      lb[k] += b.squaredNorm();
      ++degree[k];
    }
  }
  const double mean_edge2 = st.edge_a.rowwise().squaredNorm().mean();
  st.local.resize(static_cast<std::size_t>(n));
  st.stretch.resize(static_cast<std::size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v) {
    const auto k = static_cast<std::size_t>(v);
    const bool extent = degree[k] > 0 && la[k] > 0;
    const double l2 = extent ? la[k] / degree[k] : std::max(mean_edge2, 1e-300);
    const double sigma = extent && lb[k] > 0 ? std::sqrt(lb[k] / la[k]) : st.scale;
    const Vec3 na = normal_a.row(v).transpose(), nb = normal_b.row(v).transpose();
    const Mat3 Xv = X[k] + l2 * na * na.transpose() + kRegularisation * l2 * Mat3::Identity();
    const Mat3 Yv =
        Y[k] + l2 * sigma * nb * na.transpose() + kRegularisation * l2 * st.scale * R_global;
    const Mat3 Fv = Yv * Xv.inverse();
    Mat3 Rv, Sv;
    polar(Fv, Rv, Sv);
    st.local[k] = rotation_vector(R_global.transpose() * Rv);
    st.stretch[k] = Sv / st.scale;
  }
  // Rotation vectors are defined up to a full turn: from vertex 0 outwards, each vertex takes
  // the branch (ω or ω − 2π ω/|ω|) nearer to the vertex it was reached from, so that a part
  // turning by about 180° or more turns one way as a whole.
  {
    std::vector<std::vector<int>> next(static_cast<std::size_t>(n));
    for (const auto& [i, j] : st.edges) {
      next[static_cast<std::size_t>(i)].push_back(j);
      next[static_cast<std::size_t>(j)].push_back(i);
    }
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    for (Eigen::Index root = 0; root < n; ++root) {
      if (seen[static_cast<std::size_t>(root)]) continue;
      seen[static_cast<std::size_t>(root)] = 1;
      std::deque<int> queue{static_cast<int>(root)};
      while (!queue.empty()) {
        const int i = queue.front();
        queue.pop_front();
        const Vec3 wi = st.local[static_cast<std::size_t>(i)];
        for (const int j : next[static_cast<std::size_t>(i)]) {
          if (seen[static_cast<std::size_t>(j)]) continue;
          seen[static_cast<std::size_t>(j)] = 1;
          Vec3& wj = st.local[static_cast<std::size_t>(j)];
          const double angle = wj.norm();
          if (angle > kBranchAngle) {
            const Vec3 other = wj * (1 - 2 * std::numbers::pi / angle);
            if ((other - wi).squaredNorm() < (wj - wi).squaredNorm()) wj = other;
          }
          queue.push_back(j);
        }
      }
    }
  }
  for (const Vec3& w : st.local)
    stats_.max_local_degrees =
        std::max(stats_.max_local_degrees, w.norm() * 180 / std::numbers::pi);
  stats_.scale = st.scale;
  stats_.rotation_degrees = st.global.norm() * 180 / std::numbers::pi;

  // 3. The graph Laplacian without vertex 0 (which is held at the origin; the centroid is set
  // after the solve), factored once.
  const detail::Clock::time_point factor_start = detail::Clock::now();
  const Eigen::SparseMatrix<double> L =
      detail::uniform_laplacian(F, n).bottomRightCorner(n - 1, n - 1);
  st.solver.compute(L);
  if (st.solver.info() != Eigen::Success)
    throw Error(ErrorCode::Internal,
                "arap: the mesh's Laplacian cannot be factored (is the merged mesh in one piece?)");
  stats_.seconds_factor = detail::seconds_since(factor_start);

  // What the fit misses at the ends, added back linearly in t.
  st.correction_a = st.PA - st.fit(0.0);
  st.correction_b = st.PB - st.fit(1.0);
  const double spread = std::sqrt(
      std::max((st.PA.rowwise() - st.centre_a.transpose()).rowwise().squaredNorm().mean(), 1e-300));
  stats_.fit_a = std::sqrt(st.correction_a.rowwise().squaredNorm().mean()) / spread;
  stats_.fit_b = std::sqrt(st.correction_b.rowwise().squaredNorm().mean()) / spread;
  stats_.seconds_setup = detail::seconds_since(start);
}

Eigen::MatrixX3d ArapInterpolator::positions(double t) const {
  check_frame_time(t);
  const State& st = *state_;
  if (t == 0.0) return st.PA;
  if (t == 1.0) return st.PB;
  return st.fit(t) + (1 - t) * st.correction_a + t * st.correction_b;
}

}  // namespace spheremorph
