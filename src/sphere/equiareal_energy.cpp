// equiareal_energy.cpp: the equiareal energy, its local models and totals (see equiareal_energy.h).
#include "sphere/equiareal_energy.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/blocked.h"
#include "sphere/optimise_common.h"
#include "sphere/spherical.h"
#include "spheremorph/core/errors.h"

namespace spheremorph::detail {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kAreaFloor = 1e-6;
/// The faces per block of evaluate_faces and equiareal_totals (core/blocked.h: it decides how the
/// totals are rounded, so keep it).
constexpr std::int64_t kFaceBlock = 4096;

Vec3 row(const Eigen::MatrixX3d& S, int v) { return S.row(v).transpose(); }

/// The two terms of face (p, a, b) with target area T and cotangents w (at p, a, b): ln(A / T)
/// and MIPS - 2. False when the face is not positive in floating point (A or C not > 0).
bool face_terms(const Vec3& p, const Vec3& a, const Vec3& b, double T, const Cot& w, double& log,
                double& mips) {
  const Vec3 n = (a - p).cross(b - p);
  const double A = spherical_area_fast(p.dot(n), spherical_denominator(p, a, b));
  const double twice_c = n.norm();
  if (!(A > 0) || !(twice_c > 0)) return false;
  log = std::log(A / T);
  const double q =
      w[0] * (b - a).squaredNorm() + w[1] * (p - b).squaredNorm() + w[2] * (a - p).squaredNorm();
  mips = q / twice_c - 2;
  return true;
}

/// ∇_p A of face (p, a, b), from A = 2 atan2(N, D): ∇N = a × b = p × (b - a) + (a - p) × (b - p),
/// ∇D = a + b. Also returns A.
Vec3 area_gradient(const Vec3& p, const Vec3& a, const Vec3& b, double& A) {
  const Vec3 n = (a - p).cross(b - p);
  const double N = p.dot(n), D = spherical_denominator(p, a, b);
  A = spherical_area_fast(N, D);
  return 2 * (D * (p.cross(b - a) + n) - N * (a + b)) / (N * N + D * D);
}

}  // namespace

void check_targets(const std::vector<SphereTarget>& targets, std::int64_t vertex_count) {
  std::vector<char> seen(static_cast<std::size_t>(std::max<std::int64_t>(vertex_count, 0)), 0);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const SphereTarget& x = targets[t];
    const std::string which =
        "target " + std::to_string(t) + " (vertex " + std::to_string(x.vertex) + ")";
    if (x.vertex < 0 || x.vertex >= vertex_count)
      throw Error(ErrorCode::InvalidArgument,
                  which + ": no such vertex (the mesh has " + std::to_string(vertex_count) + ")");
    if (seen[static_cast<std::size_t>(x.vertex)]++)
      throw Error(ErrorCode::InvalidArgument, which + ": the vertex has a target already");
    if (!x.position.allFinite() || std::abs(x.position.norm() - 1) > 1e-9)
      throw Error(ErrorCode::InvalidArgument, which + ": the position is not a unit vector");
    if (!(x.weight > 0) || !std::isfinite(x.weight))
      throw Error(ErrorCode::InvalidArgument, which + ": the weight must be finite and positive");
  }
}

EquiarealProblem make_equiareal_problem(const Mesh& centred, const VertexRings& rings,
                                        const std::vector<SphereTarget>& targets) {
  const Eigen::Index nf = centred.F.rows();
  EquiarealProblem pr{rings,
                      std::vector<double>(static_cast<std::size_t>(nf)),
                      std::vector<Cot>(static_cast<std::size_t>(nf)),
                      std::vector<Cot>(rings.pairs.size()),
                      targets,
                      std::vector<int>(static_cast<std::size_t>(rings.size()), -1),
                      std::vector<char>(targets.size(), 0),
                      static_cast<double>(nf) / (4 * std::numbers::pi)};
  double total = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const auto i = static_cast<std::size_t>(f);
    const Vec3 x[3] = {row(centred.V, centred.F(f, 0)), row(centred.V, centred.F(f, 1)),
                       row(centred.V, centred.F(f, 2))};
    pr.target[i] = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
    total += pr.target[i];
  }
  // A usable mesh has no zero-area face; a coarse level of the progressive hierarchy (whose
  // collapses look at the connectivity only) may have near-degenerate ones: their targets and
  // cotangents are taken at a floor of kAreaFloor of the mean face.
  const double floor = kAreaFloor * total / static_cast<double>(std::max<Eigen::Index>(nf, 1));
  for (Eigen::Index f = 0; f < nf; ++f) {
    const auto i = static_cast<std::size_t>(f);
    const Vec3 x[3] = {row(centred.V, centred.F(f, 0)), row(centred.V, centred.F(f, 1)),
                       row(centred.V, centred.F(f, 2))};
    if (pr.target[i] < floor) {
      total += floor - pr.target[i];
      pr.target[i] = floor;
    }
    const double twice_area = 2 * pr.target[i];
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
  for (std::size_t t = 0; t < targets.size(); ++t)
    pr.target_of[static_cast<std::size_t>(targets[t].vertex)] = static_cast<int>(t);
  return pr;
}

double target_weight(const EquiarealProblem& pr, int t) {
  const auto i = static_cast<std::size_t>(t);
  if (pr.pinned[i]) return 0;
  return pr.targets[i].hard ? kHardWeight : pr.targets[i].weight;
}

double local_energy(const EquiarealProblem& pr, const Eigen::MatrixX3d& S, int v, const Vec3& p,
                    double lambda, std::vector<std::array<double, 2>>* slot_terms) {
  const std::int64_t first = pr.rings.offset[v];
  if (slot_terms) slot_terms->resize(static_cast<std::size_t>(pr.rings.offset[v + 1] - first));
  double e = 0;
  for (auto s = first; s < pr.rings.offset[v + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    const auto& [a, b] = pr.rings.pairs[slot];
    double log, mips;
    if (!face_terms(p, row(S, a), row(S, b),
                    pr.target[static_cast<std::size_t>(pr.rings.faces[slot])], pr.slot_cot[slot],
                    log, mips))
      return kInfiniteEnergy;
    e += log * log + lambda * mips;
    if (slot_terms) (*slot_terms)[static_cast<std::size_t>(s - first)] = {log, mips};
  }
  if (const int t = pr.target_of[static_cast<std::size_t>(v)]; t >= 0)
    e += target_weight(pr, t) * pr.inverse_scale *
         (p - pr.targets[static_cast<std::size_t>(t)].position).squaredNorm();
  return e;
}

LocalModel local_model(const EquiarealProblem& pr, const FaceTerms& terms,
                       const Eigen::MatrixX3d& S, int v, double lambda) {
  LocalModel m;
  m.p = row(S, v);
  const Vec3& p = m.p;
  tangent_basis(p, m.t1, m.t2);
  double dirichlet = 0;
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    const auto& [ia, ib] = pr.rings.pairs[slot];
    const Vec3 a = row(S, ia), b = row(S, ib);
    const Cot& w = pr.slot_cot[slot];
    const auto f = static_cast<std::size_t>(pr.rings.faces[slot]);
    m.longest = std::max(m.longest, (a - p).norm());  // each neighbour is the first of one pair
    // face_terms and the gradients of ln A (as area_gradient) and of MIPS in one pass.
    const Vec3 n = (a - p).cross(b - p);
    const double N = p.dot(n), D = spherical_denominator(p, a, b);
    const double A = spherical_area_fast(N, D);
    const double twice_c = n.norm();
    if (!(A > 0) || !(twice_c > 0)) {
      m.energy = kInfiniteEnergy;
      continue;
    }
    // The face's log as kept (evaluated from another corner, or rounded differently, it may not
    // be there: then afresh).
    const double log = terms.positive(f) ? terms.log[f] : std::log(A / pr.target[f]);
    const double q =
        w[0] * (b - a).squaredNorm() + w[1] * (p - b).squaredNorm() + w[2] * (a - p).squaredNorm();
    const double mips = q / twice_c - 2;
    m.energy += log * log + lambda * mips;
    const Vec3 J = 2 * (D * (p.cross(b - a) + n) - N * (a + b)) / ((N * N + D * D) * A);  // ∇ ln A
    const Vec3 dq = 2 * w[1] * (p - b) + 2 * w[2] * (p - a);
    const Vec3 dc = (a - b).cross(n / twice_c);  // ∇|n| = ∇(2 C)
    m.gradient += 2 * log * J + lambda * (dq / twice_c - (q / (twice_c * twice_c)) * dc);
    // MIPS = Q / (2 C): Q's Hessian in p is 2 (w_a + w_b) I, and w_a + w_b = cot α + cot β > 0.
    dirichlet += 2 * (w[1] + w[2]) / twice_c;
    const Eigen::Vector2d j(J.dot(m.t1), J.dot(m.t2));
    m.H += 2 * j * j.transpose();
  }
  if (std::isfinite(dirichlet)) m.H.diagonal().array() += lambda * dirichlet;
  if (const int t = pr.target_of[static_cast<std::size_t>(v)]; t >= 0) {
    const double k = target_weight(pr, t) * pr.inverse_scale;
    const Vec3 miss = p - pr.targets[static_cast<std::size_t>(t)].position;
    m.energy += k * miss.squaredNorm();
    m.gradient += 2 * k * miss;
    m.H.diagonal().array() += 2 * k;
  }
  return m;
}

EquiarealTotals evaluate_faces(const EquiarealProblem& pr, const Eigen::MatrixX3i& F,
                               const Eigen::MatrixX3d& S, FaceTerms& terms) {
  const std::int64_t n = F.rows();
  terms.log.resize(static_cast<std::size_t>(n));
  terms.mips.resize(static_cast<std::size_t>(n));
  const std::int64_t blocks = block_count(n, kFaceBlock);
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const BlockRange r = block_range(b, n, kFaceBlock);
    for (std::int64_t f = r.begin; f < r.end; ++f) {
      const auto i = static_cast<std::size_t>(f);
      double log, mips;
      if (!face_terms(row(S, F(f, 0)), row(S, F(f, 1)), row(S, F(f, 2)), pr.target[i],
                      pr.face_cot[i], log, mips))
        log = mips = std::numeric_limits<double>::quiet_NaN();
      terms.log[i] = log;
      terms.mips[i] = mips;
    }
  }
  return equiareal_totals(pr, terms, S);
}

EquiarealTotals equiareal_totals(const EquiarealProblem& pr, const FaceTerms& terms,
                                 const Eigen::MatrixX3d& S) {
  const auto n = static_cast<std::int64_t>(terms.log.size());
  EquiarealTotals t = blocked_reduce<EquiarealTotals>(
      n, kFaceBlock,
      [&](EquiarealTotals& part, std::int64_t begin, std::int64_t end) {
        for (auto f = static_cast<std::size_t>(begin); f < static_cast<std::size_t>(end); ++f) {
          if (!terms.positive(f)) {
            ++part.failed;
            continue;
          }
          const double log = terms.log[f];
          part.logs += log * log;
          part.mips += terms.mips[f];
          part.log2_abs += std::abs(log) / std::numbers::ln2;
        }
      },
      [](EquiarealTotals& total, const EquiarealTotals& part) {
        total.logs += part.logs;
        total.mips += part.mips;
        total.log2_abs += part.log2_abs;
        total.failed += part.failed;
      });
  for (std::size_t k = 0; k < pr.targets.size(); ++k)
    t.targets += target_weight(pr, static_cast<int>(k)) * pr.inverse_scale *
                 (row(S, pr.targets[k].vertex) - pr.targets[k].position).squaredNorm();
  return t;
}

Vec3 pressure(const EquiarealProblem& pr, const FaceTerms& terms, const Eigen::MatrixX3d& S,
              int v) {
  const Vec3 p = row(S, v);
  Vec3 g = Vec3::Zero();
  for (auto s = pr.rings.offset[v]; s < pr.rings.offset[v + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    const auto& [ia, ib] = pr.rings.pairs[slot];
    const auto f = static_cast<std::size_t>(pr.rings.faces[slot]);
    if (!terms.positive(f)) continue;
    double A;
    const Vec3 dA = area_gradient(p, row(S, ia), row(S, ib), A);
    if (!(A > 0)) continue;
    g += terms.log[f] * dA;
  }
  if (const int t = pr.target_of[static_cast<std::size_t>(v)]; t >= 0) {
    // The pull in the same units as the pressure (|∇A| is about ℓ): 2 w ℓ (p - q).
    g += 2 * target_weight(pr, t) / std::sqrt(pr.inverse_scale) *
         (p - pr.targets[static_cast<std::size_t>(t)].position);
  }
  return g;
}

}  // namespace spheremorph::detail
