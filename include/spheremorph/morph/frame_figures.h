// frame_figures.h: how faithful an in-between shape is (issue 13's measures): its edges against
// the lengths interpolated between A and B, and its volume against the ends'.
#pragma once

#include <Eigen/Core>

namespace spheremorph {

struct FrameFigures {
  /// The length-weighted mean of |ℓ(P) − ℓ(t)| / ℓ(t) over the edges, ℓ(t) = (1 − t) ℓ(A) + t ℓ(B)
  /// (edges of zero interpolated length left out): 0 when every edge has its interpolated length.
  double edge_deviation = 0;
  /// The same against ℓ(t) = ℓ(A)^(1 − t) ℓ(B)^t (edges of zero length at an end left out): the
  /// interpolated length of a scale that changes geometrically, as arap's does, so that a morph of
  /// a shape into a scaled copy of itself has 0 here (and edge_deviation (1 + s)/2 − √s at t =
  /// 1/2).
  double edge_deviation_geometric = 0;
  /// The enclosed volume of P over the geometric mean of those of A and B (signed volumes, by the
  /// divergence theorem; 0 when an end encloses none).
  double volume_ratio = 0;
};

/// The figures of the shape P at t of the morph from PA to PB on the faces F (each edge counted
/// once). \pre F indexes rows of PA, PB and P (the same rows); 0 <= t <= 1.
FrameFigures frame_figures(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& PA,
                           const Eigen::MatrixX3d& PB, const Eigen::MatrixX3d& P, double t);

/// The enclosed (signed) volume of the closed mesh (F, P).
double enclosed_volume(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P);

}  // namespace spheremorph
