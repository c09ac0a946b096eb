// sphere_optimise.h: the paper's constrained optimisation of a sphere map (§3.2), the
// area/angle variant the paper rejected, and ours: the equiareal objective (issue 10).
//
// All keep the feasible set strictly: every vertex stays on the unit sphere (eq. 1) and no step
// ever folds a positively oriented face (eq. 4: det[S0, S1, S2] > 0; each vertex move is clamped,
// and every moved face's orientation is checked with the exact predicate). A start with folded
// faces is accepted; those faces are never made worse, and the moves usually unfold them. Each
// iteration is one sweep over all vertices, O(#V + #F); vertices are processed by colour classes of
// a deterministic greedy colouring, so the result does not depend on the number of threads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {

/// A vertex that the equiareal optimisation pulls towards a point of the sphere (soft) or puts at
/// that point and holds there (hard): the feature stage's constrained remap (paper §5, eqs. 7-8).
struct SphereTarget {
  int vertex = 0;
  Eigen::Vector3d position = Eigen::Vector3d::UnitZ();  ///< a unit vector
  /// Soft: adds weight · |S(v) - position|² / ℓ² to the energy, ℓ² = 4π / #F (about the mean
  /// edge of an equiareal map: weight 1 prices a miss of one edge like one face whose area is
  /// e times its share). Not used by a hard target.
  double weight = 1;
  /// Hard: S(v) = position exactly (and held) once every face at v can be positive there; until
  /// then v is pulled with weight 1e3, the energy spreading the move over its neighbourhood.
  bool hard = false;
};

struct OptimiseOptions {
  int max_iterations = 300;  ///< sweeps
  double tolerance = 1e-5;   ///< stop when a sweep improves the mean cosine by less
  /// Targets M(v) of eq. 5 normalised to unit length (default) or the centred positions as they
  /// are (each vertex then weighs with its distance from the centre).
  bool unit_targets = true;
  /// No move takes a face's orientation det[S0, S1, S2] below this fraction of the mean over the
  /// faces (8π / #F for small faces), unless it is already below: then it may only grow.
  double floor_fraction = 1e-3;
  /// Below the floor a positive face may still shrink to this fraction of its value per move
  /// (0.5: crowded starts such as harmonic maps can spread out; 1: a face below the floor never
  /// gets thinner, for starts that are not crowded, such as the progressive one).
  double shrink = 0.5;
  /// Start by rotating the map rigidly to maximise the objective (kept only if no face folds).
  bool align_rotation = true;
  ProgressFn progress;  ///< reported under the stage "optimise"
  /// Equiareal objective only: S is already near the optimum of the energy (a finer level of
  /// the coarse-to-fine hierarchy): run only the last stage of λ, not the whole schedule.
  bool warm_start = false;
  /// Equiareal objective only, at most one per vertex: optimise_area refuses them
  /// (InvalidArgument), optimise_paper does not look at them.
  std::vector<SphereTarget> targets;
};

struct OptimiseResult {
  int iterations = 0;               ///< sweeps that moved at least one vertex
  bool converged = false;           ///< stopped by the tolerance rather than the cap
  std::int64_t constraints = 0;     ///< #V + 3 #F, as counted in the paper's tables
  double objective_initial = 0;     ///< the objective before (see each function)
  double objective_final = 0;       ///< and after
  std::int64_t moved_vertices = 0;  ///< vertex moves over all sweeps
};

/// The paper's objective, eq. 5, as a mean: (1/#V) Σ S(v) · M(v), M(v) = v's centred position,
/// unit length when `unit_targets`. 1 means every vertex sits in its own direction.
/// \pre S has #V rows.
/// Never throws.
double paper_objective(const Mesh& centred, const Eigen::MatrixX3d& S, bool unit_targets = true);

/// Maximises paper_objective over feasible maps (see optimise_paper.cpp for why maximise).
/// \pre `centred` is usable and in its normalisation frame; S is #V × 3 finite unit vectors.
///      Not checked (unlike optimise_area): a wrong size or index is undefined behaviour.
/// Never throws.
OptimiseResult optimise_paper(const Mesh& centred, Eigen::MatrixX3d& S,
                              const OptimiseOptions& options = {});

/// The variant of eqs. 2-3: equal face areas 4π/#F, angles in [0, π], maximise Σ cos(arc length)
/// over the edges. The area equalities are enforced by a penalty that grows over the sweeps; the
/// objective reported is the mean cosine of the edge arcs, and `area_error_max` the largest
/// relative deviation of a face's area from 4π/#F at the end.
struct AreaOptimiseResult : OptimiseResult {
  double area_error_max = 0;
};
/// \pre `centred` is usable and in its normalisation frame; S is #V × 3 finite unit vectors;
///      options.max_iterations, tolerance and floor_fraction are >= 0.
/// \throw Error(InvalidArgument) when S does not have #V rows, F has fewer than 4 faces or an
///        index out of range, S has a non-finite coordinate, one of those options is negative, or
///        options.targets is not empty.
AreaOptimiseResult optimise_area(const Mesh& centred, Eigen::MatrixX3d& S,
                                 const OptimiseOptions& options = {});

/// Ours: every face's share of the sphere driven towards its share of the surface, the angles
/// kept by a MIPS regulariser. Per face, T_f = 4π a_f / Σ a (a_f its area on `centred`) and
///   E_f = ln(A_f / T_f)² + λ (MIPS_f - 2),
/// A_f its spherical area on S, MIPS_f = σ1/σ2 + σ2/σ1 of the linear map from the mesh triangle to
/// the chord triangle on S; λ is lowered in stages 0.3, 0.1, 0.03; each iteration is one
/// whole-mesh step and one sweep of vertex steps (see optimise_equiareal.cpp). options.targets
/// add their pulls (SphereTarget).
/// `objective_initial` and `objective_final` are the mean over the faces (unweighted) of
/// |log2(A_f / T_f)| (0: equiareal); `energy_initial` is Σ_f E_f at the first λ, `energy_final` at
/// `lambda_final`, the λ of the last stage reached. options.max_iterations caps the sweeps of all
/// stages together (the first two get at most a quarter each); options.tolerance ends a stage;
/// options.floor_fraction as for the paper objective; shrink, unit_targets and align_rotation are
/// not used (the energy does not change under rotations).
struct EquiarealResult : OptimiseResult {
  double energy_initial = 0;
  double energy_final = 0;
  double lambda_final = 0;
  int stages = 0;        ///< stages entered (1 to 3)
  int global_steps = 0;  ///< whole-mesh steps taken (one is tried per iteration)
  /// Per target (in the order of options.targets), the angle in radians from S(v) to its position
  /// at the end; and the largest.
  std::vector<double> target_angle;
  double target_angle_max = 0;
  int targets_pinned = 0;  ///< hard targets held exactly at their position
};
/// \pre `centred` is usable and in its normalisation frame (no zero-area face); S is #V × 3
///      finite unit vectors, best a certified map (a folded face keeps the energy infinite around
///      it and is never made worse); options.max_iterations, tolerance and floor_fraction are >= 0.
/// \throw Error(InvalidArgument) when S does not have #V rows, F has fewer than 4 faces or an
///        index out of range, S has a non-finite coordinate, one of those options is negative, or
///        a target names a vertex out of range or twice, is not a unit vector, or has a weight
///        that is not finite and positive.
EquiarealResult optimise_equiareal(const Mesh& centred, Eigen::MatrixX3d& S,
                                   const OptimiseOptions& options = {});

}  // namespace spheremorph
