// certificate.cpp: the bijectivity certificate of a sphere map, and its distortion figures.
//
// Determinism: every per-face and per-vertex loop runs over fixed blocks of kBlock items (in
// parallel, core/blocked.h), each block keeps its own partial results, and the blocks are combined
// in order on one thread. Sums are Neumaier-compensated. The results are therefore the same
// doubles for any number of threads.
//
// Spherical areas: Van Oosterom and Strackee (IEEE Trans. Biomed. Eng. 30(2), 1983):
// tan(E/2) = det[a, b, c] / (1 + a·b + b·c + c·a) for unit vectors. atan2 keeps E right for
// triangles larger than a hemisphere (negative denominator). The determinant is evaluated as
// a · ((b - a) × (c - a)), which is the same number but keeps its relative accuracy for small
// triangles (b × c is nearly orthogonal to a there, so a · (b × c) cancels). Its sign, which
// decides between E and -E, is taken from the exact predicate, not from the rounded value.
#include "spheremorph/sphere/certificate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/blocked.h"
#include "core/numeric.h"
#include "core/points.h"
#include "sphere/spherical.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace spheremorph {
namespace {

// Items per partial result: fixed, for determinism. It decides how the area and distortion sums
// are rounded, so changing it changes the certificate's figures in their last bits.
constexpr std::int64_t kBlock = 4096;
constexpr std::size_t kMaxIds = 20;  // ids kept per list (SphereCertificate's "first 20")
constexpr double kNormTolerance = 1e-12;
constexpr double kAreaTolerance = 1e-9;
constexpr double kFourPi = 4 * std::numbers::pi;
constexpr double kDegrees = 180 / std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Appends the ids of `from` to `to` while it has fewer than kMaxIds.
void append_ids(std::vector<std::int64_t>& to, const std::vector<std::int64_t>& from) {
  for (std::size_t i = 0; i < from.size() && to.size() < kMaxIds; ++i) to.push_back(from[i]);
}

/// Throws unless every index of F is a row of a #V-row matrix.
void check_indices(const char* what, const Eigen::MatrixX3i& F, Eigen::Index nv) {
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= nv) {
        throw Error(ErrorCode::InvalidArgument,
                    std::string(what) + ": face " + std::to_string(f) + " has vertex index " +
                        std::to_string(F(f, k)) + " out of range (" +
                        detail::count_of(nv, "vertex", "vertices") + ")");
      }
    }
  }
}

/// The exact orientation of face f, or 0 when one of its corners is not finite (the predicate
/// is only defined for finite coordinates, and such a face is not positively oriented anyway).
int face_sign(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S, Eigen::Index f) {
  const Point3 a = detail::point_of(S, F(f, 0)), b = detail::point_of(S, F(f, 1)),
               c = detail::point_of(S, F(f, 2));
  if (!detail::finite(a) || !detail::finite(b) || !detail::finite(c)) return 0;
  return orient_sphere(a, b, c);
}

/// The Van Oosterom-Strackee area of a, b, c with the given exact orientation sign: 0 when the
/// three are coplanar with the centre (a degenerate triangle, or a great-circle "hemisphere" whose
/// side is undecided).
double area_with_sign(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      int sign) {
  if (sign == 0) return 0;
  const double det = a.dot((b - a).cross(c - a));
  return sign * detail::spherical_area(std::fabs(det), detail::spherical_denominator(a, b, c));
}

/// Partial certificate of one block of faces.
struct FaceBlock {
  detail::CompensatedSum area;
  double min_area = kInf;
  std::int64_t flipped = 0;
  std::vector<std::int64_t> flipped_ids;
};

/// Partial certificate of one block of vertices.
struct VertexBlock {
  std::int64_t off = 0;
  std::vector<std::int64_t> off_ids;
  double max_error = 0;
};

std::string failure_text(const SphereCertificate& c, bool area_ok) {
  std::vector<std::string> parts;
  if (c.faces == 0) parts.push_back("no faces");
  if (c.flipped_faces > 0) {
    parts.push_back(detail::count_of(c.flipped_faces, "face") + " of " + std::to_string(c.faces) +
                    " not positively oriented (det[S0, S1, S2] <= 0): faces " +
                    format_ids(c.failing_faces, c.flipped_faces, kMaxIds));
  }
  if (c.off_sphere_vertices > 0) {
    parts.push_back(
        detail::count_of(c.off_sphere_vertices, "vertex", "vertices") +
        " off the unit sphere (max | |v| - 1 | = " + detail::six_digits(c.max_norm_error) +
        " > 1e-12): vertices " + format_ids(c.off_sphere_ids, c.off_sphere_vertices, kMaxIds));
  }
  if (!area_ok && c.faces > 0) {
    std::string s = "signed spherical areas sum to " + detail::shortest(c.area_sum_over_4pi) +
                    " x 4pi, not 4pi (tolerance 1e-9)";
    const double degree = std::round(c.area_sum_over_4pi);
    if (c.flipped_faces == 0 && degree >= 2 && std::fabs(c.area_sum_over_4pi - degree) < 1e-6) {
      s += ": the faces cover the sphere " + detail::shortest(degree) + " times";
    }
    parts.push_back(s);
  }
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

/// The quasi-conformal ratio sigma_max / sigma_min (>= 1) of the affine map taking the triangle
/// with edge vectors (u, w) to the one with edge vectors (u2, w2). Both are laid out in their own
/// plane with u along the x axis, so each is upper triangular and so is the map J = Q P^-1:
/// J = [[j11, j12], [0, j22]] with j11, j22 >= 0. With q = |J|'s conformal and r its
/// anticonformal part, sigma = q ± r and q² - r² = j11 j22, so the ratio is
/// (q + r)² / (j11 j22), free of cancellation. +inf when the image is degenerate.
double conformal_ratio(const Eigen::Vector3d& u, const Eigen::Vector3d& w,
                       const Eigen::Vector3d& u2, const Eigen::Vector3d& w2) {
  const double p11 = u.norm(), p12 = u.dot(w) / p11, p22 = u.cross(w).norm() / p11;
  const double q11 = u2.norm();
  if (!(q11 > 0)) return kInf;
  const double q12 = u2.dot(w2) / q11, q22 = u2.cross(w2).norm() / q11;
  const double j11 = q11 / p11, j12 = (q12 - q11 * p12 / p11) / p22, j22 = q22 / p22;
  const double q = std::sqrt((j11 + j22) * (j11 + j22) + j12 * j12) / 2;
  const double r = std::sqrt((j11 - j22) * (j11 - j22) + j12 * j12) / 2;
  const double det = j11 * j22;
  if (!(det > 0)) return kInf;
  return (q + r) * (q + r) / det;
}

/// The corner angle at a of the geodesic triangle a, b, c (a of unit length): the angle between
/// the tangents of the arcs towards b and c, signed by the orientation (negative when folded).
/// The tangent towards b is b - (a·b) a = u - (a·u) a with u = b - a, accurate for short arcs.
double spherical_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& u,
                       const Eigen::Vector3d& w) {
  const Eigen::Vector3d tu = u - a.dot(u) * a, tw = w - a.dot(w) * a;
  return std::atan2(a.dot(u.cross(w)), tu.dot(tw));
}

double planar_angle(const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

}  // namespace

double signed_spherical_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const int sign = orient_sphere(detail::point_of(a), detail::point_of(b), detail::point_of(c));
  return area_with_sign(a, b, c, sign);
}

std::int64_t count_folded_faces(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  check_indices("count_folded_faces", F, S.rows());
  return detail::blocked_reduce<std::int64_t>(
      F.rows(), kBlock,
      [&](std::int64_t& folded, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index f = begin; f < end; ++f) folded += face_sign(F, S, f) <= 0;
      },
      [](std::int64_t& total, std::int64_t folded) { total += folded; });
}

SphereCertificate certify_sphere_map(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  check_indices("certify_sphere_map", F, S.rows());
  SphereCertificate cert;
  cert.faces = F.rows();

  const VertexBlock vertices = detail::blocked_reduce<VertexBlock>(
      S.rows(), kBlock,
      [&](VertexBlock& block, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index v = begin; v < end; ++v) {
          const double error =
              S.row(v).allFinite() ? std::fabs(S.row(v).norm() - 1) : kInf;  // NaN-free
          block.max_error = std::max(block.max_error, error);
          if (!(error <= kNormTolerance)) {
            ++block.off;
            if (block.off_ids.size() < kMaxIds) block.off_ids.push_back(v);
          }
        }
      },
      [](VertexBlock& total, const VertexBlock& block) {
        total.off += block.off;
        total.max_error = std::max(total.max_error, block.max_error);
        append_ids(total.off_ids, block.off_ids);
      });
  cert.off_sphere_vertices = vertices.off;
  cert.max_norm_error = vertices.max_error;
  cert.off_sphere_ids = vertices.off_ids;

  const Eigen::Index nf = F.rows();
  const FaceBlock faces = detail::blocked_reduce<FaceBlock>(
      nf, kBlock,
      [&](FaceBlock& block, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index f = begin; f < end; ++f) {
          const int sign = face_sign(F, S, f);
          // Faces with a non-finite corner have sign 0, hence area 0: counted as flipped, and
          // the sum stays a number.
          const double area = area_with_sign(S.row(F(f, 0)), S.row(F(f, 1)), S.row(F(f, 2)), sign);
          block.area.add(area);
          block.min_area = std::min(block.min_area, area);
          if (sign <= 0) {
            ++block.flipped;
            if (block.flipped_ids.size() < kMaxIds) block.flipped_ids.push_back(f);
          }
        }
      },
      [](FaceBlock& total, const FaceBlock& block) {
        total.area.add(block.area);
        total.min_area = std::min(total.min_area, block.min_area);
        total.flipped += block.flipped;
        append_ids(total.flipped_ids, block.flipped_ids);
      });
  cert.flipped_faces = faces.flipped;
  cert.failing_faces = faces.flipped_ids;
  cert.area_sum_over_4pi = faces.area.value() / kFourPi;
  cert.min_face_area_ratio = nf > 0 ? faces.min_area * static_cast<double>(nf) / kFourPi : 0;

  const bool area_ok = std::fabs(cert.area_sum_over_4pi - 1) <= kAreaTolerance;
  cert.certified = nf > 0 && cert.flipped_faces == 0 && cert.off_sphere_vertices == 0 && area_ok;
  if (!cert.certified) cert.failure = failure_text(cert, area_ok);
  return cert;
}

namespace {

/// Partial distortion sums of one block of faces.
struct DistortionBlock {
  double ratio_min = kInf, ratio_max = -kInf;  // of sphere area / mesh area (rescaled later)
  detail::CompensatedSum log_weighted;         // sum of mesh area * |log2 ratio|
  detail::CompensatedSum log_weight;           // sum of mesh area over the faces in log_weighted
  detail::CompensatedSum angle_error;          // radians, over corners
  double angle_error_max = 0;
  detail::CompensatedSum conformal;
  std::int64_t conformal_faces = 0;
  detail::CompensatedSum chord_angle_error;  // radians, over corners
  std::int64_t under_1pct = 0, under_10pct = 0;
};

/// The p-quantile of `values` as numpy computes it by default (linear interpolation between the
/// two nearest ranks), so that the median matches np.median. Reorders `values`. Infinite values
/// sort last. \pre values is not empty, 0 <= p <= 1.
double quantile(std::vector<double>& values, double p) {
  const double position = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(position));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
  const double a = values[lo];
  if (lo + 1 >= values.size() || position == static_cast<double>(lo)) return a;
  const double b =
      *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lo) + 1, values.end());
  if (std::isinf(b)) return b;  // a + (b − a)·frac would be NaN when a is infinite too
  return a + (b - a) * (position - static_cast<double>(lo));
}

}  // namespace

DistortionStats map_distortion(const Mesh& centred, const Eigen::MatrixX3d& S) {
  const Eigen::MatrixX3d& V = centred.V;
  const Eigen::MatrixX3i& F = centred.F;
  if (S.rows() != V.rows()) {
    throw Error(ErrorCode::InvalidArgument, "map_distortion: the map has " +
                                                std::to_string(S.rows()) + " rows for a mesh of " +
                                                detail::count_of(V.rows(), "vertex", "vertices"));
  }
  check_indices("map_distortion", F, V.rows());
  DistortionStats stats;
  const Eigen::Index nf = F.rows(), nv = V.rows();
  if (nf == 0 || nv == 0) return stats;

  auto mesh_edges = [&](Eigen::Index f, Eigen::Vector3d& u, Eigen::Vector3d& w) {
    const Eigen::Vector3d p0 = V.row(F(f, 0));
    u = V.row(F(f, 1)).transpose() - p0;
    w = V.row(F(f, 2)).transpose() - p0;
  };

  // Pass 1: the mesh's total area, so that each face's share is known in pass 2.
  const detail::CompensatedSum total = detail::blocked_reduce<detail::CompensatedSum>(
      nf, kBlock, [&](detail::CompensatedSum& twice_area, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index f = begin; f < end; ++f) {
          Eigen::Vector3d u, w;
          mesh_edges(f, u, w);
          twice_area.add(u.cross(w).norm());
        }
      });
  const double mesh_area = total.value() / 2;
  // ratio = (E / 4π) / (A / A_total) = (E / A) * scale
  const double ratio_scale = mesh_area / kFourPi;
  const double log2_scale = std::log2(ratio_scale);

  // Pass 2: everything else. Each face's |log2 ratio| goes to its own slot (NaN: no ratio), for
  // the median and percentile after the pass.
  std::vector<double> log_abs(static_cast<std::size_t>(nf),
                              std::numeric_limits<double>::quiet_NaN());
  const DistortionBlock d = detail::blocked_reduce<DistortionBlock>(
      nf, kBlock,
      [&](DistortionBlock& block, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index f = begin; f < end; ++f) {
          Eigen::Vector3d u, w;
          mesh_edges(f, u, w);
          const double area = u.cross(w).norm() / 2;
          const Eigen::Vector3d s[3] = {S.row(F(f, 0)), S.row(F(f, 1)), S.row(F(f, 2))};
          const double sphere_area = signed_spherical_area(s[0], s[1], s[2]);

          // Faces of zero mesh area have no ratio and no shape; they are left out of the area
          // and conformal figures (a usable mesh has none). Folded faces (ratio <= 0) show in
          // area_ratio_min; they have no logarithm and are left out of its mean.
          if (area > 0) {
            const double q = sphere_area / area;
            block.ratio_min = std::min(block.ratio_min, q);
            block.ratio_max = std::max(block.ratio_max, q);
            if (q > 0) {
              const double l = std::fabs(std::log2(q) + log2_scale);
              block.log_weighted.add(area * l);
              block.log_weight.add(area);
              log_abs[static_cast<std::size_t>(f)] = l;
            } else {
              log_abs[static_cast<std::size_t>(f)] = kInf;
            }
            const double share_ratio = q * ratio_scale;
            if (share_ratio < 0.01) ++block.under_1pct;
            if (share_ratio < 0.1) ++block.under_10pct;
            block.conformal.add(conformal_ratio(u, w, s[1] - s[0], s[2] - s[0]));
            ++block.conformal_faces;
          }

          const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
          for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            const double mesh_angle = planar_angle(p[k1] - p[k], p[k2] - p[k]);
            const double sphere_angle = spherical_angle(s[k], s[k1] - s[k], s[k2] - s[k]);
            const double error = std::fabs(sphere_angle - mesh_angle);
            block.angle_error.add(error);
            block.angle_error_max = std::max(block.angle_error_max, error);
            block.chord_angle_error.add(
                std::fabs(planar_angle(s[k1] - s[k], s[k2] - s[k]) - mesh_angle));
          }
        }
      },
      [](DistortionBlock& total, const DistortionBlock& block) {
        total.ratio_min = std::min(total.ratio_min, block.ratio_min);
        total.ratio_max = std::max(total.ratio_max, block.ratio_max);
        total.log_weighted.add(block.log_weighted);
        total.log_weight.add(block.log_weight);
        total.angle_error.add(block.angle_error);
        total.angle_error_max = std::max(total.angle_error_max, block.angle_error_max);
        total.conformal.add(block.conformal);
        total.conformal_faces += block.conformal_faces;
        total.chord_angle_error.add(block.chord_angle_error);
        total.under_1pct += block.under_1pct;
        total.under_10pct += block.under_10pct;
      });
  if (d.conformal_faces > 0) {
    stats.area_ratio_min = d.ratio_min * ratio_scale;
    stats.area_ratio_max = d.ratio_max * ratio_scale;
    stats.conformal_mean = d.conformal.value() / static_cast<double>(d.conformal_faces);
  }
  if (d.log_weight.value() > 0) {
    stats.area_log2_mean_abs = d.log_weighted.value() / d.log_weight.value();
  }
  stats.angle_error_mean_deg = d.angle_error.value() / static_cast<double>(3 * nf) * kDegrees;
  stats.angle_error_max_deg = d.angle_error_max * kDegrees;
  stats.chord_angle_error_mean_deg =
      d.chord_angle_error.value() / static_cast<double>(3 * nf) * kDegrees;
  if (d.conformal_faces > 0) {
    const double faces = static_cast<double>(d.conformal_faces);
    stats.faces_under_1pct = static_cast<double>(d.under_1pct) / faces;
    stats.faces_under_10pct = static_cast<double>(d.under_10pct) / faces;
    std::erase_if(log_abs, [](double l) { return std::isnan(l); });
    stats.area_log2_p99_abs = quantile(log_abs, 0.99);
    stats.area_log2_median_abs = quantile(log_abs, 0.5);
  }

  // Directions, per vertex.
  const detail::CompensatedSum direction_sum = detail::blocked_reduce<detail::CompensatedSum>(
      nv, kBlock, [&](detail::CompensatedSum& direction, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index v = begin; v < end; ++v) {
          const Eigen::Vector3d s = S.row(v), x = V.row(v);
          direction.add(std::atan2(s.cross(x).norm(), s.dot(x)));
        }
      });
  stats.direction_mean_deg = direction_sum.value() / static_cast<double>(nv) * kDegrees;
  return stats;
}

}  // namespace spheremorph
