// registration.cpp: the similarity of B onto A (trimmed ICP from several starts) and the bend of B
// onto A (registration.h).
#include "spheremorph/features/registration.h"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "core/laplacian.h"
#include "core/nearest.h"
#include "core/parallel.h"
#include "core/side_by_side.h"
#include "core/sparse_ldlt.h"
#include "features/geometry.h"

namespace spheremorph {
namespace {

/// A subsample of a mesh with its normals.
struct Cloud {
  Eigen::MatrixX3d P, N;
};

Cloud cloud(const Mesh& m, const Eigen::MatrixX3d& normals, int count) {
  const std::vector<Eigen::Index> rows = detail::sample_rows(m.V.rows(), count);
  Cloud c;
  c.P.resize(static_cast<Eigen::Index>(rows.size()), 3);
  c.N.resize(c.P.rows(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    c.P.row(static_cast<Eigen::Index>(i)) = m.V.row(rows[i]);
    c.N.row(static_cast<Eigen::Index>(i)) = normals.row(rows[i]);
  }
  return c;
}

/// Pairs (squared distance, a, b) of B's cloud moved by T with their nearest points of A's cloud
/// whose normals agree, the farthest quarter dropped.
std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> trimmed_pairs(
    const Cloud& a, const detail::NearestRows& near_a, const Cloud& b, const Similarity& T) {
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> pairs;
  for (Eigen::Index i = 0; i < b.P.rows(); ++i) {
    const Eigen::RowVector3d p = T.apply(Eigen::Vector3d(b.P.row(i))).transpose();
    const Eigen::Index j = near_a.nearest(p);
    if (a.N.row(j).dot(b.N.row(i) * T.rotation.transpose()) < 0.5) continue;
    pairs.emplace_back((a.P.row(j) - p).squaredNorm(), j, i);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.resize(pairs.size() - pairs.size() / 4);
  return pairs;
}

Similarity icp(const Cloud& a, const detail::NearestRows& near_a, const Cloud& b, Similarity T) {
  for (int round = 0; round < 10; ++round) {
    const auto pairs = trimmed_pairs(a, near_a, b, T);
    if (pairs.size() < 8) break;
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(pairs.size())), dst(3, src.cols());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      src.col(static_cast<Eigen::Index>(k)) = b.P.row(std::get<2>(pairs[k])).transpose();
      dst.col(static_cast<Eigen::Index>(k)) = a.P.row(std::get<1>(pairs[k])).transpose();
    }
    const Similarity next = detail::similarity_of(src, dst);
    if (next.scale == 0) break;
    const double change =
        (next.rotation - T.rotation).norm() + std::abs(std::log(next.scale / T.scale));
    T = next;
    if (change < 1e-7) break;
  }
  return T;
}

/// Trimmed symmetric mean distance between the clouds under T.
double score(const Cloud& a, const detail::NearestRows& near_a, const Cloud& b,
             const Similarity& T) {
  const Eigen::MatrixX3d moved = T.apply(b.P);
  return 0.5 * (detail::mean_nearest_distance(moved, near_a, moved.rows(), 0.1) +
                detail::mean_nearest_distance(a.P, moved, a.P.rows(), 0.1));
}

}  // namespace

Registration register_similarity(const Mesh& A, const Mesh& B, const Similarity& start) {
  const Cloud a = cloud(A, detail::area_weighted_normals(A), 2048);
  const Cloud b = cloud(B, detail::area_weighted_normals(B), 512);
  const detail::NearestRows near_a(a.P);
  const detail::Moments ma = detail::moments(A), mb = detail::moments(B);
  std::vector<Similarity> starts = {start};
  // Every signed permutation matrix with determinant +1: B's axes onto A's in each assignment.
  std::array<int, 3> perm = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) P(k, perm[k]) = (signs >> k & 1) ? -1 : 1;
      if (P.determinant() < 0) continue;
      Similarity T;
      T.scale = std::sqrt(ma.area / mb.area);
      T.rotation = ma.axes * P * mb.axes.transpose();
      T.translation = ma.centre - T.scale * (T.rotation * mb.centre);
      starts.push_back(T);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));

  Registration out;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const Similarity T = icp(a, near_a, b, starts[k]);
    const double s = score(a, near_a, b, T) / std::sqrt(ma.area);
    ++out.candidates;
    if (s < best) {
      best = s;
      out.b_to_a = T;
      out.from_start = k == 0;
    }
  }
  out.score = best;
  return out;
}

Eigen::MatrixX3d bend_onto(const Mesh& A, const Mesh& B, Eigen::MatrixX3d X, int samples,
                           const ProgressFn& progress) {
  const Eigen::MatrixX3d normal_a = detail::area_weighted_normals(A);
  const std::vector<Eigen::Index> rows = detail::sample_rows(B.V.rows(), samples);
  const detail::SparseMatrix L = detail::uniform_laplacian(B.F, B.V.rows());
  const detail::NearestRows near_a(A.V);
  const double per_sample = static_cast<double>(B.V.rows()) / static_cast<double>(rows.size());
  constexpr double kStiffness[] = {30.0, 10.0, 3.0, 1.0};
  constexpr int kStiffnesses = 4;
  constexpr int kRounds = 5;
  static_assert(kStiffnesses % 2 == 0, "the stiffnesses are factorised in pairs");
  // Every sampled vertex is in the data term of every round at a stiffness (the pulled ones
  // towards A, the others held where they are), so the matrix of a stiffness does not depend on
  // the rounds: it is factorised once per stiffness (4 factorisations where one per round cost
  // 20), all with one ordering, and two stiffnesses' side by side on a large B.
  auto matrix = [&](int k) {
    detail::SparseMatrix M = (kStiffness[k] * per_sample) * L;
    for (const Eigen::Index b : rows) M.coeffRef(b, b) += 1;
    return M;
  };
  const bool together = B.V.rows() >= detail::kParallelFactorVertices && omp_get_max_threads() > 1;
  std::unique_ptr<detail::SparseLDLT> solver[kStiffnesses];
  for (auto& s : solver) s = std::make_unique<detail::SparseLDLT>();
  bool factored[kStiffnesses] = {};
  int step = 0;  // rounds done, for the progress
  for (int k = 0; k < kStiffnesses; ++k) {
    if (k % 2 == 0) {
      report_progress(progress, "bend", step / (4.0 * kRounds),
                      "factorising at stiffness " +
                          std::to_string(static_cast<int>(kStiffness[k])) + " and " +
                          std::to_string(static_cast<int>(kStiffness[k + 1])));
      const detail::SparseMatrix M0 = matrix(k), M1 = matrix(k + 1);
      if (k == 0) {
        solver[0]->analyze(M0);
      } else {
        solver[k]->analyze(M0, *solver[0]);
        solver[k - 2].reset();  // the ordering is handed on: the factors done with are freed
        solver[k - 1].reset();
      }
      solver[k + 1]->analyze(M1, *solver[k]);
      detail::side_by_side(
          together, [&] { factored[k] = solver[k]->factorize(M0); },
          [&] { factored[k + 1] = solver[k + 1]->factorize(M1); });
    }
    if (!factored[k]) return X;
    for (int round = 0; round < kRounds; ++round, ++step) {
      report_progress(progress, "bend", step / (4.0 * kRounds), "");
      const Eigen::MatrixX3d normal_x = detail::area_weighted_normals(Mesh{X, B.F});
      std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> pulls;
      for (const Eigen::Index b : rows) {
        const Eigen::Index a = near_a.nearest(X.row(b));
        if (normal_a.row(a).dot(normal_x.row(b)) < 0.5) continue;
        pulls.emplace_back((A.V.row(a) - X.row(b)).squaredNorm(), a, b);
      }
      if (pulls.size() < 8) return X;
      std::sort(pulls.begin(), pulls.end());
      pulls.resize(pulls.size() - pulls.size() / 4);
      Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(B.V.rows(), 3);
      for (const auto& [d2, a, b] : pulls) rhs.row(b) = A.V.row(a) - X.row(b);
      const Eigen::MatrixX3d D = solver[k]->solve(rhs);
      if (!D.allFinite()) return X;
      X += D;
    }
  }
  return X;
}

}  // namespace spheremorph
