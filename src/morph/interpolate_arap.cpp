// interpolate_arap.cpp: ArapInterpolator (interpolate_arap.h).
#include "spheremorph/morph/interpolate_arap.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/laplacian.h"
#include "core/parallel.h"
#include "core/side_by_side.h"
#include "core/sparse_ldlt.h"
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

/// The interpolation of one mesh (F, PA, PB): steps 1-3 of interpolate_arap.h.
struct Solve {
  std::vector<std::array<int, 2>> edges;  ///< i < j
  Eigen::MatrixX3d edge_a;                ///< per edge: PA(j) − PA(i)
  Eigen::VectorXd weight;                 ///< per vertex, for the centroid
  Vec3 centre_a, centre_b;
  double scale = 1;
  Vec3 global;                ///< log R
  std::vector<Vec3> local;    ///< ω_i, branch chosen
  std::vector<Mat3> stretch;  ///< S_i / s
  detail::SparseLDLT solver;  ///< the Laplacian with vertex 0 held
  Eigen::MatrixX3d correction_a, correction_b;

  /// The least-squares positions of the edge targets at t, centroid on the line (no correction).
  Eigen::MatrixX3d fit(double t) const;
  /// fit(t) with what it misses at the ends added back linearly in t.
  Eigen::MatrixX3d positions(double t) const {
    return fit(t) + (1 - t) * correction_a + t * correction_b;
  }
};

Eigen::MatrixX3d Solve::fit(double t) const {
  const auto n = static_cast<Eigen::Index>(local.size());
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
  Eigen::MatrixX3d P = solver.solve(b);  // vertex 0 stays at the origin (step 3 below)
  const Vec3 shift = (1 - t) * centre_a + t * centre_b - weighted_centroid(P, weight);
  P.rowwise() += shift.transpose();
  return P;
}

/// PA and PB as a mesh F's two ends: rows, finite, indices in range. `what` names the mesh.
void check_positions(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& PA,
                     const Eigen::MatrixX3d& PB, const std::string& what) {
  const Eigen::Index n = PA.rows();
  if (PB.rows() != n)
    throw Error(ErrorCode::InvalidArgument, "arap: " + what + " has " + std::to_string(n) +
                                                " positions on A but " + std::to_string(PB.rows()) +
                                                " on B");
  if (!PA.allFinite() || !PB.allFinite())
    throw Error(ErrorCode::InvalidArgument, "arap: a position of " + what + " is not finite");
  if (F.rows() == 0 || n < 2)
    throw Error(ErrorCode::InvalidArgument, "arap: " + what + " has no edge");
  if (F.minCoeff() < 0 || F.maxCoeff() >= n)
    throw Error(ErrorCode::InvalidArgument, "arap: a face index of " + what + " is not a vertex");
}

/// The interpolation of (F, PA, PB); adds its factorisation's seconds to stats.seconds_factor
/// and takes the larger of its and stats' max_local_degrees, fit_a, fit_b. The global similarity
/// (stats.scale, stats.rotation_degrees) is left to the caller.
std::unique_ptr<Solve> build_solve(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& PA,
                                   const Eigen::MatrixX3d& PB, const std::string& what,
                                   ArapStats& stats) {
  check_positions(F, PA, PB, what);
  auto solve = std::make_unique<Solve>();
  Solve& st = *solve;
  const Eigen::Index n = PA.rows();

  st.edges = detail::unique_edges(F);  // each once, in a fixed order
  const auto m = static_cast<Eigen::Index>(st.edges.size());
  st.edge_a.resize(m, 3);
  Eigen::MatrixX3d edge_b(m, 3);
  for (Eigen::Index e = 0; e < m; ++e) {
    const auto [i, j] = st.edges[static_cast<std::size_t>(e)];
    st.edge_a.row(e) = PA.row(j) - PA.row(i);
    edge_b.row(e) = PB.row(j) - PB.row(i);
  }

  // 1. The global similarity.
  const Eigen::VectorXd area_a = vertex_areas(F, PA), area_b = vertex_areas(F, PB);
  st.weight =
      0.5 * (area_a / std::max(area_a.sum(), 1e-300) + area_b / std::max(area_b.sum(), 1e-300));
  if (!(st.weight.sum() > 0)) st.weight.setOnes();
  st.centre_a = weighted_centroid(PA, st.weight);
  st.centre_b = weighted_centroid(PB, st.weight);
  st.scale = area_a.sum() > 0 && area_b.sum() > 0 ? std::sqrt(area_b.sum() / area_a.sum()) : 1.0;
  Mat3 H = Mat3::Zero();
  for (Eigen::Index v = 0; v < n; ++v)
    H += st.weight[v] * (row(PB, v) - st.centre_b) * (row(PA, v) - st.centre_a).transpose();
  Mat3 R_global, ignored;
  polar(H, R_global, ignored);
  st.global = rotation_vector(R_global);

  // 2. Per vertex: the ring's best linear map, its rotation relative to the global one, its
  // stretch.
  Eigen::MatrixX3d normal_a(n, 3), normal_b(n, 3);
  {
    const std::vector<float> na = detail::unit_vertex_normals(PA, F);
    const std::vector<float> nb = detail::unit_vertex_normals(PB, F);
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
    stats.max_local_degrees = std::max(stats.max_local_degrees, w.norm() * 180 / std::numbers::pi);

  // 3. The graph Laplacian with vertex 0 held at the origin (the centroid is set after the
  // solve), factored once. It is held by 1 added to L(0, 0), not by dropping its row and column:
  // (L + e0 e0^T) P = b gives P(0) = 1^T b, which is 0 for b a divergence, and then L P = b, the
  // same solution; and the matrix keeps the mesh's own graph, whose ordering the maps and the
  // feature stage have made already (core/sparse_ldlt.h's cache; at a million vertices a fresh
  // one costs seconds).
  const detail::Clock::time_point factor_start = detail::Clock::now();
  Eigen::SparseMatrix<double> L = detail::uniform_laplacian(F, n);
  L.coeffRef(0, 0) += 1;
  st.solver.compute(L);
  if (st.solver.info() != Eigen::Success)
    throw Error(ErrorCode::Internal,
                "arap: the Laplacian of " + what + " cannot be factored (is it in one piece?)");
  stats.seconds_factor += detail::seconds_since(factor_start);

  // What the fit misses at the ends, added back linearly in t.
  st.correction_a = PA - st.fit(0.0);
  st.correction_b = PB - st.fit(1.0);
  const double spread = std::sqrt(
      std::max((PA.rowwise() - st.centre_a.transpose()).rowwise().squaredNorm().mean(), 1e-300));
  stats.fit_a =
      std::max(stats.fit_a, std::sqrt(st.correction_a.rowwise().squaredNorm().mean()) / spread);
  stats.fit_b =
      std::max(stats.fit_b, std::sqrt(st.correction_b.rowwise().squaredNorm().mean()) / spread);
  return solve;
}

/// Where each merged vertex lies in one input mesh: the three corners of its face there and its
/// barycentric coordinates, so that a shape of that mesh carries over as a blend of its corners.
struct Carry {
  std::vector<std::array<std::int32_t, 3>> corner;
  Eigen::MatrixX3d weight;

  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& Y) const {
    const auto n = static_cast<Eigen::Index>(corner.size());
    Eigen::MatrixX3d P(n, 3);
#pragma omp parallel for schedule(static) if (n > detail::kParallelArapFrame)
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& c = corner[static_cast<std::size_t>(i)];
      P.row(i) =
          weight(i, 0) * Y.row(c[0]) + weight(i, 1) * Y.row(c[1]) + weight(i, 2) * Y.row(c[2]);
    }
    return P;
  }
};

/// One input mesh as the merged mesh sees it: its faces, its vertices' positions on both ends
/// (the rows of the merged vertices that are its vertices), and where each merged vertex lies in
/// it. side 0 is A (face_a, bary_a, source column 0), side 1 is B.
struct InputSide {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d PA, PB;
  Carry carry;
};

InputSide input_side(const MergedMesh& m, int side) {
  const char* const name = side == 0 ? "A" : "B";
  InputSide in;
  in.F = side == 0 ? m.FA : m.FB;
  const std::vector<std::int32_t>& face = side == 0 ? m.face_a : m.face_b;
  const Eigen::MatrixX3d& bary = side == 0 ? m.bary_a : m.bary_b;
  const Eigen::Index n = m.vertex_count();
  if (static_cast<Eigen::Index>(face.size()) != n || bary.rows() != n || m.source.rows() != n ||
      static_cast<Eigen::Index>(m.origin.size()) != n)
    throw Error(ErrorCode::InvalidArgument,
                std::string("arap: the merged mesh's locations in ") + name + " are incomplete");
  const Eigen::Index vertices = in.F.rows() > 0 ? Eigen::Index{in.F.maxCoeff()} + 1 : 0;
  in.PA.resize(vertices, 3);
  in.PB.resize(vertices, 3);
  std::vector<char> seen(static_cast<std::size_t>(vertices), 0);
  const MergedOrigin own = side == 0 ? MergedOrigin::VertexA : MergedOrigin::VertexB;
  for (Eigen::Index i = 0; i < n; ++i) {
    const MergedOrigin o = m.origin[static_cast<std::size_t>(i)];
    if (o != own && o != MergedOrigin::VertexAB) continue;
    const std::int32_t v = m.source(i, side == 0 ? 0 : 2);
    if (v < 0 || v >= vertices)
      throw Error(ErrorCode::InvalidArgument, "arap: merged vertex " + std::to_string(i) +
                                                  " names vertex " + std::to_string(v) + " of " +
                                                  name + ", which its faces do not have");
    in.PA.row(v) = m.PA.row(i);
    in.PB.row(v) = m.PB.row(i);
    seen[static_cast<std::size_t>(v)] = 1;
  }
  const auto missing = std::find(seen.begin(), seen.end(), 0);
  if (missing != seen.end())
    throw Error(ErrorCode::InvalidArgument, std::string("arap: vertex ") +
                                                std::to_string(missing - seen.begin()) + " of " +
                                                name + " is not a merged vertex");
  in.carry.corner.resize(static_cast<std::size_t>(n));
  in.carry.weight = bary;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::int32_t f = face[static_cast<std::size_t>(i)];
    if (f < 0 || f >= in.F.rows())
      throw Error(ErrorCode::InvalidArgument, "arap: merged vertex " + std::to_string(i) +
                                                  " lies in face " + std::to_string(f) + " of " +
                                                  name + ", which is not one");
    in.carry.corner[static_cast<std::size_t>(i)] = {in.F(f, 0), in.F(f, 1), in.F(f, 2)};
  }
  return in;
}

/// build_solve of the mesh itself, with the global similarity in stats.
std::unique_ptr<Solve> direct_solve(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& PA,
                                    const Eigen::MatrixX3d& PB, const std::string& what,
                                    ArapStats& stats) {
  std::unique_ptr<Solve> solve = build_solve(F, PA, PB, what, stats);
  stats.scale = solve->scale;
  stats.rotation_degrees = solve->global.norm() * 180 / std::numbers::pi;
  stats.solved_vertices = PA.rows();
  return solve;
}

double rms(const Eigen::MatrixX3d& D) { return std::sqrt(D.rowwise().squaredNorm().mean()); }

}  // namespace

struct ArapInterpolator::State {
  Eigen::MatrixX3d PA, PB;        ///< the two ends, returned exactly at t = 0 and t = 1
  std::unique_ptr<Solve> direct;  ///< solved on the mesh itself, or
  std::unique_ptr<Solve> on_a, on_b;
  Carry carry_a, carry_b;  ///< solved on A's and on B's meshes and carried over
  /// What the carried shapes miss at the ends (step 4 of interpolate_arap.h): at t = 0 from A's
  /// side (rounding only), at t = 1 from B's, and at t = 1 from A's plus at t = 0 from B's.
  Eigen::MatrixX3d miss_0, miss_01, miss_1;
};

ArapInterpolator::~ArapInterpolator() = default;

ArapInterpolator::ArapInterpolator(const Eigen::MatrixX3i& F, Eigen::MatrixX3d PA,
                                   Eigen::MatrixX3d PB)
    : state_(std::make_unique<State>()) {
  const detail::Clock::time_point start = detail::Clock::now();
  state_->direct = direct_solve(F, PA, PB, "the mesh", stats_);
  state_->PA = std::move(PA);
  state_->PB = std::move(PB);
  stats_.seconds_setup = detail::seconds_since(start);
}

ArapInterpolator::ArapInterpolator(const MergedMesh& merged) : state_(std::make_unique<State>()) {
  if (merged.FA.rows() == 0 || merged.FB.rows() == 0) {  // made by hand: solve on it
    const detail::Clock::time_point start = detail::Clock::now();
    state_->direct = direct_solve(merged.F, merged.PA, merged.PB, "the merged mesh", stats_);
    state_->PA = merged.PA;
    state_->PB = merged.PB;
    stats_.seconds_setup = detail::seconds_since(start);
    return;
  }
  const detail::Clock::time_point start = detail::Clock::now();
  State& st = *state_;
  check_positions(merged.F, merged.PA, merged.PB, "the merged mesh");
  const InputSide a = input_side(merged, 0), b = input_side(merged, 1);
  // The two sides side by side when both are large, each with its own figures (merged below).
  ArapStats side[2];
  detail::side_by_side(
      std::min(a.PA.rows(), b.PA.rows()) >= detail::kParallelArapSide && omp_get_max_threads() > 1,
      [&] { st.on_a = build_solve(a.F, a.PA, a.PB, "mesh A", side[0]); },
      [&] { st.on_b = build_solve(b.F, b.PA, b.PB, "mesh B", side[1]); });
  stats_.seconds_factor += side[0].seconds_factor + side[1].seconds_factor;
  for (const ArapStats& s : side) {
    stats_.max_local_degrees = std::max(stats_.max_local_degrees, s.max_local_degrees);
    stats_.fit_a = std::max(stats_.fit_a, s.fit_a);
    stats_.fit_b = std::max(stats_.fit_b, s.fit_b);
  }
  stats_.carried = true;
  stats_.solved_vertices = a.PA.rows() + b.PA.rows();
  stats_.scale = st.on_a->scale;
  stats_.rotation_degrees = st.on_a->global.norm() * 180 / std::numbers::pi;
  st.carry_a = a.carry;
  st.carry_b = b.carry;
  st.PA = merged.PA;
  st.PB = merged.PB;
  // Each side's shape at its far end is its vertices' positions there (a.PB, b.PA).
  const Eigen::MatrixX3d miss_a1 = st.PB - st.carry_a.apply(a.PB),
                         miss_b0 = st.PA - st.carry_b.apply(b.PA);
  st.miss_0 = st.PA - st.carry_a.apply(a.PA);
  st.miss_1 = st.PB - st.carry_b.apply(b.PB);
  st.miss_01 = miss_a1 + miss_b0;
  const Eigen::RowVector3d centre = st.PA.colwise().mean();
  const double spread = std::max(rms(st.PA.rowwise() - centre), 1e-300);
  stats_.carry_detail = std::max(rms(miss_a1), rms(miss_b0)) / spread;
  stats_.seconds_setup = detail::seconds_since(start);
}

Eigen::MatrixX3d ArapInterpolator::positions(double t) const {
  check_frame_time(t);
  const State& st = *state_;
  if (t == 0.0) return st.PA;
  if (t == 1.0) return st.PB;
  if (st.direct) return st.direct->positions(t);
  // Each side's shape at t carried over, with what it misses at the ends added back linearly
  // in t; the two blended by t.
  return (1 - t) * st.carry_a.apply(st.on_a->positions(t)) +
         t * st.carry_b.apply(st.on_b->positions(t)) + (1 - t) * (1 - t) * st.miss_0 +
         t * (1 - t) * st.miss_01 + t * t * st.miss_1;
}

}  // namespace spheremorph
