// equiareal_global.cpp: the whole-mesh step of the equiareal optimisation (see equiareal_global.h).
#include "sphere/equiareal_global.h"

#include <algorithm>
#include <utility>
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
constexpr int kLocalRounds = 64;   ///< rounds of unfold_locally before the whole step is halved
constexpr double kSmallestScale = 1.0 / 1024;  ///< a vertex's step below this: held at S

bool positive(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F, Eigen::Index f) {
  return orient_sphere(point_of(S, F(f, 0)), point_of(S, F(f, 1)), point_of(S, F(f, 2))) > 0;
}

/// Moves every vertex of `candidate` to S + α σ_v D (normalised), σ_v = scale[v].
void place(const Eigen::MatrixX3d& S, const Eigen::MatrixX3d& D, double alpha,
           const std::vector<double>& scale, Eigen::MatrixX3d& candidate, int v) {
  const double s = scale[static_cast<std::size_t>(v)];
  if (s == 0) {
    candidate.row(v) = S.row(v);
  } else {
    candidate.row(v) = (S.row(v) + (alpha * s) * D.row(v)).normalized();
  }
}

/// Appends `id` to `list` unless `mark` says it is there already, and marks it.
void add_once(std::vector<char>& mark, std::vector<int>& list, int id) {
  if (mark[static_cast<std::size_t>(id)]) return;
  mark[static_cast<std::size_t>(id)] = 1;
  list.push_back(id);
}

/// Shortens the steps of the corners of the faces that fold on `candidate` (positive on S, not on
/// the candidate): halved each round, held at S below 1/1024 of the step, their faces looked at
/// again, until none folds or after kLocalRounds rounds. True when none folds.
bool unfold_locally(const EquiarealProblem& pr, const Eigen::MatrixX3i& F,
                    const Eigen::MatrixX3d& S, const Eigen::MatrixX3d& D, double alpha,
                    GlobalStep& step) {
  std::vector<int>& folded = step.folded;
  folded.clear();
  for (std::size_t f = 0; f < step.is_folded.size(); ++f)
    if (step.is_folded[f]) folded.push_back(static_cast<int>(f));
  std::vector<int>& corners = step.corners;
  std::vector<int>& faces = step.faces;
  for (int round = 0; !folded.empty(); ++round) {
    if (round == kLocalRounds) return false;
    corners.clear();
    for (int f : folded)
      for (int c = 0; c < 3; ++c) add_once(step.vertex_mark, corners, F(f, c));
    faces.clear();
    for (int u : corners) {
      step.vertex_mark[static_cast<std::size_t>(u)] = 0;
      double& s = step.scale[static_cast<std::size_t>(u)];
      s = s < kSmallestScale ? 0 : 0.5 * s;
      place(S, D, alpha, step.scale, step.candidate, u);
      for (auto k = pr.rings.offset[u]; k < pr.rings.offset[u + 1]; ++k)
        add_once(step.face_mark, faces, pr.rings.faces[static_cast<std::size_t>(k)]);
    }
    folded.clear();
    for (int f : faces) {
      step.face_mark[static_cast<std::size_t>(f)] = 0;
      if (step.was_positive[static_cast<std::size_t>(f)] && !positive(step.candidate, F, f))
        folded.push_back(f);
    }
  }
  return true;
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
                      double lambda, GlobalStep& step, FaceTerms& terms, EquiarealTotals& totals) {
  if (!step.ok) return false;
  if (step.skip > 0) {
    --step.skip;
    return false;
  }
  const Eigen::Index n = S.rows();
  const auto nf = static_cast<std::size_t>(F.rows());
  Eigen::MatrixX3d& G = step.pressure;
  G.resize(n, 3);
#pragma omp parallel for schedule(static) if (n >= 4096)
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d p = S.row(v).transpose();
    Eigen::Vector3d g = pressure(pr, terms, S, static_cast<int>(v));
    g -= g.dot(p) * p;
    if (!g.allFinite()) g.setZero();
    G.row(v) = g.transpose();
  }
  // The three coordinates in one pass over the factor (the same bits as one solve each).
  step.solved = step.preconditioner.solve(G);
  Eigen::MatrixX3d& D = step.direction;
  D.resize(n, 3);
#pragma omp parallel for schedule(static) if (n >= 8192)
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d p = S.row(v).transpose();
    Eigen::Vector3d d = -step.solved.row(v).transpose();
    d -= d.dot(p) * p;
    D.row(v) = d.transpose();
  }

  // Which faces are positive on S (exact): once all are, all stay so (no step folds one).
  if (!step.all_positive) {
    step.was_positive.resize(nf);
    std::int64_t negative = 0;
#pragma omp parallel for schedule(static) reduction(+ : negative) if (F.rows() >= 8192)
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const bool p = positive(S, F, f);
      step.was_positive[static_cast<std::size_t>(f)] = p ? 1 : 0;
      if (!p) ++negative;
    }
    step.all_positive = negative == 0;
  }
  step.is_folded.resize(nf);
  // All zero between uses (unfold_locally clears what it marks).
  if (step.face_mark.size() != nf) step.face_mark.assign(nf, 0);
  if (step.vertex_mark.size() != static_cast<std::size_t>(n))
    step.vertex_mark.assign(static_cast<std::size_t>(n), 0);

  const double before = totals.value(lambda);
  Eigen::MatrixX3d& candidate = step.candidate;
  candidate.resize(n, 3);
  for (int k = 0; k < kBacktracks; ++k, step.alpha *= 0.5) {
    step.scale.assign(static_cast<std::size_t>(n), 1.0);
    for (std::size_t t = 0; t < pr.targets.size(); ++t)
      if (pr.pinned[t]) step.scale[static_cast<std::size_t>(pr.targets[t].vertex)] = 0;
#pragma omp parallel for schedule(static) if (n >= 8192)
    for (Eigen::Index v = 0; v < n; ++v)
      place(S, D, step.alpha, step.scale, candidate, static_cast<int>(v));
    std::int64_t folded = 0;
#pragma omp parallel for schedule(static) reduction(+ : folded) if (F.rows() >= 8192)
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const auto i = static_cast<std::size_t>(f);
      step.is_folded[i] = step.was_positive[i] && !positive(candidate, F, f) ? 1 : 0;
      folded += step.is_folded[i];
    }
    if (folded > 0 && !unfold_locally(pr, F, S, D, step.alpha, step)) continue;
    const EquiarealTotals after = evaluate_faces(pr, F, candidate, step.candidate_terms);
    if (after.value(lambda) < before) {
      S.swap(candidate);
      std::swap(terms, step.candidate_terms);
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
