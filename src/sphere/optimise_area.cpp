// optimise_area.cpp: the area/angle variant of the sphere-map optimisation (paper §3.2, eqs. 2-3,
// the one the paper rejected): equal face areas 4π/#F, angles in [0, π], maximise Σ cos(arc).
//
// Formulation. The equalities of eq. 2 become a quadratic penalty on the relative area errors
// r_f = (A_f - Ā) / Ā, Ā = 4π/#F, whose weight μ grows over the sweeps (penalty continuation):
//   Φ = w Σ_edges (1 - cos s_e) + (μ/2) Σ_f r_f²,   w = 1 / h², h² = 4Ā/√3,
// h being the edge of an equilateral triangle of area Ā, so that both terms are O(1) per element
// on any mesh size (1 - cos s ≈ s²/2). Eq. 3 counts every edge twice (once per face); that only
// scales w. The angle constraints need no term of their own: a positively oriented spherical
// triangle (det[S0, S1, S2] > 0, which every move keeps, see below) lies in an open hemisphere and
// has all three angles in (0, π).
//
// Method: one sweep visits every vertex, colour class by colour class (no two vertices of a class
// share a face, so a class moves in parallel and the result does not depend on the thread count).
// For vertex v the local energy
//   E_v(p) = -w Σ_{j ~ v} p · S_j + (μ/2) Σ_{f ∋ v} r_f(p)²
// is minimised by one damped Gauss-Newton step on the tangent plane at p = S(v): the Hessian is
// w (Σ_j p · S_j) I (the exact Riemannian Hessian of the linear edge term on the sphere) plus
// μ Σ_f ∇r_f ∇r_fᵀ (Gauss-Newton for the penalty); the step is halved until E_v decreases. The
// vertex then goes there through detail::move_towards, which stops short where an incident face's
// orientation would fall below the floor (options.floor_fraction of the mean orientation, 8π/#F,
// as the paper optimisation uses) and accepts the move only if every incident face is then
// positively oriented under the exact predicate: the feasible set is kept strictly, and a start
// with folded faces never gets worse.
// Stopping: at options.max_iterations sweeps, or once μ has reached its maximum and a sweep
// lowers Φ by less than options.tolerance relative (or moves no vertex).
// Convergence is slow, as the paper found ("very slow in converging"): the #F area equations
// nearly match the 2 #V - 3 degrees of freedom, and vertex-local steps move area across the
// sphere only diffusively. Measured from laplace_init: spot_small's largest area error falls from
// 2.54 to 0.37 in 300 sweeps and to 0.34 in 3000, with most faces then within 3%.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "sphere/optimise_common.h"
#include "sphere/sphere_rings.h"
#include "sphere/spherical.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

// Penalty continuation: μ starts where the two terms of Φ weigh alike and grows geometrically
// (×1.5 a sweep, so it reaches kMuMax after 23 sweeps); at kMuMax a relative area error of 1e-3
// in one face costs as much as making one edge 0.5% longer. (Slower growth or other limits gave
// no consistent gain on spot_small and fish: the sweeps, not μ, limit the accuracy.)
constexpr double kMuStart = 1;
constexpr double kMuGrowth = 1.5;
constexpr double kMuMax = 1e4;
constexpr int kBacktracks = 10;   // step halvings before a vertex stays where it is this sweep
constexpr double kMaxStep = 0.5;  // tangent step cap (radians, about): far below 90°

using Vec3 = Eigen::Vector3d;

Vec3 row(const Eigen::MatrixX3d& S, int v) { return S.row(v).transpose(); }

// Signed area of the spherical triangle (p, a, b) of unit vectors (Van Oosterom-Strackee,
// sphere/spherical.h): 2 atan2(N, D), N = det[p, a, b] = p · (a × b) (the form the gradient
// differentiates), D = 1 + p·a + a·b + b·p; and its gradient in p.
double area(const Vec3& p, const Vec3& a, const Vec3& b) {
  return detail::spherical_area(p.dot(a.cross(b)), detail::spherical_denominator(p, a, b));
}
double area(const Vec3& p, const Vec3& a, const Vec3& b, Vec3& gradient) {
  const Vec3 axb = a.cross(b);
  const double N = p.dot(axb);
  const double D = detail::spherical_denominator(p, a, b);
  const double q = N * N + D * D;
  gradient = q > 1e-300 ? Vec3(2 * (D * axb - N * (a + b)) / q) : Vec3::Zero();
  return detail::spherical_area(N, D);
}

struct Problem {
  const Eigen::MatrixX3i& F;
  const detail::VertexRings& rings;
  double target;  // Ā
  double w;       // edge weight 1 / h²
};

// E_v at position p (the constant parts left out), with v's neighbours where S has them.
double local_energy(const Problem& pr, const Eigen::MatrixX3d& S, int v, const Vec3& p, double mu) {
  double cosines = 0, penalty = 0;
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto& [a, b] = pr.rings.pairs[static_cast<std::size_t>(s)];
    const Vec3 A = row(S, a);
    cosines += p.dot(A);  // each neighbour is the first of exactly one pair
    const double r = (area(p, A, row(S, b)) - pr.target) / pr.target;
    penalty += r * r;
  }
  return -pr.w * cosines + 0.5 * mu * penalty;
}

// One damped Gauss-Newton step for vertex v; returns the fraction of the chord travelled by
// move_towards (0: v did not move).
double relax_vertex(const Problem& pr, Eigen::MatrixX3d& S, int v, double mu, double floor) {
  const Vec3 p = row(S, v);
  Vec3 t1, t2;
  detail::tangent_basis(p, t1, t2);

  Vec3 gradient = Vec3::Zero();
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  double cosines = 0, penalty = 0;
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto& [a, b] = pr.rings.pairs[static_cast<std::size_t>(s)];
    const Vec3 A = row(S, a);
    cosines += p.dot(A);
    gradient -= pr.w * A;
    Vec3 dA;
    const double r = (area(p, A, row(S, b), dA) - pr.target) / pr.target;
    penalty += r * r;
    gradient += (mu * r / pr.target) * dA;
    const Eigen::Vector2d j(dA.dot(t1) / pr.target, dA.dot(t2) / pr.target);
    H += mu * j * j.transpose();
  }
  // The edge term's Riemannian Hessian is w (Σ_j p · S_j) I; it is negative only for neighbours
  // more than 90° away (a wildly distorted start), where its size still sets a sensible scale.
  H.diagonal().array() += pr.w * std::abs(cosines);
  const Eigen::Vector2d g(gradient.dot(t1), gradient.dot(t2));
  if (!(g.squaredNorm() > 0)) return 0;
  // H is symmetric positive semidefinite by construction; a tiny ridge keeps it invertible.
  const Eigen::Vector2d d = detail::newton_step(H, g, 1e-12, kMaxStep);

  const double e0 = -pr.w * cosines + 0.5 * mu * penalty;
  double alpha = 1;
  for (int k = 0; k < kBacktracks; ++k, alpha *= 0.5) {
    const Vec3 q = (p + alpha * (d(0) * t1 + d(1) * t2)).normalized();
    if (local_energy(pr, S, v, q, mu) < e0) return detail::move_towards(v, q, S, pr.rings, floor);
  }
  return 0;
}

struct Energy {
  double edges = 0;    // Σ_edges (1 - cos s)
  double cos_sum = 0;  // Σ_edges cos s
  std::int64_t edge_count = 0;
  double squares = 0;    // Σ_f r_f²
  double error_max = 0;  // max_f |r_f|
  double value(const Problem& pr, double mu) const { return pr.w * edges + 0.5 * mu * squares; }
};

// Serial sums in a fixed order: the stopping decision must not depend on the thread count.
Energy energy(const Problem& pr, const Eigen::MatrixX3d& S) {
  Energy e;
  const int n = pr.rings.size();
  for (int v = 0; v < n; ++v) {
    for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
      const int a = pr.rings.pairs[static_cast<std::size_t>(s)][0];
      if (a < v) continue;  // each edge once
      const double c = S.row(v).dot(S.row(a));
      e.cos_sum += c;
      e.edges += 1 - c;
      ++e.edge_count;
    }
  }
  for (Eigen::Index f = 0; f < pr.F.rows(); ++f) {
    const double r =
        (area(row(S, pr.F(f, 0)), row(S, pr.F(f, 1)), row(S, pr.F(f, 2))) - pr.target) / pr.target;
    e.squares += r * r;
    e.error_max = std::max(e.error_max, std::abs(r));
  }
  return e;
}

double mean_cos(const Energy& e) {
  return e.edge_count > 0 ? e.cos_sum / static_cast<double>(e.edge_count) : 0;
}

}  // namespace

AreaOptimiseResult optimise_area(const Mesh& centred, Eigen::MatrixX3d& S,
                                 const OptimiseOptions& options) {
  if (!options.targets.empty())
    throw Error(ErrorCode::InvalidArgument,
                "optimise_area: targets are for the equiareal objective only");
  const detail::VertexSweep sweeps = detail::vertex_sweep("optimise_area", centred, S, options);
  const detail::Colouring& colouring = sweeps.colouring;
  const double target = 4 * std::numbers::pi / static_cast<double>(centred.F.rows());
  const Problem pr{centred.F, sweeps.rings, target, std::sqrt(3.0) / (4 * target)};
  const double floor = options.floor_fraction * 2 * target;  // 8π/#F: the mean orientation

  AreaOptimiseResult result;
  result.constraints = sweeps.constraints;
  Energy e = energy(pr, S);
  result.objective_initial = mean_cos(e);

  const int report_every = std::max(1, options.max_iterations / 100);
  double mu = kMuStart;
  for (int sweep = 0; sweep < options.max_iterations; ++sweep) {
    const double before = e.value(pr, mu);
    const std::int64_t moved =
        detail::sweep_colour_classes(colouring, detail::kParallelAreaClass,
                                     [&](int v) { return relax_vertex(pr, S, v, mu, floor) > 0; });
    e = energy(pr, S);
    if (moved > 0) ++result.iterations;
    result.moved_vertices += moved;
    if (options.progress && (sweep + 1) % report_every == 0)
      options.progress("optimise", static_cast<double>(sweep + 1) / options.max_iterations,
                       "area sweep " + std::to_string(sweep + 1) + ": mean cos " +
                           std::to_string(mean_cos(e)) + ", max area error " +
                           std::to_string(e.error_max) + ", " + std::to_string(moved) +
                           " vertices moved");
    if (mu >= kMuMax) {
      const double after = e.value(pr, mu);
      if (moved == 0 || before - after <= options.tolerance * std::abs(before)) {
        result.converged = true;
        break;
      }
    }
    mu = std::min(kMuMax, mu * kMuGrowth);
  }
  result.objective_final = mean_cos(e);
  result.area_error_max = e.error_max;
  return result;
}

}  // namespace spheremorph
