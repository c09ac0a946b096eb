// self_intersections.h: the face pairs of a triangle mesh that intersect, decided exactly, for
// judging in-between shapes of a morph (docs/self_intersections.md).
//
// An in-between shape is the merged mesh at some t: its faces include slivers and zero-area faces,
// and several of its vertices may sit on one point (distinct indices, equal positions). So
// "intersect" here means "meet where nothing they share explains it": two faces that touch only
// at a common corner, or only along a common edge, do not count, whether that corner is one vertex
// index or two indices at the same position.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace spheremorph {

struct SelfIntersections {
  std::int64_t pairs = 0;  ///< face pairs that intersect (self_intersections below)
  /// The first (up to kSampleSize) of those pairs (f, g), f < g, in lexicographic order.
  std::vector<std::array<std::int32_t, 2>> sample;
  static constexpr std::size_t kSampleSize = 20;
};

/// The face pairs (f, g), f < g, of the triangle mesh (F, P) that intersect.
///
/// Each face is its closed point set: a triangle, or, when its corners are collinear, the segment
/// between the two outermost, or one point. Let C be the corner positions the two faces have in
/// common (compared exactly; a shared index is a shared position) and E the points of C with the
/// segments between them. The pair counts when the two point sets meet outside E:
/// - no common corner: whenever they meet at all (touching counts);
/// - one common corner p: when they meet anywhere but p;
/// - two common corners p, q: when they meet outside the segment pq (a coplanar fold over it);
/// - three: when the triangle they both are has non-zero area (one lies on the other).
/// Every decision is an exact sign (orient3d, orient2d, collinear of core/predicates.h) or a
/// comparison of coordinates, so the count has no tolerance. Candidate pairs come from a bounding
/// volume hierarchy over the faces' boxes; the result is the same for any number of threads.
/// \pre every index of F is a row of P; every coordinate of P is finite.
/// \throw Error(InvalidArgument) for an index out of range or a coordinate that is not finite.
SelfIntersections self_intersections(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P);

/// Whether faces f and g of (F, P) intersect in the sense of self_intersections (false for
/// f == g). The same decision, without the hierarchy: for tests and for checking one pair.
/// \pre f and g are rows of F; every index of F is a row of P; the coordinates are finite.
/// \throw Error(InvalidArgument) for an index out of range or a coordinate that is not finite.
bool faces_intersect(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P, std::int32_t f,
                     std::int32_t g);

}  // namespace spheremorph
