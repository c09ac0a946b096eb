// correspondence.h: the alignment and pairing of paper §5 between the features of two meshes:
// the similarity transform of B onto A from their three highest-degree regions, the region pairs
// (eq. 6) and the feature-point pairs (docs/features.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/features/features.h"

namespace spheremorph {

/// p ↦ scale · rotation · p + translation (rotation proper, scale > 0).
struct Similarity {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
  /// Every row of P moved.
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& P) const;
};

struct CorrespondenceOptions {
  /// B's candidates for A's three top nodes: every node whose degree ties or beats B's third,
  /// at most this many (by degree, then area).
  int max_candidates = 8;
  /// Regions whose centroids lie farther apart than this × √area(A) after the alignment are not
  /// paired.
  double max_region_distance = 0.35;
  /// Feature points farther apart than this × √area(A) after the alignment are not paired.
  double max_point_distance = 0.1;
};

/// Two regions paired: a of A, b of B.
struct RegionPair {
  std::int32_t a = 0, b = 0;
  double cost = 0;  ///< eq. 6 (distance × larger area / smaller), over √area(A); 0 for top pairs
  bool top = false;  ///< one of the matched top nodes
};

/// Two feature points paired: vertex_a of A, vertex_b of B.
struct PointPair {
  std::int32_t vertex_a = 0, vertex_b = 0;
  std::int32_t region_pair = 0;  ///< index into Correspondence::regions
  double distance = 0;           ///< |A − T(B)| after the alignment, over √area(A)
};

struct Correspondence {
  Similarity b_to_a;                       ///< T: B's frame onto A's
  std::vector<std::int32_t> top_a, top_b;  ///< the matched top nodes, in matching order
  double residual = 0;          ///< RMS of |C_a − T(C_b)| over the top nodes, over √area(A)
  double score = 0;             ///< what the chosen candidate won by (see match_features)
  std::int64_t candidates = 0;  ///< assignments tried
  bool by_moments = false;      ///< a mesh had under 3 regions: aligned by its moments instead
  std::vector<RegionPair> regions;
  std::vector<PointPair> points;
  double seconds = 0;
};

/// Aligns B onto A and pairs their features (paper §5, Figure 6):
/// 1. A's top nodes are its three highest-degree regions in the reduced graph (ties: larger area,
///    then lower id). Every ordered assignment of B's candidates to them is tried; each gives a
///    similarity (Umeyama, from the matched centroids) and a score: the residual of the matched
///    centroids plus the symmetric mean distance between up to 256 vertices of each mesh after
///    the transform (nearest vertex), both over √area(A), times 1 + |ln(s² area(B) / area(A))|
///    (a transform must bring the areas together). The smallest score wins. With fewer than three
///    regions on either side the candidates are the moment alignments instead: centroids,
///    principal axes in the four proper sign choices, scale √(area(A) / area(B)).
/// 2. The other regions are paired greedily by eq. 6 times (1 + |degree difference|), nearest
///    first, one to one, within max_region_distance.
/// 3. In each region pair, feature points of the same kind are paired when each is the other's
///    nearest after the transform, within max_point_distance.
/// Deterministic. \pre fa and fb were detected on a and b.
/// \throw Error(InvalidArgument) for options out of range or features of another mesh.
Correspondence match_features(const Mesh& a, const Features& fa, const Mesh& b, const Features& fb,
                              const CorrespondenceOptions& options = {});

}  // namespace spheremorph
