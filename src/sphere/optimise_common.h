// optimise_common.h: what the vertex-by-vertex sphere-map optimisations (optimise_area.cpp,
// optimise_equiareal.cpp) share: the input checks, the tangent basis of a vertex step and the
// sweep over the colour classes.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cstdint>
#include <string>

#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph::detail {

/// Throws Error(InvalidArgument), the message starting with `who`, when S does not have #V rows,
/// F has fewer than 4 faces or an index out of range, S has a non-finite coordinate, or
/// max_iterations, tolerance or floor_fraction is negative.
inline void check_optimise_input(const char* who, const Mesh& centred, const Eigen::MatrixX3d& S,
                                 const OptimiseOptions& o) {
  const std::string w(who);
  if (S.rows() != centred.V.rows())
    throw Error(ErrorCode::InvalidArgument, w + ": the map has " + std::to_string(S.rows()) +
                                                " rows for " + std::to_string(centred.V.rows()) +
                                                " vertices");
  if (centred.F.rows() < 4 || centred.F.minCoeff() < 0 || centred.F.maxCoeff() >= S.rows())
    throw Error(ErrorCode::InvalidArgument,
                w + ": fewer than 4 faces or a face index out of range");
  if (!S.allFinite())
    throw Error(ErrorCode::InvalidArgument, w + ": the map has non-finite coordinates");
  if (o.max_iterations < 0 || !(o.tolerance >= 0) || !(o.floor_fraction >= 0))
    throw Error(ErrorCode::InvalidArgument,
                w + ": max_iterations, tolerance and floor_fraction must not be negative");
}

/// The one-rings and colour classes that a sweep visits, for a mesh whose input passed
/// check_optimise_input (which this runs first, with `who`).
struct VertexSweep {
  VertexRings rings;
  Colouring colouring;
  std::int64_t constraints;  ///< #V + 3 #F, as the paper counts them
};
inline VertexSweep vertex_sweep(const char* who, const Mesh& centred, const Eigen::MatrixX3d& S,
                                const OptimiseOptions& o) {
  check_optimise_input(who, centred, S, o);
  VertexSweep sweep{vertex_rings(centred.F, centred.V.rows()), {}, 0};
  sweep.colouring = colour_vertices(sweep.rings);
  sweep.constraints = static_cast<std::int64_t>(centred.V.rows()) + 3 * centred.F.rows();
  return sweep;
}

/// The rows of V scaled to unit length (a zero row stays zero).
inline Eigen::MatrixX3d unit_rows(const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d U = V;
  for (Eigen::Index v = 0; v < U.rows(); ++v) {
    const double n = U.row(v).norm();
    if (n > 0) U.row(v) /= n;
  }
  return U;
}

/// The rotation R maximising Σ (R s_v) · t_v (orthogonal Procrustes / Kabsch).
inline Eigen::Matrix3d best_rotation(const Eigen::MatrixX3d& S, const Eigen::MatrixX3d& T) {
  const Eigen::Matrix3d H = S.transpose() * T;  // Σ s_v t_vᵀ
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

/// An orthonormal basis (t1, t2) of the tangent plane at the unit vector p, with t1 × t2 = p.
inline void tangent_basis(const Eigen::Vector3d& p, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  Eigen::Index axis;
  p.cwiseAbs().minCoeff(&axis);
  t1 = p.cross(Eigen::Vector3d::Unit(axis)).normalized();
  t2 = p.cross(t1);
}

/// The step -H⁻¹ g on the tangent plane, for H symmetric positive semidefinite: a ridge of
/// `ridge` times its trace keeps it invertible; a step that is not finite or not downhill falls
/// back to the gradient step -g / trace(H); the length is capped at `cap`.
inline Eigen::Vector2d newton_step(Eigen::Matrix2d H, const Eigen::Vector2d& g, double ridge,
                                   double cap) {
  H.diagonal().array() += ridge * std::max(H.trace(), 1e-300);
  Eigen::Vector2d d = -H.ldlt().solve(g);
  if (!d.allFinite() || d.dot(g) >= 0) d = -g / std::max(H.trace(), 1e-300);
  const double length = d.norm();
  if (length > cap) d *= cap / length;
  return d;
}

/// One sweep: step(v) for every vertex, colour class by colour class, a class of at least
/// `parallel_from` vertices in parallel (its vertices share no face, so the order within it does
/// not matter). Returns how many steps returned true (moved).
template <class Step>
std::int64_t sweep_colour_classes(const Colouring& colouring, std::int64_t parallel_from,
                                  const Step& step) {
  std::int64_t moved = 0;
  for (std::size_t c = 0; c + 1 < colouring.class_offset.size(); ++c) {
    const std::int64_t begin = colouring.class_offset[c], end = colouring.class_offset[c + 1];
#pragma omp parallel for schedule(static) reduction(+ : moved) if (end - begin >= parallel_from)
    for (std::int64_t i = begin; i < end; ++i) {
      moved += step(colouring.vertices[static_cast<std::size_t>(i)]) ? 1 : 0;
    }
  }
  return moved;
}

}  // namespace spheremorph::detail
