// certificate.h: the proof that a sphere map is a bijection, and how much it distorts.
//
// A map S (one unit vector per vertex) of a closed genus-0 mesh is certified when every vertex is
// on the unit sphere (| |v| - 1 | <= 1e-12), every face is positively oriented under the exact
// predicate orient_sphere (det[S0, S1, S2] > 0), and the signed spherical areas of the faces sum
// to 4π (to 1e-9 relative). All faces positive makes the map a branched covering of the sphere of
// degree (sum of areas) / 4π; degree 1 makes it a homeomorphism, so no two faces overlap.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

struct SphereCertificate {
  bool certified = false;
  std::int64_t faces = 0;
  std::int64_t flipped_faces = 0;            ///< faces with det[S0, S1, S2] <= 0, exactly
  std::vector<std::int64_t> failing_faces;   ///< the first (at most 20) of them, in face order
  std::int64_t off_sphere_vertices = 0;      ///< vertices with | |v| - 1 | > 1e-12 (or non-finite)
  std::vector<std::int64_t> off_sphere_ids;  ///< the first (at most 20) of them
  double max_norm_error = 0;                 ///< max over vertices of | |v| - 1 |
  double area_sum_over_4pi = 0;              ///< sum of signed spherical face areas / 4π
  double min_face_area_ratio = 0;            ///< smallest spherical face area / (4π / #F)
  std::string failure;  ///< "" when certified; otherwise what failed, with face / vertex ids
};

/// Certifies S (unit vectors, #V × 3) as a map of the faces F; a failure (non-finite or
/// off-sphere rows included) is reported in the result.
/// \pre Every index of F is a row of S.
/// \throw Error(InvalidArgument) when an index of F is not a row of S.
SphereCertificate certify_sphere_map(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S);

/// Distortion of the map from the mesh to the sphere. Areas are compared as fractions of the
/// total (face area / total area on the mesh vs spherical area / 4π), so scale does not matter.
struct DistortionStats {
  double area_ratio_min = 0;        ///< min over faces of (sphere fraction / mesh fraction)
  double area_ratio_max = 0;        ///< max of the same ratio
  double area_log2_mean_abs = 0;    ///< area-weighted mean of |log2 ratio| (0: equiareal)
  double angle_error_mean_deg = 0;  ///< mean |spherical corner angle - mesh corner angle|, degrees
  double angle_error_max_deg = 0;   ///< max of the same
  double conformal_mean = 0;        ///< mean quasi-conformal ratio (>= 1; 1: conformal)
  double direction_mean_deg = 0;    ///< mean angle between S(v) and v's direction from the centre
  // The figures of ../shared/tools/sphere_check.py, per face (not weighted), where a face's ratio
  // is its share of the sphere (area / 4π) over its share of the surface; a folded face counts as
  // ratio 0 (|log2| infinite), a face of zero surface area is left out.
  double area_log2_median_abs = 0;  ///< median of |log2 ratio| (0: equiareal)
  double area_log2_p99_abs = 0;     ///< its 99th percentile (linear interpolation, as numpy)
  double faces_under_1pct = 0;      ///< share of faces whose ratio is under 0.01
  double faces_under_10pct = 0;     ///< share of faces whose ratio is under 0.1
  /// Mean |corner angle of the chord triangle S0 S1 S2 − corner angle on the mesh|, degrees:
  /// sphere_check.py's angle distortion (angle_error_mean_deg measures the spherical angles).
  double chord_angle_error_mean_deg = 0;
};

/// Distortion statistics of S as a map of `centred` (a mesh in its normalisation frame).
/// \pre S is #V × 3 unit vectors (a map of `centred`); every index of F is a row of V.
/// \throw Error(InvalidArgument) when S does not have #V rows or an index of F is out of range.
DistortionStats map_distortion(const Mesh& centred, const Eigen::MatrixX3d& S);

/// Signed area of the spherical triangle a, b, c (unit vectors): positive when counter-clockwise
/// seen from outside, in (-2π, 2π) (Van Oosterom-Strackee); NaN when a coordinate is not finite.
/// \pre a, b, c are unit vectors.
/// Never throws.
double signed_spherical_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

/// The number of faces whose orientation det[S0, S1, S2] is not exactly positive (a face with a
/// non-finite corner counts).
/// \pre Every index of F is a row of S.
/// \throw Error(InvalidArgument) when an index of F is not a row of S.
std::int64_t count_folded_faces(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S);

}  // namespace spheremorph
