// feature_map.h: the whole feature stage between the two sphere maps and the overlay (paper §5,
// Figure 6): features of A and B, alignment and pairing, the constrained remap of B, and (ours,
// `auto`) a dense refinement by proximity on the aligned shapes (docs/features.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"
#include "spheremorph/features/correspondence.h"
#include "spheremorph/features/features.h"
#include "spheremorph/features/remap.h"
#include "spheremorph/features/spectral.h"
#include "spheremorph/features/sphere_pose.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {

struct FeatureMapOptions {
  /// Detect features and pair them (the paper's method). False: the landmarks alone.
  bool automatic = true;
  /// After the paper's sparse pairs, refine: pair many vertices of B with their nearest vertices
  /// of A on the aligned shapes, keep the pairs that agree both ways, remap again; repeat while
  /// the mismatch (below) falls. False: the paper's method alone (`--features paper`).
  bool refine = true;
  FeatureOptions features;
  CorrespondenceOptions correspondence;
  RemapOptions remap;
  /// User landmarks (a of A, b of B), added to the automatic pairs with landmark_weight times the
  /// weight of an automatic pair; a landmark replaces an automatic pair on the same vertex of B.
  std::vector<VertexPair> landmarks;
  double landmark_weight = 4;
  /// At most this many refining remaps (`morph --refine-rounds`): the first maps B afresh, coarse
  /// to fine, with the pairs (RemapOptions::coarse_to_fine), each later one is remap.max_iterations
  /// sweeps from the last map. 0 (the default): 1 when B registered fits A (on the human pair
  /// 0.65% mean error in 0.9 s; a second remap gives 0.62% for 0.9 s more), 2 when B is posed
  /// through the sphere maps (each round poses it again: spot's bent partner 5.3% -> 4.8%).
  int refine_rounds = 0;
  /// The pull of each pair in the refining remaps (RemapOptions::weight there; remap.weight
  /// stays the sparse remap's). With thousands of proximity pairs a softer pull converges in
  /// fewer sweeps: on the human pair, after 150 sweeps, 1.8% mean error with 2 against 2.4% with
  /// 4 (16: 5.1%).
  double refine_weight = 2;
  /// Vertices of B sampled (evenly by index) for the bend and the proximity pairs. 4000 against
  /// 2000: the human pair 0.96% against 1.38% mean error (1.01% since the whole-mesh step backs
  /// off), a moved copy of spot 3.5% against 5.4% at the worst vertex, in the same time (the
  /// remaps' sweeps dominate, not the targets).
  int refine_samples = 4000;
  /// A proximity pair is kept when A's vertex has B's vertex back as its nearest within this ×
  /// √area(A), and their normals agree (cosine ≥ 0.5).
  double refine_agree = 0.02;
  /// The refinement runs only when B, registered (or posed, below) and bent onto A, fits it: the
  /// symmetric mean distance between their vertices is at most this × √area(A). Otherwise auto
  /// keeps the paper's sparse pairs alone (proximity on shapes that do not lie on each other
  /// pairs wrong parts).
  double refine_fit = 0.01;
  /// When B registered and bent does not fit A (over refine_fit), pose B through the sphere maps
  /// (sphere_pose.h) and bend that pose onto A; when that fits better, within pose_fit_max, and
  /// the search's turn is unambiguous (SpherePose::ambiguity at most pose_ambiguity_max; the
  /// pose then takes the landmarks' turn when three or more pin one: pose_from_landmarks), the
  /// refinement pairs on it, leaves out the feature points' pairs (paired on the similarity
  /// that did not fit; landmarks stay) and poses B again after every refining remap. A fit alone
  /// does not tell a bent copy from a different shape (max_planck → goathead, posed upside down,
  /// fits to 1.05%); the ambiguity does (docs/features.md).
  bool pose = true;
  double pose_fit_max = 0.015;       ///< the posed and bent B's fit, at most (× √area(A))
  double pose_ambiguity_max = 0.85;  ///< bent copies 0.40–0.80, different shapes 0.90–0.98
  /// B is not posed when it has more vertices than this. On a 966k-vertex B the search and its
  /// bend took 300 s (2 cores) when every pose of the search solved over all of B; since the
  /// search runs on a proxy beyond SpherePoseOptions::proxy_vertices, only the chosen pose and
  /// its bend do, and the bend only for an unambiguous turn (armadillo × 2 → fish × 4, 241k
  /// vertices, ambiguous: 8.8 s, 34.4 s before).
  std::int64_t pose_max_vertices = 250000;
  /// The paper's sparse remap (RemapOptions::coarse_to_fine) maps B afresh, coarse to fine, with
  /// the pairs when B has more vertices than this; below, it re-optimises B's map for
  /// remap.max_iterations sweeps. A sweep moves a region about one ring: on the 966k-vertex fish
  /// × 5 (A armadillo × 3, 4 pairs) 150 sweeps took 181 s and left the pairs 11.8° apart on
  /// average (17.9° at most), the fresh map 77 s and 7.6° (10.4°). At 48k vertices neither
  /// wins: armadillo → horse 21.6° in 5.5 s against 17.6° in 1.3 s, cat → spot subdivided twice
  /// 0.65° against 9.4° (2026-12-24, docs/features.md).
  std::int64_t fresh_remap_vertices = 250000;
  SpherePoseOptions sphere_pose;
  /// For a posed B, after the refining remaps, correct the correspondence spectrally
  /// (spectral.h): the map they made (each vertex of A to the vertex of B nearest it on the
  /// sphere) refined by ZoomOut on both meshes' Laplace-Beltrami bases, then B's sampled
  /// vertices paired with their vertices of A under its functional map, kept when ZoomOut's own
  /// map takes that vertex of A back within refine_agree × √area(B) of them, and B mapped afresh,
  /// coarse to fine, to those pairs and the landmarks at spectral_weight, then remapped from
  /// that map (up to spectral_rounds times, each remap.max_iterations sweeps) while the pairs'
  /// mean angle falls by more than 10%; then posed, bent and paired by proximity again
  /// (spectral_passes). The proximity pairs follow the posed and bent B, which slides along A
  /// where a bend or a stretch is large; the spectral map follows the shapes' intrinsic
  /// geometry: ground truth 2's hand 6.4% -> 1.9%, penguin 7.8% -> 3.1% (docs/features.md). Only
  /// when both meshes have at most spectral_max_vertices vertices (a basis of k functions takes 3k
  /// + 50 Lanczos vectors of #V).
  bool spectral = true;
  std::int64_t spectral_max_vertices = 100000;
  int spectral_basis = 100;    ///< eigenpairs of each mesh (ZoomOut's last size)
  double spectral_weight = 8;  ///< the pull of each spectral pair (RemapOptions::weight)
  int spectral_rounds = 3;     ///< remaps after the fresh one, at most
  /// Passes of the correction: each ZoomOut from the last pass's map, its pairs and their
  /// remaps, then B posed again from the corrected map, bent onto A, paired by proximity there
  /// and remapped (the spectral pairs place B's parts, the proximity pairs sharpen them).
  /// Ground truth 2's penguin: 1 pass 4.5%, 2 passes 3.5%, 3 passes 3.1% (7.8% without).
  int spectral_passes = 3;
  /// After the passes, when the last kept remap was one to proximity pairs: those pairs pulled
  /// to the points of A's surface nearest B's placed vertices (not to A's nearest vertices) and
  /// B remapped once more to them. Several of B's vertices can share a nearest vertex of A, and
  /// pulled to one point they leave a jitter at the scale of A's triangles (crumpled in-between
  /// frames); ground truth 2's max_planck: the final map's distortion 0.33 -> 0.06, the error
  /// 2.94% -> 2.90%, for one remap more (docs/features.md).
  bool spectral_polish = true;
  ZoomOutOptions zoomout;  ///< k_end is spectral_basis
  ProgressFn progress;     ///< stages "features A", "features B", "match", "bend", "pose", "remap",
                           ///< "refine"
};

struct FeatureMapResult {
  Features a, b;                  ///< empty when not automatic
  Correspondence correspondence;  ///< empty when not automatic
  /// The alignment the mismatch and the refinement use: correspondence.b_to_a refined by trimmed
  /// ICP (auto), or correspondence.b_to_a itself (paper).
  Similarity refined_b_to_a;
  std::vector<VertexPair> pairs;  ///< the sparse pairs: feature points, then landmarks
  /// The last remap (its map is B's new map). Its angles cover the pairs it was given: `pairs`
  /// first, in their order, then (auto) the refinement's proximity pairs.
  RemapResult remap;
  /// The mismatch before any remap (B's map as it came),
  /// then after each remap (auto: each refining remap, the first with the sparse pairs): the mean,
  /// over B's sampled vertices, of the distance between B(b) placed on A (moved by the similarity;
  /// auto: registered and bent) and the vertex of A nearest to S_B(b) on the sphere, over
  /// √area(A) (needs the alignment; empty with landmarks alone).
  std::vector<double> mismatch;
  int refine_pairs = 0;  ///< proximity pairs of the refinement that served
  /// Whether the spectral correction ran (FeatureMapOptions::spectral), with how many pairs, and
  /// per pass the mean distance on A (over √area(A)) between the partner of each paired vertex
  /// of B before the pass (the vertex of A nearest it on the sphere) and its spectral partner.
  bool spectral = false;
  int spectral_pairs = 0;              ///< of the last pass
  std::vector<double> spectral_shift;  ///< per pass
  /// Whether the polish ran (FeatureMapOptions::spectral_polish); `remap` is then its remap, whose
  /// angles after the sparse pairs are to the proximity pairs' points of A's surface.
  bool polished = false;
  int refine_rounds = 0;  ///< the limit on the refining remaps that applied (0: no refinement)
  /// How well B registered and bent fits A (see refine_fit), over √area(A); and whether the
  /// refinement ran (auto, and this fit within refine_fit or the pose kept).
  double fit = 0;
  bool refined = false;
  /// Whether B was posed through the sphere maps (FeatureMapOptions::pose), and the fit of that
  /// pose bent onto A (0 when it was not tried; the unbent pose's when its turn was ambiguous,
  /// pose_bent false: such a pose is not kept whatever its fit, so it is not bent) and the
  /// rotations the search evaluated.
  bool posed = false;
  bool pose_bent = false;
  double pose_fit = 0;
  double pose_ambiguity = 0;  ///< SpherePose::ambiguity of the search (0 when not tried)
  /// The pose's turn was the landmarks' (three or more that pin a turn: the rotation of B's
  /// sphere carrying their points nearest their partners'), not the search's. Only a search
  /// whose turn is unambiguous hands over to them (pose_ambiguity stays the search's).
  bool pose_from_landmarks = false;
  int pose_evaluations = 0;
  /// seconds_pose (the search and its bend; 0 when not tried) and seconds_spectral (the bases,
  /// ZoomOut and its remap) are parts of seconds_refine.
  double seconds_features = 0, seconds_match = 0, seconds_remap = 0, seconds_refine = 0,
         seconds_pose = 0, seconds_spectral = 0;
};

/// Runs the feature stage: B's map remapped so that the paired points of B meet their partners
/// on A's sphere. A's map is not changed. With neither features (automatic false) nor
/// landmarks, B's map is returned as it is.
/// \pre map_a, map_b are certified maps of A and B (map_to_sphere).
/// \throw Error(InvalidArgument) for a landmark out of range or repeated (named), bad options;
///   Error(NotCertified) from remap_to_pairs; Error(Internal) from the feature detection.
FeatureMapResult feature_map(const Mesh& A, const SphereMap& map_a, const Mesh& B,
                             const SphereMap& map_b, const FeatureMapOptions& options = {});

}  // namespace spheremorph
