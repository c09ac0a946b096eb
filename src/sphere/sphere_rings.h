// sphere_rings.h: vertex one-rings of a closed mesh and the flip-free vertex move that every
// sphere-map optimisation is built on.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <numbers>
#include <vector>

namespace spheremorph::detail {

/// For each vertex v, the faces around it as the pairs (a, b) such that (v, a, b) is the face
/// rotated to start at v (so det[S(v), S(a), S(b)] is that face's orientation), in CSR form.
struct VertexRings {
  std::vector<std::int64_t> offset;       ///< #V + 1
  std::vector<std::array<int, 2>> pairs;  ///< 3 #F
  std::vector<int> faces;                 ///< the face id of each pair
  int size() const { return static_cast<int>(offset.size()) - 1; }
};
VertexRings vertex_rings(const Eigen::MatrixX3i& F, std::int64_t vertex_count);

/// The vertices grouped into classes of pairwise non-adjacent vertices (greedy colouring in
/// vertex order: deterministic). Vertices of one class can move at the same time.
struct Colouring {
  std::vector<int> vertices;               ///< all vertices, class by class
  std::vector<std::int64_t> class_offset;  ///< #classes + 1
};
Colouring colour_vertices(const VertexRings& rings);

/// The floor of move_towards for `faces` faces: `fraction` of their mean orientation 8π / faces
/// (a face's det[S0, S1, S2] is about twice its spherical area, and the areas sum to 4π): the
/// smallest orientation a face may be made to shrink to. Evaluated as ((fraction * 8) * π) / faces,
/// the order both of its users (optimise_paper, progressive_init) always used.
inline double orientation_floor(double fraction, double faces) {
  return fraction * 8 * std::numbers::pi / faces;
}

/// Moves vertex v from S(v) along the chord towards the unit vector `target`, as far as the faces
/// around v allow: a positively oriented incident face may shrink (its det) to min(`floor`, half
/// its value: shrink = 0.5) and must stay positive under the exact predicate; a folded or flat one
/// (det <= 0) must not get worse; no edge at v may grow beyond 120 degrees. The new position is
/// normalised. Returns the fraction of the chord travelled (0: not moved). When target is more than
/// 90° from S(v), the move aims at the point 90° away towards it. With `blocking`, receives the
/// ring slot (index into rings.pairs) of the face that stopped the move short of the target, or -1
/// when none did.
double move_towards(int v, const Eigen::Vector3d& target, Eigen::MatrixX3d& S,
                    const VertexRings& rings, double floor, std::int64_t* blocking = nullptr);

/// The same move with v's faces given as `count` pairs (a, b) (faces (v, a, b)); `blocking`
/// receives an index into `pairs`. For rings that change (the progressive initialiser), which
/// passes shrink = 1: a face below the floor never gets thinner.
double move_towards(int v, const Eigen::Vector3d& target, Eigen::MatrixX3d& S,
                    const std::array<int, 2>* pairs, std::size_t count, double floor,
                    std::int64_t* blocking = nullptr, double shrink = 0.5);

}  // namespace spheremorph::detail
