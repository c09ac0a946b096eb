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
// The three coordinates' solves run one per thread (the factorisation and the solves were a fifth
// of the map's instructions, all on one thread; in single precision they took as long).
// Step: the longest α along it (from the last step doubled) that keeps every face positive under
// the exact predicate (a face already folded may stay so) and lowers the total energy; halved up
// to 30 times. A face that folds at α does not halve the whole step: the steps of its corners are
// halved (and held at S below 1/1024), their faces looked at again, until none folds (at most 64
// rounds; then α is halved). Before, one thin face anywhere cut the step of every vertex: after
// each refinement of the coarse-to-fine hierarchy the first search ended at α ≈ 1e-6 after 20
// halvings, and α regrew by doubling, so on the horse's whole mesh the step stayed under 0.016
// and lowered the energy by 0.01-0.1% an iteration. With the corners held back the first step
// is taken at α = 1 (the horse's energy 1.9e6 -> 7.7e5), and the maps came out less distorted
// on every mesh measured (median |log2| of sphere_check, 300 iterations, λ = 0.03: horse 0.116 ->
// 0.094, hand 0.090 -> 0.062, penguin 0.163 -> 0.128, armadillo 0.099 -> 0.091), which paid for
// half the iterations of the finer levels (sphere_map.cpp).
// Pinned targets do not move. After a failed search the step is not tried for 1, then
// 2, 4, ... up to 16 iterations (every iteration again after a success): where the pressure is no
// descent direction (a remap at λ = 0.3 from a map optimised at 0.03) a search failed after up to
// 30 evaluations of the whole energy, each as dear as a sweep (horse onto horse with features:
// 18 evaluations per iteration in the remap against 2 in the maps, 118 ms an iteration against
// 43 ms).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/sparse_ldlt.h"
#include "sphere/equiareal_energy.h"
#include "spheremorph/core/mesh.h"

namespace spheremorph::detail {

struct GlobalStep {
  detail::SparseLDLT preconditioner;  ///< factored
  bool ok = false;                    ///< the factorisation succeeded
  double alpha = 1;                   ///< the step length to try first
  int skip = 0;                       ///< iterations left without a try (after a failed search)
  int wait = 1;                       ///< the skip after the next failure
  // Buffers, kept from one iteration to the next (allocating them each time page-faulted).
  Eigen::MatrixX3d pressure, direction, candidate;
  Eigen::MatrixX3d solved;
  FaceTerms candidate_terms;
  std::vector<char> was_positive;  ///< per face: positive on S (exact), while not all_positive
  bool all_positive = false;       ///< every face was positive on S: stays so
  std::vector<char> is_folded, face_mark, vertex_mark;
  std::vector<double> scale;  ///< per vertex: the share of the step it takes
  std::vector<int> folded, corners, faces;
};

/// Factors the preconditioner of `centred` (its cotangents, as in `pr`).
void prepare_global_step(const Mesh& centred, const EquiarealProblem& pr, GlobalStep& step);

/// One step on S, `terms` and `totals` those of S at entry and updated. False when no step was
/// found (S is unchanged) or the factorisation had failed.
bool take_global_step(const EquiarealProblem& pr, const Eigen::MatrixX3i& F, Eigen::MatrixX3d& S,
                      double lambda, GlobalStep& step, FaceTerms& terms, EquiarealTotals& totals);

}  // namespace spheremorph::detail
