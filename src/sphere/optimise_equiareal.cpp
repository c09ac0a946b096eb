// optimise_equiareal.cpp: the equiareal objective: every face's share of the sphere driven towards
// its share of the surface, with the angles kept reasonable by a MIPS (isometric) regulariser.
//
// Energy. Face f of mesh area a_f has the target spherical area T_f = 4π a_f / Σ a (so Σ T = 4π),
// and on the map S the spherical area A_f (Van Oosterom-Strackee, sphere/spherical.h, with the
// determinant of face (p, a, b) evaluated as p · ((a - p) × (b - p)): the plain triple product
// p · (a × b) rounds to the wrong sign for the tiniest faces). Its energy is
//   E_f = ln(A_f / T_f)² + λ (MIPS_f - 2),
//   MIPS_f = Σ_i w_i |d_i|² / (2 C_f) = σ1/σ2 + σ2/σ1 >= 2,
// the d_i the edges of the chord triangle on S, C_f its area, w_i the cotangent of the mesh angle
// opposite edge i (the Dirichlet energy of the linear map from the mesh triangle to the chord
// triangle over the area it is mapped to; σ1, σ2 its singular values). The total is Σ_f E_f. The
// log term alone drifts into heavy shear (issue 10's prototype: 52° of angle error on the body),
// so λ is lowered in stages 0.3 → 0.1 → 0.03: the first stages spread the area with the angles
// held, the last sharpens the areas.
//
// Method: one sweep visits every vertex, colour class by colour class (as optimise_area: no two
// vertices of a class share a face, so a class moves in parallel and the result does not depend
// on the thread count). For vertex v at p the local energy Σ_{f ∋ v} E_f gets one damped
// Newton-type step on the tangent plane: the gradient is analytic; the 2×2 Hessian is
// Gauss-Newton for the log terms (2 J Jᵀ, J = ∇A_f / A_f) plus, for the MIPS terms, λ times the
// Hessian of their numerators over their current denominators, Σ_f 2 (w_a + w_b) / (2 C_f) I
// (positive: w_a + w_b = cot α + cot β > 0 in any triangle). Against the symmetrised central
// difference of the analytic MIPS gradient (eigenvalues clamped at zero; two more passes over the
// ring) this scalar stand-in ends lower (median |log2| of the sphere_check tool) on spot at 300
// sweeps (0.100 against 0.125), human_man at 1000 (0.198 / 0.216) and the horse at 1500
// (0.45 / 0.54), at about the same angle error and in 65-80% of the time, but higher on human_man
// at 3000 (0.135 / 0.106).
// The step -H⁻¹g is capped at the longest chord at v; it is taken through detail::move_towards,
// which stops short where an incident face would get too thin and accepts a position only if every
// incident face is positively oriented under the exact predicate. The move is kept only if the
// local energy at the position actually reached dropped; otherwise v goes back and the step is
// halved (a few times). Every sweep therefore keeps every face positive and lowers the total.
// Stages: the next λ once a sweep lowers the total by less than options.tolerance relative, or
// once the stage has used its share of options.max_iterations (a quarter each for the first two);
// the run stops at options.max_iterations sweeps or when the last stage converges.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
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

constexpr std::array<double, 3> kLambda = {0.3, 0.1, 0.03};  // the MIPS weight, stage by stage
/// The share of options.max_iterations after which a stage ends at the latest (the last: all).
constexpr std::array<double, 3> kStageEnd = {0.25, 0.5, 1.0};
constexpr int kBacktracks = 6;  // step halvings before v stays where it is this sweep
constexpr double kInfinity = std::numeric_limits<double>::infinity();

using Vec3 = Eigen::Vector3d;
using Cot = std::array<double, 3>;

Vec3 row(const Eigen::MatrixX3d& S, int v) { return S.row(v).transpose(); }

struct Problem {
  const detail::VertexRings& rings;
  std::vector<double> target;  ///< T_f, per face
  std::vector<Cot> face_cot;   ///< per face: the cotangents of the mesh angles at its corners
  std::vector<Cot> slot_cot;   ///< per ring slot (v, a, b): those at v, a, b
};

/// The two terms of face (p, a, b) with target area T and cotangents w (at p, a, b): ln(A / T)
/// and MIPS - 2. False when the face is not positive in floating point (A or C not > 0).
bool face_terms(const Vec3& p, const Vec3& a, const Vec3& b, double T, const Cot& w, double& log,
                double& mips) {
  const Vec3 n = (a - p).cross(b - p);
  const double A = detail::spherical_area(p.dot(n), detail::spherical_denominator(p, a, b));
  const double twice_c = n.norm();
  if (!(A > 0) || !(twice_c > 0)) return false;
  log = std::log(A / T);
  const double q =
      w[0] * (b - a).squaredNorm() + w[1] * (p - b).squaredNorm() + w[2] * (a - p).squaredNorm();
  mips = q / twice_c - 2;
  return true;
}

/// The gradient in p of MIPS of face (p, a, b) (cotangents w at p, a, b).
Vec3 mips_gradient(const Vec3& p, const Vec3& a, const Vec3& b, const Cot& w) {
  const Vec3 n = (a - p).cross(b - p);
  const double twice_c = n.norm();
  if (!(twice_c > 0)) return Vec3::Zero();
  const double q =
      w[0] * (b - a).squaredNorm() + w[1] * (p - b).squaredNorm() + w[2] * (a - p).squaredNorm();
  const Vec3 dq = 2 * w[1] * (p - b) + 2 * w[2] * (p - a);
  const Vec3 dc = (a - b).cross(n / twice_c);  // ∇|n| = ∇(2 C)
  return dq / twice_c - (q / (twice_c * twice_c)) * dc;
}

/// The local energy Σ_{f ∋ v} E_f with v at p; infinite when a face is not positive.
double local_energy(const Problem& pr, const Eigen::MatrixX3d& S, int v, const Vec3& p,
                    double lambda) {
  double e = 0;
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    const auto& [a, b] = pr.rings.pairs[slot];
    double log, mips;
    if (!face_terms(p, row(S, a), row(S, b),
                    pr.target[static_cast<std::size_t>(pr.rings.faces[slot])], pr.slot_cot[slot],
                    log, mips))
      return kInfinity;
    e += log * log + lambda * mips;
  }
  return e;
}

/// One damped step for vertex v; true when v moved.
bool relax_vertex(const Problem& pr, Eigen::MatrixX3d& S, int v, double lambda, double floor) {
  const Vec3 p = row(S, v);
  Vec3 t1, t2;
  detail::tangent_basis(p, t1, t2);

  Vec3 gradient = Vec3::Zero();
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  double e0 = 0, longest = 0, dirichlet = 0;
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    const auto& [ia, ib] = pr.rings.pairs[slot];
    const Vec3 a = row(S, ia), b = row(S, ib);
    const Cot& w = pr.slot_cot[slot];
    const double T = pr.target[static_cast<std::size_t>(pr.rings.faces[slot])];
    longest = std::max(longest, (a - p).norm());  // each neighbour is the first of one pair
    double log, mips;
    if (!face_terms(p, a, b, T, w, log, mips)) {
      e0 = kInfinity;
      continue;
    }
    e0 += log * log + lambda * mips;
    // ∇A from 2 atan2(N, D): ∇N = a × b = p × (b - a) + (a - p) × (b - p), ∇D = a + b.
    const Vec3 n = (a - p).cross(b - p);
    const double N = p.dot(n), D = detail::spherical_denominator(p, a, b);
    const Vec3 dN = p.cross(b - a) + n;
    const double A = detail::spherical_area(N, D);
    const Vec3 dA = 2 * (D * dN - N * (a + b)) / (N * N + D * D);
    const Vec3 J = dA / A;  // ∇ ln A
    gradient += 2 * log * J + lambda * mips_gradient(p, a, b, w);
    // MIPS = Q / (2 C): Q's Hessian in p is 2 (w_a + w_b) I, and w_a + w_b = cot α + cot β > 0.
    dirichlet += 2 * (w[1] + w[2]) / n.norm();
    const Eigen::Vector2d j(J.dot(t1), J.dot(t2));
    H += 2 * j * j.transpose();
  }
  const Eigen::Vector2d g(gradient.dot(t1), gradient.dot(t2));
  if (!(g.squaredNorm() > 0) || !g.allFinite()) return false;

  if (std::isfinite(dirichlet)) H.diagonal().array() += lambda * dirichlet;
  // A tiny ridge keeps H invertible where the log terms span one direction only.
  const Eigen::Vector2d d = detail::newton_step(H, g, 1e-9, longest);

  double alpha = 1;
  for (int k = 0; k < kBacktracks; ++k, alpha *= 0.5) {
    const Vec3 q = (p + alpha * (d(0) * t1 + d(1) * t2)).normalized();
    if (detail::move_towards(v, q, S, pr.rings, floor) <= 0) continue;
    if (local_energy(pr, S, v, row(S, v), lambda) < e0) return true;
    S.row(v) = p.transpose();  // the position reached is no better: back, and a shorter step
  }
  return false;
}

struct Totals {
  double logs = 0;          // Σ_f ln(A_f / T_f)²
  double mips = 0;          // Σ_f (MIPS_f - 2)
  double log2_abs = 0;      // Σ_f |log2(A_f / T_f)|
  std::int64_t failed = 0;  // faces not positive in floating point
  double value(double lambda) const { return failed > 0 ? kInfinity : logs + lambda * mips; }
};

// Serial sums in face order: the stage and stopping decisions must not depend on the thread count.
Totals totals(const Problem& pr, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  Totals t;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto i = static_cast<std::size_t>(f);
    double log, mips;
    if (!face_terms(row(S, F(f, 0)), row(S, F(f, 1)), row(S, F(f, 2)), pr.target[i], pr.face_cot[i],
                    log, mips)) {
      ++t.failed;
      continue;
    }
    t.logs += log * log;
    t.mips += mips;
    t.log2_abs += std::abs(log) / std::numbers::ln2;
  }
  return t;
}

Problem make_problem(const Mesh& centred, const detail::VertexRings& rings) {
  const Eigen::Index nf = centred.F.rows();
  Problem pr{rings, std::vector<double>(static_cast<std::size_t>(nf)),
             std::vector<Cot>(static_cast<std::size_t>(nf)), std::vector<Cot>(rings.pairs.size())};
  double total = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const auto i = static_cast<std::size_t>(f);
    const Vec3 x[3] = {row(centred.V, centred.F(f, 0)), row(centred.V, centred.F(f, 1)),
                       row(centred.V, centred.F(f, 2))};
    const double twice_area = (x[1] - x[0]).cross(x[2] - x[0]).norm();
    pr.target[i] = 0.5 * twice_area;
    total += pr.target[i];
    for (int k = 0; k < 3; ++k) {
      // cot of the angle at corner k: (u · w) / |u × w| for its two edges u, w.
      const Vec3 u = x[(k + 1) % 3] - x[k], w = x[(k + 2) % 3] - x[k];
      pr.face_cot[i][static_cast<std::size_t>(k)] = u.dot(w) / twice_area;
    }
  }
  for (double& T : pr.target) T *= 4 * std::numbers::pi / total;
  for (int v = 0; v < rings.size(); ++v) {
    for (auto s = rings.offset[v]; s < rings.offset[v + 1]; ++s) {
      const auto slot = static_cast<std::size_t>(s);
      const int f = rings.faces[slot];
      const int k = centred.F(f, 0) == v ? 0 : centred.F(f, 1) == v ? 1 : 2;
      const Cot& c = pr.face_cot[static_cast<std::size_t>(f)];
      pr.slot_cot[slot] = {c[static_cast<std::size_t>(k)], c[static_cast<std::size_t>((k + 1) % 3)],
                           c[static_cast<std::size_t>((k + 2) % 3)]};
    }
  }
  return pr;
}

}  // namespace

EquiarealResult optimise_equiareal(const Mesh& centred, Eigen::MatrixX3d& S,
                                   const OptimiseOptions& options) {
  const detail::VertexSweep sweeps =
      detail::vertex_sweep("optimise_equiareal", centred, S, options);
  const Problem pr = make_problem(centred, sweeps.rings);
  const auto faces = static_cast<double>(centred.F.rows());
  const double floor = detail::orientation_floor(options.floor_fraction, faces);

  EquiarealResult result;
  result.constraints = sweeps.constraints;
  Totals t = totals(pr, centred.F, S);
  result.objective_initial = t.log2_abs / faces;
  result.energy_initial = t.value(kLambda[0]);

  const int report_every = std::max(1, options.max_iterations / 100);
  std::size_t stage = 0;
  for (int sweep = 0; sweep < options.max_iterations; ++sweep) {
    const double lambda = kLambda[stage];
    const double before = t.value(lambda);
    const std::int64_t moved =
        detail::sweep_colour_classes(sweeps.colouring, detail::kParallelEquiarealClass,
                                     [&](int v) { return relax_vertex(pr, S, v, lambda, floor); });
    t = totals(pr, centred.F, S);
    if (moved > 0) ++result.iterations;
    result.moved_vertices += moved;
    const double after = t.value(lambda);
    if (options.progress && (sweep + 1) % report_every == 0)
      options.progress("optimise", static_cast<double>(sweep + 1) / options.max_iterations,
                       "equiareal sweep " + std::to_string(sweep + 1) + ": lambda " +
                           std::to_string(lambda) + ", energy " + std::to_string(after) +
                           ", mean |log2 area ratio| " + std::to_string(t.log2_abs / faces) + ", " +
                           std::to_string(moved) + " vertices moved");
    const bool flat = moved == 0 || !(before - after > options.tolerance * std::abs(before));
    const bool spent = sweep + 1 >= kStageEnd[stage] * options.max_iterations;
    if (flat || spent) {
      if (stage + 1 == kLambda.size()) {
        result.converged = flat;
        break;
      }
      ++stage;
    }
  }
  result.objective_final = t.log2_abs / faces;
  result.lambda_final = kLambda[stage];
  result.energy_final = t.value(kLambda[stage]);
  result.stages = static_cast<int>(stage) + 1;
  return result;
}

}  // namespace spheremorph
