// registration.h: B brought onto A as a whole (a similarity, robust to a wrong start) and then
// bent onto it (a smooth displacement field): what the dense refinement of `--features auto`
// pairs vertices on (docs/features.md).
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"
#include "spheremorph/features/correspondence.h"

namespace spheremorph {

struct Registration {
  Similarity b_to_a;
  double score = 0;        ///< trimmed symmetric mean distance of the samples, over √area(A)
  int candidates = 0;      ///< starts tried
  bool from_start = true;  ///< the given start won (else one of the moment alignments)
};

/// The similarity of B onto A: `start` and the 24 moment alignments (centroids, every proper
/// assignment of B's principal axes to A's, scale √(area A / area B)), each refined by trimmed
/// ICP (pairs of up to 512 vertices of B with their nearest of up to 2048 vertices of A whose
/// normals agree, the farthest quarter dropped, Umeyama; ten rounds), the best by its score.
/// Deterministic. \pre A and B are usable meshes.
Registration register_similarity(const Mesh& A, const Mesh& B, const Similarity& start);

/// B's vertices (given already moved onto A, at X) bent onto A by a Laplacian-regularised
/// non-rigid ICP over `samples` vertices of B: each pulled to its nearest vertex of A (normals
/// agreeing, the farthest quarter dropped), the displacements spread over B by minimising
/// λ Σ_edges |D_i − D_j|² + Σ_sampled |D_b − d_b|² (d_b the pull towards A; 0 for a sample
/// without one this round: the farthest quarter and those whose normals disagree), λ lowered from
/// stiff to supple (30, 10, 3, 1, times #V / samples), five rounds each. Returns the bent positions
/// (#V × 3). Reports each of its four factorisations and twenty rounds under the stage "bend"
/// (on a million vertices of B it takes minutes).
Eigen::MatrixX3d bend_onto(const Mesh& A, const Mesh& B, Eigen::MatrixX3d X, int samples,
                           const ProgressFn& progress = {});

}  // namespace spheremorph
