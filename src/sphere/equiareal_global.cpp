// equiareal_global.cpp: the whole-mesh step of the equiareal optimisation (see equiareal_global.h).
#include "sphere/equiareal_global.h"

#include <algorithm>
#include <vector>

#include "core/points.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph::detail {
namespace {

// The shift of the preconditioner, a fraction of its diagonal: small, so that the smoothest
// modes (whole regions moving together) are amplified most; 1e-2 loses most of the gain (on
// human_man, median |log2| 0.45 against 0.16 after 300 sweeps), 1e-6 about the same as 1e-4.
constexpr double kShift = 1e-4;
constexpr int kBacktracks = 30;
constexpr double kRestart = 1e-3;  ///< the step after a failed line search
constexpr int kLongestWait = 16;   ///< iterations without a try, at most, after failed searches

bool positive(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F, Eigen::Index f) {
  return orient_sphere(point_of(S, F(f, 0)), point_of(S, F(f, 1)), point_of(S, F(f, 2))) > 0;
}

}  // namespace

void prepare_global_step(const Mesh& centred, const EquiarealProblem& pr, GlobalStep& step) {
  const Eigen::Index n = centred.V.rows();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(centred.F.rows()) * 6 + static_cast<std::size_t>(n));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < centred.F.rows(); ++f) {
    const auto i = static_cast<std::size_t>(f);
    for (int k = 0; k < 3; ++k) {
      const int a = centred.F(f, (k + 1) % 3), b = centred.F(f, (k + 2) % 3);
      const double w = std::max(pr.face_cot[i][static_cast<std::size_t>(k)], 0.0) + 1;
      t.emplace_back(a, b, -w);
      t.emplace_back(b, a, -w);
      diagonal(a) += w;
      diagonal(b) += w;
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) t.emplace_back(v, v, (1 + kShift) * diagonal(v));
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  step.preconditioner.compute(L);
  step.ok = step.preconditioner.info() == Eigen::Success;
}

bool take_global_step(const EquiarealProblem& pr, const Eigen::MatrixX3i& F, Eigen::MatrixX3d& S,
                      double lambda, GlobalStep& step, EquiarealTotals& totals) {
  if (!step.ok) return false;
  if (step.skip > 0) {
    --step.skip;
    return false;
  }
  const Eigen::Index n = S.rows();
  Eigen::MatrixX3d G(n, 3);
#pragma omp parallel for schedule(static) if (n >= 4096)
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d p = S.row(v).transpose();
    Eigen::Vector3d g = pressure(pr, S, static_cast<int>(v));
    g -= g.dot(p) * p;
    if (!g.allFinite()) g.setZero();
    G.row(v) = g.transpose();
  }
  Eigen::MatrixX3d D = -step.preconditioner.solve(G);
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d p = S.row(v).transpose();
    Eigen::Vector3d d = D.row(v).transpose();
    d -= d.dot(p) * p;
    D.row(v) = d.transpose();
  }
  for (std::size_t t = 0; t < pr.targets.size(); ++t)
    if (pr.pinned[t]) D.row(pr.targets[t].vertex).setZero();

  const double before = totals.value(lambda);
  Eigen::MatrixX3d candidate(n, 3);
  for (int k = 0; k < kBacktracks; ++k, step.alpha *= 0.5) {
    candidate = (S + step.alpha * D).rowwise().normalized();
    for (std::size_t t = 0; t < pr.targets.size(); ++t)
      if (pr.pinned[t]) candidate.row(pr.targets[t].vertex) = S.row(pr.targets[t].vertex);
    std::int64_t folded = 0;
#pragma omp parallel for schedule(static) reduction(+ : folded) if (F.rows() >= 8192)
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (!positive(candidate, F, f) && positive(S, F, f)) ++folded;
    if (folded > 0) continue;
    const EquiarealTotals after = equiareal_totals(pr, F, candidate);
    if (after.value(lambda) < before) {
      S = candidate;
      totals = after;
      step.alpha *= 2;
      step.wait = 1;
      return true;
    }
  }
  step.alpha = kRestart;
  step.skip = step.wait;
  step.wait = std::min(2 * step.wait, kLongestWait);
  return false;
}

}  // namespace spheremorph::detail
