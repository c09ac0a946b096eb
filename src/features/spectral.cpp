// spectral.cpp: the Laplace-Beltrami basis by shift-invert Lanczos, and ZoomOut (spectral.h).
#include "spheremorph/features/spectral.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <nanoflann.hpp>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/laplacian.h"
#include "core/sparse_ldlt.h"
#include "features/steps.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

/// Points as the columns of a matrix (each point's coordinates contiguous), and the nearest
/// column of a query.
class NearestColumns {
 public:
  explicit NearestColumns(Eigen::MatrixXd points)
      : points_(std::move(points)),
        index_(static_cast<int>(points_.rows()), std::cref(points_), 16) {}
  Eigen::Index nearest(const double* query) const {
    Eigen::Index column = 0;
    double d2 = 0;
    index_.query(query, 1, &column, &d2);
    return column;
  }

 private:
  using Index =
      nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd, -1, nanoflann::metric_L2, false>;
  Eigen::MatrixXd points_;
  Index index_;
};

/// The nearest point to `query` among the columns of `points` (the embedding of the target mesh's
/// vertices): exactly, by a k-d tree, in few dimensions; from `seed` on, by steepest descent over
/// the target's vertex graph (to the best of each vertex's 1-ring, then of its 2-ring, until
/// neither improves), in many, where a k-d tree prunes little (on 32k points in 100 dimensions
/// it visits most of them).
class EmbeddingSearch {
 public:
  EmbeddingSearch(Eigen::MatrixXd points, const detail::Surface& graph, int tree_dimensions)
      : points_(std::move(points)), graph_(graph) {
    if (points_.rows() <= tree_dimensions) tree_ = std::make_unique<NearestColumns>(points_);
  }
  std::int32_t nearest(const double* query, std::int32_t seed) const {
    if (tree_) return static_cast<std::int32_t>(tree_->nearest(query));
    const Eigen::Map<const Eigen::VectorXd> q(query, points_.rows());
    const auto d2 = [&](std::int32_t v) { return (points_.col(v) - q).squaredNorm(); };
    std::int32_t at = seed;
    double best = d2(at);
    for (;;) {
      std::int32_t next = at;
      for (int ring = 1; ring <= 2 && next == at; ++ring) {
        const auto visit = [&](std::int32_t v) {
          const double d = d2(v);
          if (d < best) {
            best = d;
            next = v;
          }
        };
        for (std::int32_t i = graph_.offset[at]; i < graph_.offset[at + 1]; ++i) {
          const std::int32_t u = graph_.neighbour[i];
          if (ring == 1) {
            visit(u);
          } else {
            for (std::int32_t j = graph_.offset[u]; j < graph_.offset[u + 1]; ++j) {
              visit(graph_.neighbour[j]);
            }
          }
        }
      }
      if (next == at) return at;
      at = next;
    }
  }

 private:
  Eigen::MatrixXd points_;
  const detail::Surface& graph_;  ///< its vertex graph (offset, neighbour)
  std::unique_ptr<NearestColumns> tree_;
};

constexpr int kTreeDimensions = 16;  ///< a k-d tree up to this many dimensions, a walk beyond

/// The Ritz pairs of one Lanczos run on (L + σM)⁻¹M in the M inner product, its vectors kept
/// M-orthogonal to `locked` (pairs found before), from a start vector drawn with `seed`: the
/// `want` smallest λ, with their residuals.
struct RitzPairs {
  Eigen::VectorXd values, residual;
  Eigen::MatrixXd vectors;
};

RitzPairs lanczos(const detail::SparseLDLT& factor, const detail::SparseMatrix& L,
                  const Eigen::VectorXd& m, double sigma, int steps, int want,
                  const Eigen::MatrixXd& locked, std::uint32_t seed) {
  const Eigen::Index n = m.size();
  const auto m_norm = [&](const Eigen::VectorXd& x) {
    return std::sqrt((x.array().square() * m.array()).sum());
  };
  const auto deflate = [&](Eigen::VectorXd& w) {
    if (locked.cols() > 0) w -= locked * (locked.transpose() * m.cwiseProduct(w));
  };
  Eigen::MatrixXd Q(n, steps);
  std::mt19937 random(seed);
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) q(i) = static_cast<double>(random()) / 4294967296.0 - 0.5;
  deflate(q);
  Q.col(0) = q / m_norm(q);
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(steps), beta = Eigen::VectorXd::Zero(steps);
  int used = steps;
  for (int j = 0; j < steps; ++j) {
    Eigen::VectorXd w = factor.solve(Eigen::VectorXd(m.cwiseProduct(Q.col(j))));
    alpha(j) = Q.col(j).dot(m.cwiseProduct(w));
    w -= alpha(j) * Q.col(j);
    if (j > 0) w -= beta(j - 1) * Q.col(j - 1);
    for (int pass = 0; pass < 2; ++pass) {  // full reorthogonalisation, twice
      deflate(w);
      const Eigen::VectorXd h = Q.leftCols(j + 1).transpose() * m.cwiseProduct(w);
      w -= Q.leftCols(j + 1) * h;
    }
    beta(j) = m_norm(w);
    if (j + 1 == steps) break;
    if (!(beta(j) > 1e-12 * std::abs(alpha(j)))) {  // an invariant subspace: no more to find
      used = j + 1;
      break;
    }
    Q.col(j + 1) = w / beta(j);
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(used, used);
  for (int j = 0; j < used; ++j) {
    T(j, j) = alpha(j);
    if (j + 1 < used) T(j, j + 1) = T(j + 1, j) = beta(j);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(T);
  // The largest θ = 1/(λ + σ), i.e. the smallest λ, ascending in λ.
  const int count = std::min(want, used);
  Eigen::MatrixXd Y(used, count);
  RitzPairs out;
  out.values.resize(count);
  for (int i = 0; i < count; ++i) {
    const int c = used - 1 - i;
    Y.col(i) = ritz.eigenvectors().col(c);
    out.values(i) = 1 / ritz.eigenvalues()(c) - sigma;
  }
  out.vectors = Q.leftCols(used) * Y;
  out.residual.resize(count);
  for (int i = 0; i < count; ++i) {
    out.vectors.col(i) /= m_norm(out.vectors.col(i));
    const Eigen::VectorXd r =
        L * out.vectors.col(i) - out.values(i) * m.cwiseProduct(out.vectors.col(i));
    out.residual(i) = std::sqrt((r.array().square() / m.array()).sum());
  }
  return out;
}

/// A pair is converged when its residual is at most this × (1 + λ).
constexpr double kConverged = 1e-6;
/// Lanczos runs at most, each deflated by the pairs the runs before found.
constexpr int kLanczosRuns = 4;

}  // namespace

LaplaceBasis laplace_basis(const Mesh& mesh, int k, int krylov) {
  const Eigen::Index n = mesh.V.rows();
  if (k < 1 || k >= n || (krylov != 0 && krylov <= k)) {
    throw Error(ErrorCode::InvalidArgument,
                "laplace basis: 1 <= k < #V (" + std::to_string(n) + ") and krylov 0 or > k");
  }
  const int steps = static_cast<int>(
      std::min<Eigen::Index>(n, krylov > 0 ? krylov : 3 * static_cast<Eigen::Index>(k) + 50));
  const detail::Surface surface = detail::surface_of(mesh);
  const double area = surface.area;
  LaplaceBasis out;
  out.mass = surface.vertex_area / area;
  const Eigen::VectorXd& m = out.mass;
  const detail::SparseMatrix L = detail::cotangent_laplacian(mesh.V / std::sqrt(area), mesh.F);
  const double sigma = 4 * std::numbers::pi * k;
  detail::SparseMatrix K = L;
  for (Eigen::Index i = 0; i < n; ++i) K.coeffRef(i, i) += sigma * m(i);
  detail::SparseLDLT factor;
  if (!factor.compute(K)) {
    throw Error(ErrorCode::Internal, "laplace basis: the factorisation of L + σM failed");
  }
  // One run finds every pair of a generic mesh. Single-vector Lanczos finds one vector of an
  // eigenvalue that is exactly repeated (a symmetric mesh: the icosphere's l = 3), so the pairs
  // that have not converged are sought again in the complement of those that have.
  Eigen::MatrixXd locked(n, 0);
  std::vector<double> locked_values, locked_residuals;
  RitzPairs last;
  for (int run = 0; run < kLanczosRuns; ++run) {
    const int want = k - static_cast<int>(locked_values.size());
    last = lanczos(factor, L, m, sigma, std::min<int>(steps, static_cast<int>(n - locked.cols())),
                   want, locked, 20101215u + static_cast<std::uint32_t>(run));
    std::vector<Eigen::Index> good;
    for (Eigen::Index i = 0; i < last.values.size(); ++i) {
      if (last.residual(i) <= kConverged * (1 + std::abs(last.values(i)))) good.push_back(i);
    }
    if (static_cast<int>(good.size()) == last.values.size() || run + 1 == kLanczosRuns) break;
    const Eigen::Index before = locked.cols();
    locked.conservativeResize(n, before + static_cast<Eigen::Index>(good.size()));
    for (std::size_t g = 0; g < good.size(); ++g) {
      locked.col(before + static_cast<Eigen::Index>(g)) = last.vectors.col(good[g]);
      locked_values.push_back(last.values(good[g]));
      locked_residuals.push_back(last.residual(good[g]));
    }
  }
  // The locked pairs and the last run's, the k smallest, ascending.
  std::vector<std::pair<double, Eigen::Index>> order;
  for (std::size_t i = 0; i < locked_values.size(); ++i) {
    order.push_back({locked_values[i], static_cast<Eigen::Index>(i)});
  }
  for (Eigen::Index i = 0; i < last.values.size(); ++i) {
    order.push_back({last.values(i), locked.cols() + i});
  }
  std::sort(order.begin(), order.end());
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(k)));
  out.values.resize(static_cast<Eigen::Index>(order.size()));
  out.residual.resize(out.values.size());
  out.vectors.resize(n, out.values.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Eigen::Index c = order[i].second, o = static_cast<Eigen::Index>(i);
    out.values(o) = order[i].first;
    if (c < locked.cols()) {
      out.vectors.col(o) = locked.col(c);
      out.residual(o) = locked_residuals[static_cast<std::size_t>(c)];
    } else {
      out.vectors.col(o) = last.vectors.col(c - locked.cols());
      out.residual(o) = last.residual(c - locked.cols());
    }
  }
  if (out.values.size() < k) {
    throw Error(ErrorCode::Internal, "laplace basis: the Krylov space closed after " +
                                         std::to_string(out.values.size()) + " of " +
                                         std::to_string(k) + " eigenpairs");
  }
  return out;
}

ZoomOutResult zoomout(const Mesh& A, const LaplaceBasis& basis_a, const Mesh& B,
                      const LaplaceBasis& basis_b, std::vector<std::int32_t> b_of_a,
                      const ZoomOutOptions& options) {
  const Eigen::Index na = basis_a.vectors.rows(), nb = basis_b.vectors.rows();
  const Eigen::Index kmax = std::min(basis_a.vectors.cols(), basis_b.vectors.cols());
  if (options.k_start < 1 || options.k_step < 1 || options.k_end < options.k_start ||
      options.k_end > kmax) {
    throw Error(ErrorCode::InvalidArgument, "zoomout: 1 <= k_start <= k_end <= the bases' size (" +
                                                std::to_string(kmax) + ") and k_step >= 1");
  }
  if (na != A.V.rows() || nb != B.V.rows() || static_cast<Eigen::Index>(b_of_a.size()) != na ||
      std::any_of(b_of_a.begin(), b_of_a.end(), [&](std::int32_t b) { return b < 0 || b >= nb; })) {
    throw Error(ErrorCode::InvalidArgument,
                "zoomout: the bases must be the meshes', and the map needs one vertex of B for "
                "each vertex of A");
  }
  ZoomOutResult out;
  const detail::Surface graph_b = detail::surface_of(B);
  const Eigen::MatrixXd weighted_a = basis_a.vectors.array().colwise() * basis_a.mass.array();
  std::vector<int> sizes;
  for (int k = options.k_start; k < options.k_end; k += options.k_step) sizes.push_back(k);
  sizes.push_back(options.k_end);
  for (const int k : sizes) {
    Eigen::MatrixXd pulled(na, k);  // Φ_B(b_of_a(a)), per a
    for (Eigen::Index a = 0; a < na; ++a) {
      pulled.row(a) = basis_b.vectors.row(b_of_a[static_cast<std::size_t>(a)]).head(k);
    }
    out.C = weighted_a.leftCols(k).transpose() * pulled;
    // Each b embedded as C Φ_B(b) (a column), each a queried at Φ_A(a).
    const EmbeddingSearch near_b(out.C * basis_b.vectors.leftCols(k).transpose(), graph_b,
                                 kTreeDimensions);
    const Eigen::MatrixXd query = basis_a.vectors.leftCols(k).transpose();
#pragma omp parallel for schedule(static)
    for (Eigen::Index a = 0; a < na; ++a) {
      std::int32_t& b = b_of_a[static_cast<std::size_t>(a)];
      b = near_b.nearest(query.col(a).data(), b);
    }
  }
  out.b_of_a = std::move(b_of_a);
  return out;
}

std::vector<std::int32_t> a_of_b(const Mesh& A, const LaplaceBasis& basis_a,
                                 const LaplaceBasis& basis_b, const Eigen::MatrixXd& C,
                                 const std::vector<Eigen::Index>& rows_b,
                                 const std::vector<std::int32_t>& seeds_a) {
  const Eigen::Index k = C.rows();
  if (seeds_a.size() != rows_b.size() || C.cols() != k || k > basis_a.vectors.cols() ||
      k > basis_b.vectors.cols()) {
    throw Error(ErrorCode::InvalidArgument,
                "a_of_b: one seed per row, and a square map no larger than the bases");
  }
  const detail::Surface graph_a = detail::surface_of(A);
  const EmbeddingSearch near_a(basis_a.vectors.leftCols(k).transpose(), graph_a, kTreeDimensions);
  Eigen::MatrixXd query(k, static_cast<Eigen::Index>(rows_b.size()));
  for (std::size_t i = 0; i < rows_b.size(); ++i) {
    query.col(static_cast<Eigen::Index>(i)) =
        C * basis_b.vectors.row(rows_b[i]).head(k).transpose();
  }
  std::vector<std::int32_t> out(rows_b.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < rows_b.size(); ++i) {
    out[i] = near_a.nearest(query.col(static_cast<Eigen::Index>(i)).data(), seeds_a[i]);
  }
  return out;
}

}  // namespace spheremorph
