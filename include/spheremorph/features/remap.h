// remap.h: the constrained map of B (paper §5, the last step of Figure 6): B's certified sphere
// map re-optimised so that each paired vertex of B moves onto its partner's position on A's
// sphere, with no face ever folded (docs/features.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {

/// A vertex of A and a vertex of B that should meet on the sphere.
struct VertexPair {
  std::int32_t a = 0, b = 0;
  double weight = 1;  ///< the soft target's weight (SphereTarget::weight)
};

struct RemapOptions {
  int max_iterations = 150;  ///< sweeps of the equiareal optimiser with the targets
  /// Each target's pull, times the pair's own weight (SphereTarget: 1 prices a miss of one mean
  /// edge like one face whose area is e times its share).
  double weight = 4;
  /// Map B afresh instead of re-optimising map_b: the progressive start, coarse to fine, with the
  /// targets on every level's vertices (the coarsest level turned onto them first), then the whole
  /// mesh, as map_to_sphere makes an equiareal map (its own iteration counts; max_iterations is
  /// not used). A remap from map_b moves a region one ring per sweep; here the large moves are
  /// made on the coarse levels, where they are cheap. On the human pair's dense refinement:
  /// 0.65% mean error in 1.0 s against 1.81% in 0.93 s for one remap of 150 sweeps from map_b
  /// (docs/features.md). Falls back to the remap from map_b if the progressive start fails.
  bool coarse_to_fine = false;
  ProgressFn progress;  ///< reported under the stage "remap"
};

struct RemapResult {
  SphereMap map;  ///< B's new map, certified (the same frame as the map it started from)
  /// Applied to B's map first (coarse_to_fine: the rotation that map_b would have been given; the
  /// new map is made in the pairs' frame).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  bool coarse_to_fine = false;  ///< the map was made afresh, coarse to fine
  /// Per pair given to remap_to_pairs, in its order, the angle (radians) between S_B(b) and
  /// S_A(a): after the rotation, before the remap, and at the end.
  std::vector<double> angle_rotated, angle_final;
  double seconds = 0;
};

/// Rotates B's map so that the paired points agree as well as a rotation can (Kabsch on the unit
/// vectors), then re-optimises it with the equiareal objective plus one soft target per pair (B's
/// vertex pulled to S_A(a), eq. 8). The energy keeps every face's area share and angles near the
/// surface's, which holds the arcs near their unconstrained values (the role of eq. 7).
/// The result passes the same exact certificate as every map.
/// \pre map_b is a certified map of B (what map_to_sphere returns), S_a a certified map of A.
/// \throw Error(InvalidArgument) for a pair naming a vertex out of range, a vertex of B twice, or
///   a weight that is not finite and positive; Error(NotCertified) when the result fails its
///   certificate (never expected: every step keeps every face positive).
RemapResult remap_to_pairs(const Mesh& B, const SphereMap& map_b, const Eigen::MatrixX3d& S_a,
                           const std::vector<VertexPair>& pairs, const RemapOptions& options = {});

/// B's map kept as it is (no rotation, no remap), with each pair's angle on it, as remap_to_pairs
/// reports them (angle_rotated = angle_final): for a refinement whose remap would not help.
/// \pre every pair names a vertex of S_a and of map_b.
RemapResult keep_map(const SphereMap& map_b, const Eigen::MatrixX3d& S_a,
                     const std::vector<VertexPair>& pairs);

}  // namespace spheremorph
