// interpolate_arap.h: rotation-aware in-between shapes of a merged mesh (issue 13).
//
// The paper blends positions linearly, which collapses whatever turns between A and B: a bent
// limb or a rotated shape shrinks through the middle of the morph. ArapInterpolator interpolates
// the local rotations and stretches separately and rebuilds the positions by one sparse solve per
// frame, in the manner of as-rigid-as-possible shape interpolation (Alexa, Cohen-Or & Levin 2000),
// with per-vertex transformations rather than per-face ones so that the overlay's slivers (faces of
// almost no area, vertices that coincide) never have a matrix inverted:
//
// 1. The global similarity of A to B: the centroids (vertices weighted by their area on A and on
//    B), the scale s = sqrt(area B / area A), the rotation R (weighted Kabsch).
// 2. Per merged vertex i, the linear map F_i that best takes its ring's edge vectors on A to those
//    on B, with its unit normal on A taken to its normal on B (so a planar ring still has a full
//    frame), regularised towards s R where the ring has no extent (coincident vertices); its polar
//    decomposition F_i = R_i S_i; the local rotation Q_i = Rᵀ R_i as a rotation vector ω_i, with
//    the branch (ω or ω − 2π ω/|ω|) chosen by a walk over the mesh so that neighbours agree:
//    rotations beyond 180° stay consistent across the mesh.
// 3. At t: T_i(t) = s^t · exp(t log R) · exp(t ω_i) · ((1 − t) I + t S_i / s): the scale
//    geometric, the rotations on their shortest consistent path, the stretch linear. Each edge's
//    target vector is the mean of its two ends' T applied to its vector on A; the positions are
//    the least-squares fit of those edges, the graph Laplacian (weight 1 per edge: positive on any
//    mesh, slivers included) factored once per morph, with the weighted centroid on the straight
//    line from A's to B's. What the fit misses at t = 0 and t = 1 is added back linearly in t, so
//    the frames run continuously into the two ends, which are exact copies of PA and PB.
// 4. On a merged mesh from the overlay (one that carries FA and FB), steps 1-3 run on the two
//    input meshes, not on the merged one: A's vertices from their positions on A to theirs on B,
//    and B's likewise. The overlay's cells are slivers wherever the two maps' edges run close,
//    and on them a per-vertex frame is noise: frames fitted on the merged mesh kept its vertices
//    together at the ends but let them cross in between (spot → bunny: 2.4-3 times linear's
//    intersecting face pairs). The inputs are well shaped. Each merged vertex then follows its
//    face of A with its barycentric coordinates there (qa(t)), and its face of B (qb(t)); each
//    side adds back what it misses at the ends linearly in t (at t = 1 A's faces are chords of
//    B, at t = 0 B's faces chords of A), and the two are blended:
//    P(t) = (1 − t)(qa + (1 − t) ma0 + t ma1) + t (qb + (1 − t) mb0 + t mb1). Vertices close on
//    both ends are blends of nearly the same corners, so slivers stay slivers, as with linear.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "spheremorph/morph/interpolate.h"

namespace spheremorph {

/// How long the set-up took, and what it found.
struct ArapStats {
  double seconds_setup = 0;     ///< the local frames and the factorisation
  double seconds_factor = 0;    ///< the factorisation alone
  double scale = 1;             ///< s = sqrt(area B / area A)
  double rotation_degrees = 0;  ///< the angle of the global rotation R
  double max_local_degrees =
      0;  ///< the largest |ω_i|, in degrees (beyond 180 where a part turns so)
  double fit_a = 0, fit_b = 0;       ///< RMS distance of the raw fit at t = 0 and t = 1 (before the
                                     ///< correction), over the RMS distance of PA from its centroid
                                     ///< (the larger of the two inputs' when carried)
  bool carried = false;              ///< solved on the input meshes and carried over (step 4)
  std::int64_t solved_vertices = 0;  ///< the unknowns of the solve (both inputs' when carried)
  /// When carried: the RMS distance, over the merged vertices, from where one side's mesh puts
  /// them at its far end to where they are (ma1, mb0: A's faces as chords of B and B's of A),
  /// the larger of the two, relative to the RMS distance of PA from its centroid. 0 otherwise.
  double carry_detail = 0;
};

class ArapInterpolator final : public Interpolator {
 public:
  /// Carried from the inputs (step 4) when `merged` has FA and FB, as the overlay makes it;
  /// solved on the merged mesh itself otherwise.
  /// \pre `merged.F` indexes rows of PA and PB (#V × 3 each), the mesh is connected; FA and FB
  ///      (when present) are the faces the locations and sources of `merged` refer to.
  /// \throw Error(InvalidArgument) when PA and PB differ in rows, a face index is out of range,
  ///        a position is not finite, the mesh has no edge, or (carried) a merged vertex's face
  ///        or source is not one of the input meshes', or an input vertex is not a merged one.
  /// \throw Error(Internal) when a Laplacian cannot be factored (a mesh in several pieces).
  explicit ArapInterpolator(const MergedMesh& merged);
  /// Solved on (F, PA, PB) itself (steps 1-3); the same preconditions and errors.
  ArapInterpolator(const Eigen::MatrixX3i& F, Eigen::MatrixX3d PA, Eigen::MatrixX3d PB);
  ~ArapInterpolator() override;
  /// "arap". Never throws.
  std::string name() const override { return "arap"; }
  /// The shape at t; exactly PA at t = 0 and PB at t = 1. Deterministic for any thread count.
  /// \throw Error(InvalidArgument) unless 0 <= t <= 1 (NaN included).
  Eigen::MatrixX3d positions(double t) const override;
  const ArapStats& stats() const { return stats_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  ArapStats stats_;
};

}  // namespace spheremorph
