// equiareal_energy.h: the energy of the equiareal objective (optimise_equiareal.cpp), face by
// face and vertex by vertex, with the targets of SphereTarget; shared by the vertex sweeps and the
// whole-mesh step (equiareal_global.cpp).
//
// Per face f of mesh area a_f, the target spherical area T_f = 4π a_f / Σ a and
//   E_f = ln(A_f / T_f)² + λ (MIPS_f - 2),
// A_f its spherical area on the map S (Van Oosterom-Strackee, sphere/spherical.h, the determinant
// of face (p, a, b) evaluated as p · ((a - p) × (b - p)): the plain triple product p · (a × b)
// rounds to the wrong sign for the tiniest faces), MIPS_f = Σ_i w_i |d_i|² / (2 C_f) =
// σ1/σ2 + σ2/σ1 >= 2 with d_i the edges of the chord triangle on S, C_f its area and w_i the
// cotangent of the mesh angle opposite edge i. Per target t of vertex v,
//   E_t = w_t |S(v) - q_t|² / ℓ²,  ℓ² = 4π / #F
// (ℓ about the mean edge of an equiareal map: w_t = 1 prices a miss of one edge like one face whose
// area is e times its share). A hard target weighs kHardWeight until it is pinned; once pinned
// its vertex no longer moves and its term is zero.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sphere/sphere_rings.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph::detail {

inline constexpr double kHardWeight = 1e3;  ///< the weight of a hard target until it is pinned
inline constexpr double kInfiniteEnergy = std::numeric_limits<double>::infinity();

using Cot = std::array<double, 3>;

struct EquiarealProblem {
  const VertexRings& rings;
  std::vector<double> target;  ///< T_f, per face
  std::vector<Cot> face_cot;   ///< per face: the cotangents of the mesh angles at its corners
  std::vector<Cot> slot_cot;   ///< per ring slot (v, a, b): those at v, a, b
  std::vector<SphereTarget> targets;
  std::vector<int> target_of;  ///< per vertex: its index in `targets`, or -1
  std::vector<char> pinned;    ///< per target: a hard target held at its position
  double inverse_scale = 0;    ///< 1 / ℓ² = #F / 4π
};

/// \pre `centred` has no zero-area face; `targets` passed check_targets.
EquiarealProblem make_equiareal_problem(const Mesh& centred, const VertexRings& rings,
                                        const std::vector<SphereTarget>& targets);

/// Throws Error(InvalidArgument) for a target vertex out of range or given twice, a position that
/// is not a finite unit vector (to 1e-9), or a weight that is not finite and positive.
void check_targets(const std::vector<SphereTarget>& targets, std::int64_t vertex_count);

/// The weight of target t now: its own (soft), kHardWeight (hard, not yet pinned), 0 (pinned).
double target_weight(const EquiarealProblem& pr, int t);

/// The sums over the whole map (over fixed blocks of faces, in block order: the stage and
/// stopping decisions must not depend on the thread count).
struct EquiarealTotals {
  double logs = 0;          ///< Σ_f ln(A_f / T_f)²
  double mips = 0;          ///< Σ_f (MIPS_f - 2)
  double targets = 0;       ///< Σ_t E_t
  double log2_abs = 0;      ///< Σ_f |log2(A_f / T_f)|
  std::int64_t failed = 0;  ///< faces not positive in floating point
  double value(double lambda) const {
    return failed > 0 ? kInfiniteEnergy : logs + lambda * mips + targets;
  }
};

/// The two terms of each face on the map as it stands, ln(A_f / T_f) and MIPS_f - 2 (both NaN
/// where the face is not positive in floating point). The optimiser keeps them up to date as S
/// changes (a vertex step writes its faces' new terms, a whole-mesh step all of them), so that
/// the local models, the pressure and the totals read them instead of evaluating every face
/// again: the logarithm was a fifth of the horse's map (perf, 2026-12-24), evaluated about 22
/// times per vertex and iteration.
struct FaceTerms {
  std::vector<double> log, mips;
  bool positive(std::size_t f) const { return !std::isnan(log[f]); }
};

/// The face terms of S (in parallel over fixed blocks of faces; the same bits for any number of
/// threads) and their totals.
EquiarealTotals evaluate_faces(const EquiarealProblem& pr, const Eigen::MatrixX3i& F,
                               const Eigen::MatrixX3d& S, FaceTerms& terms);

/// The totals of `terms` (which must be those of S) and of the targets on S.
EquiarealTotals equiareal_totals(const EquiarealProblem& pr, const FaceTerms& terms,
                                 const Eigen::MatrixX3d& S);

/// Σ_{f ∋ v} E_f + E_t (t the target of v, if any) with v at p; infinite when a face is not
/// positive in floating point. With `slot_terms`, receives the terms of v's faces, ring slot by
/// ring slot (log, MIPS - 2), for FaceTerms once the position is kept.
double local_energy(const EquiarealProblem& pr, const Eigen::MatrixX3d& S, int v,
                    const Eigen::Vector3d& p, double lambda,
                    std::vector<std::array<double, 2>>* slot_terms = nullptr);

/// The local energy of v and its quadratic model on the tangent plane (t1, t2) at p.
struct LocalModel {
  Eigen::Vector3d p, t1, t2;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< in R³ (not projected)
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();         ///< Gauss-Newton, positive semidefinite
  double energy = 0;                                   ///< as local_energy at S(v)
  double longest = 0;                                  ///< the longest chord from v to a neighbour
};
/// The logs of v's faces are read from `terms` (those of S).
LocalModel local_model(const EquiarealProblem& pr, const FaceTerms& terms,
                       const Eigen::MatrixX3d& S, int v, double lambda);

/// The direction of the whole-mesh step at v: Σ_{f ∋ v} ln(A_f / T_f) ∇A_f (the pressure that
/// grows the faces below their share and shrinks those above, each face by its area rather than
/// its log, so that the tiniest faces do not swamp it) plus the pull of v's target, in R³.
/// The logs are read from `terms` (those of S); a face not positive pushes nothing.
Eigen::Vector3d pressure(const EquiarealProblem& pr, const FaceTerms& terms,
                         const Eigen::MatrixX3d& S, int v);

}  // namespace spheremorph::detail
