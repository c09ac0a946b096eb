// sphere_pose.h: B posed onto A through the two sphere maps, for partners that no similarity
// lays on A (a part bent by tens of degrees): the rotation of B's sphere onto A's that makes the
// maps' correspondence the most nearly rigid piece by piece, and B bent by the local rotations
// that correspondence implies (docs/features.md, section 6).
//
// The maps are intrinsic enough for this: on the bent, stretched and subdivided partners of
// ground truth 2, the two equiareal maps under the best rotation put each vertex 6.6% (spot) and
// 7.2% (bunny) of √area from its true partner, while every similarity of B onto A leaves an end
// tens of degrees off.
#pragma once

#include <Eigen/Core>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

struct SpherePoseOptions {
  int samples = 2000;    ///< vertices of B sampled (evenly by index) for the fits
  int patches = 200;     ///< patch centres among them (farthest points on B's sphere)
  double radius = 30;    ///< a patch: the samples within this many degrees of its centre
  double hold = 0.1;     ///< the pull of each sample to its partner, against the edges' 1
  int candidates = 150;  ///< rotations tried (evenly over SO(3)) before the best are refined
  /// The best candidates refined by a pattern search down to 1.5°. 6 rather than 3 (2026-12-24):
  /// on ground truth 2's max_planck the right turn is refined from the 4th-6th best candidate
  /// (fit 0.88% -> 0.53%, ambiguity 0.94 -> 0.71, so it is posed: 29.7% -> 3.3%), at about 1.6
  /// times the poses (about 530 against 340); the other partners and the different shapes of
  /// docs/features.md keep their turns and their ambiguities (0.90-0.95).
  int refined = 6;
  /// The weight of the pose's stretch in the score the search minimises (fit + this × stretch).
  /// A pose can be pulled onto A from almost any turn, since the samples hold it to their
  /// partners: on ground truth 2's hand a wrong turn (the fingers on the wrong fingers, 34% of
  /// √area from the true partners) fitted A as well as the right one (1.21% against 1.15%), but
  /// its edges were 47% off B's own turned edges against about 28% for the right turn. Measured
  /// (2026-12-24, mean error of ground truth 2; weight 0 / 0.02 / 0.03 / 0.05): hand 34.4 / 6.4 /
  /// 6.4 / 6.0%, max_planck 3.3 / 3.4 / 4.2 / 4.4%, penguin 7.2 / 7.8 / 7.8 / 7.8%, spot 2.4 /
  /// 2.4 / 2.4 / 2.4%, bunny_small 10.5 / 10.6 / 10.6 / 10.6%; the eight different-shape pairs of
  /// docs/features.md stay ambiguous (0.91-0.96 at 0.02). 0: the fit alone, as before.
  double stretch_weight = 0.02;
  /// A B of more vertices than this is searched on a proxy of this many: that many of its
  /// vertices (evenly by index) with the triangles of their points on B's sphere (the convex hull
  /// of points on a sphere is their Delaunay triangulation there, so the proxy is a coarse
  /// remeshing of B through its map). The candidates and the refinement are scored on it, and
  /// only the chosen turn poses the whole of B: every pose solves over all its vertices, and on a
  /// B of 241k vertices the search took 34-38 s (2026-12-25), against 1-2 s for 7k-31k.
  int proxy_vertices = 50000;
};

struct SpherePose {
  /// B's sphere rotated by this lies on A's sphere as the posed correspondence uses it.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::MatrixX3d X;  ///< B's vertices posed onto A (#V × 3)
  /// The symmetric mean distance between the posed B and A (up to `samples` vertices of B and
  /// 1000 of A), over √area(A).
  double fit = 0;
  /// How far the posed edges are from B's own edges turned by their patches' rotations and
  /// scaled: sqrt(Σ |(X_i − X_j) − e_ij|² / Σ |e_ij|²) over B's edges (0: B only turned piece by
  /// piece, nothing stretched).
  double stretch = 0;
  /// What the search minimises: fit + SpherePoseOptions::stretch_weight × stretch.
  double score = 0;
  /// search_sphere_pose only: the best score among the candidate rotations (unrefined) more than
  /// 60° from `rotation`, and score / that (at most 1). A bent copy of A has one clearly best turn
  /// (0.57–0.81 on ground truth 2's partners); a different shape scores several turns about as
  /// well (0.91–0.96 on eight pairs of the shared meshes, docs/features.md). 1 when there is no
  /// such candidate.
  double runner_up_score = 0, ambiguity = 1;
  int evaluations = 0;  ///< rotations whose pose was computed
};

/// B posed onto A for one rotation R of its sphere (with its fit, stretch and score): each sampled
/// vertex b of B takes as partner
/// the vertex of A nearest R·S_B(b) on the sphere; each patch of samples gets the rotation that
/// best carries its vertices onto their partners (Kabsch); every vertex of B takes its nearest
/// patch's rotation, and the posed B is the least-squares solution of
/// Σ_edges |(X_i − X_j) − s·½(R_i + R_j)(B_i − B_j)|² + hold · Σ_samples |X_b − partner(b)|²,
/// s = √(area A / area B): B's own edges, turned piece by piece, placed by the partners.
/// \pre A and B are usable meshes, S_a and S_b their certified maps, and `options` within the
///      ranges search_sphere_pose checks (not checked here).
/// \throw Error(Internal) when the edge system cannot be factorised.
SpherePose pose_on_spheres(const Mesh& A, const Eigen::MatrixX3d& S_a, const Mesh& B,
                           const Eigen::MatrixX3d& S_b, const Eigen::Matrix3d& R,
                           const SpherePoseOptions& options = {});

/// The rotation of B's sphere whose pose scores best (fits A, and stretches B least):
/// `candidates` rotations spread evenly over
/// SO(3) (a super-Fibonacci spiral), then the `refined` best of them refined by a pattern search
/// (turns of 12°, 6°, 3°, 1.5° about the three axes), all with one factorisation. Deterministic,
/// the same for any number of threads. A B of more than `proxy_vertices` is searched on its proxy
/// (SpherePoseOptions::proxy_vertices): the ambiguity and the runner-up score are then the
/// proxy's, the rotation, the pose, its fit, stretch and score the whole B's.
/// \pre A and B as for pose_on_spheres.
/// \throw Error(InvalidArgument) for options out of range (samples >= 8, patches >= 1,
///        radius > 0, hold > 0, candidates >= 1, refined >= 1, a finite stretch_weight >= 0,
///        proxy_vertices >= 100);
///        Error(Internal) as
///        pose_on_spheres.
SpherePose search_sphere_pose(const Mesh& A, const Eigen::MatrixX3d& S_a, const Mesh& B,
                              const Eigen::MatrixX3d& S_b, const SpherePoseOptions& options = {});

}  // namespace spheremorph
