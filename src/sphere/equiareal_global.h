// equiareal_global.h: the whole-mesh step of the equiareal optimisation, for what vertex-by-vertex
// sweeps do slowly: a region crowded as a whole, which single-vertex moves spread by about one ring
// per sweep.
//
// Direction: the pressure of every vertex (equiareal_energy.h: Σ_f ln(A_f / T_f) ∇A_f, each face
// pushing by its area, plus the target pulls), projected on the tangent planes and smoothed by a
// fixed Laplacian of the mesh, factored once: edge weights Σ_{f ∋ ij} (max(cot, 0) + 1) over its
// two faces (cot the mesh angle opposite; scale-free, as the cotangent Laplacian is in 2D),
// shifted by 1e-4 times its diagonal. The smooth modes come out amplified most, so the step moves
// whole regions. Measured against the plain energy gradient through a Laplacian weighted by 1/T_f
// (on human_man, 300 sweeps, median |log2| of sphere_check: 0.16 against 0.23, and 3.6 s against
// 6.0 s: the log gradient is swamped by the tiniest faces, whose 1/A_f makes every step tiny).
// Step: the longest along it (from the last step doubled) that keeps every face positive under
// the exact predicate (a face already folded may stay so) and lowers the total energy; halved up to
// 30 times. Pinned targets do not move. After a failed search the step is not tried for 1, then
// 2, 4, ... up to 16 iterations (every iteration again after a success): where the pressure is no
// descent direction (a remap at λ = 0.3 from a map optimised at 0.03) a search failed after up to
// 30 evaluations of the whole energy, each as dear as a sweep (horse onto horse with features:
// 18 evaluations per iteration in the remap against 2 in the maps, 118 ms an iteration against
// 43 ms).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "sphere/equiareal_energy.h"
#include "spheremorph/core/mesh.h"

namespace spheremorph::detail {

struct GlobalStep {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> preconditioner;  ///< factored
  bool ok = false;   ///< the factorisation succeeded
  double alpha = 1;  ///< the step length to try first
  int skip = 0;      ///< iterations left without a try (after a failed search)
  int wait = 1;      ///< the skip after the next failure
};

/// Factors the preconditioner of `centred` (its cotangents, as in `pr`).
void prepare_global_step(const Mesh& centred, const EquiarealProblem& pr, GlobalStep& step);

/// One step on S, `totals` those of S at entry and updated. False when no step was found (S is
/// unchanged) or the factorisation had failed.
bool take_global_step(const EquiarealProblem& pr, const Eigen::MatrixX3i& F, Eigen::MatrixX3d& S,
                      double lambda, GlobalStep& step, EquiarealTotals& totals);

}  // namespace spheremorph::detail
