// spectral.h: the low end of a mesh's Laplace-Beltrami spectrum, and ZoomOut (Melzi et al. 2019),
// which refines a vertex-to-vertex map between two meshes by growing a functional map between their
// bases. The dense refinement of the feature stage uses it to correct the pairs that its bent
// shapes slide along each other (docs/features.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

/// The k smallest eigenpairs of L φ = λ M φ on the mesh scaled to unit area (L the cotangent
/// Laplacian, M the lumped mass: a third of each incident face's area), so that the figures do not
/// depend on the mesh's size (λ_i ≈ 4π i on any shape, Weyl's law).
struct LaplaceBasis {
  Eigen::VectorXd values;   ///< k, ascending; values(0) ≈ 0 (the constants)
  Eigen::MatrixXd vectors;  ///< #V × k, M-orthonormal: Σ_v mass(v) φ_i(v) φ_j(v) = δ_ij
  Eigen::VectorXd mass;     ///< #V, the unit-area mesh's lumped mass (sums to 1)
  /// Per eigenpair, |L φ − λ M φ|_{M⁻¹}: how far from exact the pair is (the eigenvalue's units).
  Eigen::VectorXd residual;
};

/// The basis by shift-invert Lanczos with full reorthogonalisation: one factorisation of L + σM
/// (σ = 4π k, about λ_k by Weyl's law), `krylov` solves (0: 3k + 50), the
/// Ritz pairs of the k largest values of (L + σM)⁻¹M. Deterministic (a fixed start vector).
/// \pre `mesh` is closed, manifold and connected, with faces of positive area.
/// \throw Error(InvalidArgument) for k < 1, k ≥ #V or krylov in [1, k]; Error(Internal) when the
///   factorisation fails.
LaplaceBasis laplace_basis(const Mesh& mesh, int k, int krylov = 0);

struct ZoomOutOptions {
  int k_start = 10;  ///< the functional map's first size
  int k_end = 100;   ///< its last size (at most both bases' sizes)
  int k_step = 5;
};

struct ZoomOutResult {
  /// The functional map of the last size: C (k_end × k_end) carries coefficients of a function on
  /// B to those of the function it becomes on A, C = Φ_Aᵀ M_A Π Φ_B for the map Π of A onto B.
  Eigen::MatrixXd C;
  std::vector<std::int32_t> b_of_a;  ///< per vertex of A, its vertex of B (the refined map)
};

/// ZoomOut: from a map of A's vertices onto B's, for k = k_start, k_start + k_step, …, k_end: the
/// functional map C of size k of the current map, then every vertex a of A to the vertex b of B
/// whose embedding C·Φ_B(b) is nearest Φ_A(a). Each step keeps the map smooth at a larger scale;
/// the first, small bases correct large slides. Nearest exactly (a k-d tree) up to 16 functions;
/// beyond, where a k-d tree prunes little, by steepest descent over B's vertex graph from the
/// last step's vertex (to the best of its 1-ring, then of its 2-ring, until neither is nearer).
/// \pre basis_a, basis_b are A's and B's; b_of_a has A's #V entries, each a vertex of B.
/// \throw Error(InvalidArgument) for options out of range or a map of the wrong size or range.
ZoomOutResult zoomout(const Mesh& A, const LaplaceBasis& basis_a, const Mesh& B,
                      const LaplaceBasis& basis_b, std::vector<std::int32_t> b_of_a,
                      const ZoomOutOptions& options = {});

/// Per given vertex of B (rows_b), its vertex of A under the functional map C (the adjoint
/// direction of ZoomOutResult::b_of_a): the a whose Φ_A(a) is nearest C·Φ_B(b), searched as
/// zoomout does, from seeds_a (one per row: a vertex of A near the answer).
/// \throw Error(InvalidArgument) for seeds not one per row, or C not square or larger than a basis.
std::vector<std::int32_t> a_of_b(const Mesh& A, const LaplaceBasis& basis_a,
                                 const LaplaceBasis& basis_b, const Eigen::MatrixXd& C,
                                 const std::vector<Eigen::Index>& rows_b,
                                 const std::vector<std::int32_t>& seeds_a);

}  // namespace spheremorph
