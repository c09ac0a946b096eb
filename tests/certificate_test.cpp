// Sphere-map certificate and distortion: the octahedron, flipped and folded faces, vertices off
// the sphere, a double cover, exactly decided near-degenerate and degenerate faces, large
// triangles, determinism across thread counts, and the distortion figures of known maps.
#include "spheremorph/sphere/certificate.h"

#include <gmpxx.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "helpers.h"
#include "spheremorph/sphere/normalise.h"

namespace spheremorph {
namespace {

constexpr double kPi = std::numbers::pi;

Mesh octahedron() { return to_mesh(test::octahedron()); }

/// An icosahedron subdivided `level` times (each triangle into four), projected on the unit
/// sphere: 20 * 4^level outward faces.
Mesh icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : P) p.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      return midpoint[key] = static_cast<int>(P.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& f : T) {
      const int ab = mid(f(0), f(1)), bc = mid(f(1), f(2)), ca = mid(f(2), f(0));
      next.emplace_back(f(0), ab, ca);
      next.emplace_back(f(1), bc, ab);
      next.emplace_back(f(2), ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    T = std::move(next);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = P[i];
  for (std::size_t i = 0; i < T.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = T[i];
  return m;
}

/// A deterministic pseudo-random tangential jiggle of every vertex, renormalised.
Eigen::MatrixX3d jiggled(const Eigen::MatrixX3d& S, double amount) {
  Eigen::MatrixX3d out = S;
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1p-53 * 2 - 1;
  };
  for (Eigen::Index v = 0; v < S.rows(); ++v) {
    Eigen::RowVector3d p = S.row(v);
    p += amount * Eigen::RowVector3d(next(), next(), next());
    out.row(v) = p.normalized();
  }
  return out;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Certificate, OctahedronIsCertified) {
  const Mesh m = octahedron();
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_TRUE(c.certified) << c.failure;
  EXPECT_EQ(c.failure, "");
  EXPECT_EQ(c.faces, 8);
  EXPECT_EQ(c.flipped_faces, 0);
  EXPECT_TRUE(c.failing_faces.empty());
  EXPECT_EQ(c.off_sphere_vertices, 0);
  EXPECT_EQ(c.max_norm_error, 0.0);
  EXPECT_NEAR(c.area_sum_over_4pi, 1.0, 1e-15);
  EXPECT_NEAR(c.min_face_area_ratio, 1.0, 1e-15);
  EXPECT_EQ(count_folded_faces(m.F, m.V), 0);
}

TEST(Certificate, SwappedFaceIsFlipped) {
  Mesh m = octahedron();
  std::swap(m.F(3, 1), m.F(3, 2));
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.flipped_faces, 1);
  EXPECT_EQ(c.failing_faces, std::vector<std::int64_t>{3});
  EXPECT_NEAR(c.area_sum_over_4pi, 0.75, 1e-15);  // 7/8 - 1/8
  EXPECT_NEAR(c.min_face_area_ratio, -1.0, 1e-15);
  EXPECT_TRUE(contains(c.failure, "faces 3")) << c.failure;
  EXPECT_EQ(count_folded_faces(m.F, m.V), 1);
}

TEST(Certificate, PoleMovedSouthFoldsTheNorthernHemisphere) {
  // Vertex 4 (the north pole) moved into the southern hemisphere: its four faces turn over and
  // cover the south a second time with the opposite sign, so the map has degree 0.
  Mesh m = octahedron();
  m.V.row(4) = Eigen::RowVector3d(0.1, 0.2, -1).normalized();
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.flipped_faces, 4);
  EXPECT_EQ(c.failing_faces, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(c.off_sphere_vertices, 0);
  EXPECT_NEAR(c.area_sum_over_4pi, 0.0, 1e-15);
  EXPECT_LT(c.min_face_area_ratio, 0);
  EXPECT_TRUE(contains(c.failure, "4 faces of 8")) << c.failure;
  EXPECT_TRUE(contains(c.failure, "faces 0, 1, 2, 3")) << c.failure;
  EXPECT_TRUE(contains(c.failure, "sum")) << c.failure;
  EXPECT_EQ(count_folded_faces(m.F, m.V), 4);
}

TEST(Certificate, LocalFoldKeepsTheDegreeButFails) {
  // A vertex of an icosphere pushed across the far edge of one of its faces: a local fold. The
  // signed areas still sum to 4π (the folded faces are cancelled by the ones they cover twice),
  // so only the orientation test catches it.
  Mesh m = icosphere(2);
  const int face = 17, v = m.F(face, 0), a = m.F(face, 1), b = m.F(face, 2);
  const Eigen::RowVector3d edge_mid = (m.V.row(a) + m.V.row(b)) / 2;
  m.V.row(v) = (edge_mid + 0.3 * (edge_mid - m.V.row(v))).normalized();
  std::vector<std::int64_t> expected;  // by the plain determinant: nothing here is near 0
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    const double det = p0.dot(p1.cross(p2));
    ASSERT_GT(std::fabs(det), 1e-6);
    if (det < 0) expected.push_back(f);
  }
  ASSERT_FALSE(expected.empty());
  ASSERT_NE(std::find(expected.begin(), expected.end(), face), expected.end());
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.flipped_faces, static_cast<std::int64_t>(expected.size()));
  EXPECT_EQ(c.failing_faces, expected);
  EXPECT_NEAR(c.area_sum_over_4pi, 1.0, 1e-14);
  EXPECT_FALSE(contains(c.failure, "sum")) << c.failure;
  EXPECT_TRUE(contains(c.failure, "faces " + std::to_string(expected[0]))) << c.failure;
}

TEST(Certificate, VertexOffTheSphereIsReported) {
  Mesh m = octahedron();
  m.V.row(2) *= 1 + 1e-11;
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.off_sphere_vertices, 1);
  EXPECT_EQ(c.off_sphere_ids, std::vector<std::int64_t>{2});
  EXPECT_NEAR(c.max_norm_error, 1e-11, 1e-15);
  EXPECT_EQ(c.flipped_faces, 0);
  EXPECT_TRUE(contains(c.failure, "off the unit sphere")) << c.failure;
  EXPECT_TRUE(contains(c.failure, "vertices 2")) << c.failure;

  // Within the tolerance: certified.
  Mesh near = octahedron();
  near.V.row(2) *= 1 + 1e-13;
  const SphereCertificate ok = certify_sphere_map(near.F, near.V);
  EXPECT_TRUE(ok.certified) << ok.failure;
  EXPECT_GT(ok.max_norm_error, 0);
}

TEST(Certificate, NonFiniteVertexFailsWithoutThrowing) {
  Mesh m = octahedron();
  m.V(5, 0) = std::nan("");
  SphereCertificate c;
  ASSERT_NO_THROW(c = certify_sphere_map(m.F, m.V));
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.off_sphere_ids, std::vector<std::int64_t>{5});
  EXPECT_EQ(c.max_norm_error, std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.failing_faces, (std::vector<std::int64_t>{4, 5, 6, 7}));  // the faces of vertex 5
  EXPECT_TRUE(std::isfinite(c.area_sum_over_4pi));
  EXPECT_EQ(count_folded_faces(m.F, m.V), 4);
}

TEST(Certificate, DoubleCoverIsNotCertified) {
  const Mesh m = octahedron();
  Eigen::MatrixX3i F2(16, 3);
  F2 << m.F, m.F;
  const SphereCertificate c = certify_sphere_map(F2, m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.flipped_faces, 0);
  EXPECT_NEAR(c.area_sum_over_4pi, 2.0, 1e-15);
  EXPECT_NEAR(c.min_face_area_ratio, 2.0, 1e-15);  // each face is 1/8 of the sphere, mean 1/16
  EXPECT_TRUE(contains(c.failure, "sum to 2 x 4pi")) << c.failure;
  EXPECT_TRUE(contains(c.failure, "2 times")) << c.failure;
}

TEST(Certificate, NoFacesIsNotCertified) {
  const Mesh m = octahedron();
  const SphereCertificate c = certify_sphere_map(Eigen::MatrixX3i(0, 3), m.V);
  EXPECT_FALSE(c.certified);
  EXPECT_TRUE(contains(c.failure, "no faces")) << c.failure;
}

TEST(Certificate, OutOfRangeIndexThrows) {
  Mesh m = octahedron();
  m.F(2, 1) = 6;
  EXPECT_THROW(certify_sphere_map(m.F, m.V), Error);
  EXPECT_THROW(count_folded_faces(m.F, m.V), Error);
}

int gmp_det_sign(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  mpq_class x[3], y[3], z[3];
  for (int k = 0; k < 3; ++k) x[k] = a(k), y[k] = b(k), z[k] = c(k);
  const mpq_class det = x[0] * (y[1] * z[2] - y[2] * z[1]) - x[1] * (y[0] * z[2] - y[2] * z[0]) +
                        x[2] * (y[0] * z[1] - y[1] * z[0]);
  return sgn(det);
}

TEST(Certificate, NearlyDegenerateFacesAreDecidedExactly) {
  // a, b on a tilted great circle, and candidates c near -(a + b) (on the same circle) moved by a
  // few ulps in each coordinate: the exact sign of det[a, b, c] varies among them, and the plain
  // floating-point determinant gets some of them wrong.
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.7, 0.55).normalized();
  const Eigen::Vector3d b = Eigen::Vector3d(-0.45, 0.2, 0.8).normalized();
  const Eigen::Vector3d c0 = (-(a + b)).normalized();
  std::vector<Eigen::Vector3d> P = {a, b};
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      for (int k = -3; k <= 3; ++k) {
        Eigen::Vector3d c = c0;
        const int steps[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          for (int s = 0; s < std::abs(steps[d]); ++s) {
            c(d) = std::nextafter(c(d), steps[d] > 0 ? 2.0 : -2.0);
          }
        }
        P.push_back(c);
      }
    }
  }
  Eigen::MatrixX3d S(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) S.row(static_cast<Eigen::Index>(i)) = P[i];
  Eigen::MatrixX3i F(S.rows() - 2, 3);
  std::vector<std::int64_t> expected;
  int positive = 0, naive_wrong = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    F.row(f) = Eigen::RowVector3i(0, 1, static_cast<int>(f + 2));
    const Eigen::Vector3d c = P[static_cast<std::size_t>(f + 2)];
    const int exact = gmp_det_sign(a, b, c);
    const double naive = a.dot(b.cross(c));
    if (exact > 0) ++positive;
    if (exact <= 0) expected.push_back(f);
    if ((naive > 0) != (exact > 0)) ++naive_wrong;
  }
  // The test means something only if both signs occur and rounding would misjudge some.
  ASSERT_GT(positive, 0);
  ASSERT_GT(static_cast<int>(expected.size()), 0);
  ASSERT_GT(naive_wrong, 0);
  const SphereCertificate cert = certify_sphere_map(F, S);
  EXPECT_EQ(cert.flipped_faces, static_cast<std::int64_t>(expected.size()));
  expected.resize(std::min<std::size_t>(expected.size(), 20));
  EXPECT_EQ(cert.failing_faces, expected);
  EXPECT_EQ(count_folded_faces(F, S), cert.flipped_faces);
}

TEST(Certificate, TinyPositiveDeterminantCountsPositive) {
  // det[e1, e2, c] = c_z = 1e-300 > 0.
  Eigen::MatrixX3d S(3, 3);
  S << 1, 0, 0, 0, 1, 0, -std::sqrt(0.5), -std::sqrt(0.5), 1e-300;
  const Eigen::MatrixX3i F = Eigen::RowVector3i(0, 1, 2);
  EXPECT_EQ(count_folded_faces(F, S), 0);
  EXPECT_EQ(certify_sphere_map(F, S).flipped_faces, 0);
  EXPECT_GT(signed_spherical_area(S.row(0), S.row(1), S.row(2)), 0);
}

TEST(Certificate, ZeroDeterminantCountsFlipped) {
  // Three points of the equator, exactly: det = 0.
  Eigen::MatrixX3d S(3, 3);
  S << 1, 0, 0, 0, 1, 0, -std::sqrt(0.5), -std::sqrt(0.5), 0;
  const Eigen::MatrixX3i F = Eigen::RowVector3i(0, 1, 2);
  const SphereCertificate c = certify_sphere_map(F, S);
  EXPECT_EQ(c.flipped_faces, 1);
  EXPECT_EQ(c.failing_faces, std::vector<std::int64_t>{0});
  EXPECT_EQ(count_folded_faces(F, S), 1);
  EXPECT_EQ(signed_spherical_area(S.row(0), S.row(1), S.row(2)), 0.0);
}

TEST(Certificate, SignedSphericalAreaOfKnownTriangles) {
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_NEAR(signed_spherical_area(x, y, z), kPi / 2, 1e-15);
  EXPECT_NEAR(signed_spherical_area(x, z, y), -kPi / 2, 1e-15);
  // A triangle larger than a quarter sphere (negative Van Oosterom-Strackee denominator): three
  // points 2 degrees north of the equator, 120 degrees apart, around the north pole. Girard:
  // area = 3 alpha - π, with alpha the angle between the planes of the two sides at a corner.
  const double lat = 2 * kPi / 180;
  Eigen::Vector3d p[3];
  for (int k = 0; k < 3; ++k) {
    const double lon = 2 * kPi * k / 3;
    p[k] = Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                           std::sin(lat));
  }
  ASSERT_LT(1 + p[0].dot(p[1]) + p[1].dot(p[2]) + p[2].dot(p[0]), 0);
  const Eigen::Vector3d n1 = p[0].cross(p[1]).normalized(), n2 = p[0].cross(p[2]).normalized();
  const double alpha = std::acos(n1.dot(n2));
  const double girard = 3 * alpha - kPi;
  ASSERT_GT(girard, kPi);
  EXPECT_NEAR(signed_spherical_area(p[0], p[1], p[2]), girard, 1e-12);
  EXPECT_NEAR(signed_spherical_area(p[0], p[2], p[1]), -girard, 1e-12);
}

TEST(Certificate, IcosphereIsCertifiedAndTheFirstTwentyFlipsAreListed) {
  const Mesh m = icosphere(4);
  const SphereCertificate c = certify_sphere_map(m.F, m.V);
  EXPECT_TRUE(c.certified) << c.failure;
  EXPECT_NEAR(c.area_sum_over_4pi, 1.0, 1e-14);
  EXPECT_GT(c.min_face_area_ratio, 0.5);
  EXPECT_LT(c.min_face_area_ratio, 1.0);

  // Flip 25 faces spread over several blocks: the first 20 in face order are listed.
  Mesh bad = m;
  std::vector<std::int64_t> flipped;
  for (int i = 0; i < 25; ++i) {
    const int f = 7 + 203 * i;
    std::swap(bad.F(f, 0), bad.F(f, 1));
    flipped.push_back(f);
  }
  const SphereCertificate b = certify_sphere_map(bad.F, bad.V);
  EXPECT_FALSE(b.certified);
  EXPECT_EQ(b.flipped_faces, 25);
  EXPECT_EQ(b.failing_faces, std::vector<std::int64_t>(flipped.begin(), flipped.begin() + 20));
  EXPECT_TRUE(contains(b.failure, "(25 in all)")) << b.failure;
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

TEST(Certificate, ResultsDoNotDependOnTheThreadCount) {
  const Mesh m = icosphere(6);  // 81920 faces: 20 blocks
  const Eigen::MatrixX3d S = jiggled(m.V, 1e-3);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const SphereCertificate c1 = certify_sphere_map(m.F, S);
  const DistortionStats d1 = map_distortion(m, S);
  omp_set_num_threads(2);
  const SphereCertificate c2 = certify_sphere_map(m.F, S);
  const DistortionStats d2 = map_distortion(m, S);
  omp_set_num_threads(saved);
  EXPECT_TRUE(c1.certified) << c1.failure;
  EXPECT_TRUE(same_bits(c1.area_sum_over_4pi, c2.area_sum_over_4pi));
  EXPECT_TRUE(same_bits(c1.min_face_area_ratio, c2.min_face_area_ratio));
  EXPECT_TRUE(same_bits(c1.max_norm_error, c2.max_norm_error));
  EXPECT_NEAR(c1.area_sum_over_4pi, 1.0, 1e-13);
  const double f1[] = {d1.area_ratio_min,       d1.area_ratio_max,      d1.area_log2_mean_abs,
                       d1.angle_error_mean_deg, d1.angle_error_max_deg, d1.conformal_mean,
                       d1.direction_mean_deg};
  const double f2[] = {d2.area_ratio_min,       d2.area_ratio_max,      d2.area_log2_mean_abs,
                       d2.angle_error_mean_deg, d2.angle_error_max_deg, d2.conformal_mean,
                       d2.direction_mean_deg};
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(same_bits(f1[i], f2[i])) << i;
  EXPECT_GT(d1.direction_mean_deg, 0);
}

TEST(Distortion, RadialProjectionOfAnIcosphereIsNearlyIsometric) {
  // The mesh is the icosphere itself (vertices on the sphere), S its radial projection (the same
  // points): the flat triangle of the sphere points is the mesh triangle, so the affine map is the
  // identity; the angles differ only by the spherical excess (a third of the face area per corner,
  // about 0.05 degrees at 5120 faces).
  const Mesh m = icosphere(4);
  const DistortionStats d = map_distortion(m, m.V);
  EXPECT_NEAR(d.conformal_mean, 1.0, 1e-12);
  EXPECT_LE(d.direction_mean_deg, 1e-12);
  const double excess_deg = 4 * kPi / 5120 / 3 * 180 / kPi;  // mean spherical excess per corner
  EXPECT_NEAR(d.angle_error_mean_deg, excess_deg, 0.01 * excess_deg);
  EXPECT_LT(d.angle_error_max_deg, 2 * excess_deg);
  // Flat and spherical faces differ in area by a factor 1 + O(face area) (2.5e-3 here), and the
  // shares by the variation of that factor: well under 1e-3.
  EXPECT_GT(d.area_ratio_min, 1 - 1e-3);
  EXPECT_LT(d.area_ratio_max, 1 + 1e-3);
  EXPECT_LT(d.area_log2_mean_abs, 1e-3);
}

TEST(Distortion, RadialProjectionOfAnEllipsoidIsDistorted) {
  Mesh m = icosphere(4);
  m.V.col(0) *= 2;  // an ellipsoid 2:1:1
  const Mesh centred = centred_mesh(m);
  const Eigen::MatrixX3d S = centred.V.rowwise().normalized();
  const DistortionStats d = map_distortion(centred, S);
  // Radial projection keeps directions exactly.
  EXPECT_LE(d.direction_mean_deg, 1e-12);
  // The projection is conformal at the tips and at the waist and most anisotropic in between:
  // at polar angle t from the long axis the sphere's metric stretches the ellipsoid's by
  // K(t) = 2 / sqrt((4 cos² t + sin² t) (4 sin² t + cos² t)) along the meridian relative to the
  // parallel (1.25 at 45 degrees). The faces are spread nearly evenly over the sphere, so their
  // mean ratio is close to the sphere average of max(K, 1/K) (1.13685...; the faces' uneven sizes
  // move the unweighted mean by a few percent of K - 1), and corner angles change by up to
  // 2 asin((K - 1) / (K + 1)) = 12.8 degrees in the smooth limit.
  double expected = 0;
  const int steps = 100000;
  for (int i = 0; i < steps; ++i) {
    const double t = (i + 0.5) * kPi / steps, c = std::cos(t), s = std::sin(t);
    const double k = 2 / std::sqrt((4 * c * c + s * s) * (4 * s * s + c * c));
    expected += std::max(k, 1 / k) * s * (kPi / steps) / 2;
  }
  EXPECT_NEAR(d.conformal_mean, expected, 0.05 * (expected - 1));
  EXPECT_GT(d.angle_error_mean_deg, 2);
  EXPECT_LT(d.angle_error_max_deg, 15);
  // Area: at the tips both directions shrink by 2 and at the waist neither does, so the ratio of
  // shares runs from A / (16 π) to A / (4 π), A the ellipsoid's area
  // 2 π (1 + (2 / e) asin e), e = sqrt(3) / 2. The faces at the tips are finite, so the minimum
  // is reached only to a few percent.
  const double e = std::sqrt(3.0) / 2, area = 2 * kPi * (1 + 2 / e * std::asin(e));
  EXPECT_NEAR(d.area_ratio_min, area / (16 * kPi), 0.03 * area / (16 * kPi));
  EXPECT_NEAR(d.area_ratio_max, area / (4 * kPi), 0.01 * area / (4 * kPi));
  EXPECT_GT(d.area_log2_mean_abs, 0.1);

  // The identity map of the ellipsoid's points onto the icosphere's is not radial: directions move.
  const Mesh sphere = icosphere(4);
  const DistortionStats moved = map_distortion(centred, sphere.V);
  EXPECT_GT(moved.direction_mean_deg, 5) << moved.direction_mean_deg;
}

// The per-face figures against a direct computation: every face's ratio of shares, sorted; the
// median as numpy takes it (the mean of the two middle values for an even count) and the 99th
// percentile by linear interpolation.
TEST(Distortion, PerFaceFiguresOfAnEllipsoidMatchADirectComputation) {
  Mesh m = icosphere(3);
  m.V.col(0) *= 2;
  m.V.col(2) *= 0.7;
  const Mesh centred = centred_mesh(m);
  const Eigen::MatrixX3d S = centred.V.rowwise().normalized();
  const DistortionStats d = map_distortion(centred, S);
  const Eigen::Index nf = m.F.rows();
  std::vector<double> area(nf), sphere(nf);
  double total = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = centred.V.row(m.F(f, 0)), b = centred.V.row(m.F(f, 1)),
                          c = centred.V.row(m.F(f, 2));
    area[f] = (b - a).cross(c - a).norm() / 2;
    total += area[f];
    sphere[f] = signed_spherical_area(S.row(m.F(f, 0)), S.row(m.F(f, 1)), S.row(m.F(f, 2)));
  }
  std::vector<double> l;
  int under_1 = 0, under_10 = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const double r = (sphere[f] / (4 * kPi)) / (area[f] / total);
    l.push_back(std::abs(std::log2(r)));
    under_1 += r < 0.01;
    under_10 += r < 0.1;
  }
  std::sort(l.begin(), l.end());
  ASSERT_EQ(l.size() % 2, 0u);
  const double median = (l[l.size() / 2 - 1] + l[l.size() / 2]) / 2;
  const double pos = 0.99 * static_cast<double>(l.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const double p99 = l[lo] + (l[lo + 1] - l[lo]) * (pos - static_cast<double>(lo));
  EXPECT_NEAR(d.area_log2_median_abs, median, 1e-12);
  EXPECT_NEAR(d.area_log2_p99_abs, p99, 1e-12);
  EXPECT_GT(d.area_log2_median_abs, 0.05);  // a distorted map: the figures are not all 0
  EXPECT_GT(d.area_log2_p99_abs, d.area_log2_median_abs);
  EXPECT_EQ(d.faces_under_1pct, static_cast<double>(under_1) / static_cast<double>(nf));
  EXPECT_EQ(d.faces_under_10pct, static_cast<double>(under_10) / static_cast<double>(nf));
  EXPECT_GT(d.chord_angle_error_mean_deg, 1);
}

TEST(Distortion, PerFaceFiguresOfTheIdentityAndOfAFold) {
  // The icosphere onto itself: the chord triangles are the mesh's, so their angles agree exactly,
  // and the shares differ only by the flat-to-spherical factor.
  const Mesh m = icosphere(4);
  const DistortionStats same = map_distortion(m, m.V);
  EXPECT_EQ(same.chord_angle_error_mean_deg, 0.0);
  EXPECT_LT(same.area_log2_median_abs, 1e-3);
  EXPECT_LT(same.area_log2_p99_abs, 2e-3);
  EXPECT_EQ(same.faces_under_1pct, 0.0);
  EXPECT_EQ(same.faces_under_10pct, 0.0);
  // Half the octahedron's faces folded: they count as ratio 0, so the 99th percentile is infinite.
  const Mesh o = octahedron();
  Eigen::MatrixX3d S = o.V;
  S.row(4) = Eigen::RowVector3d(0.1, 0.2, -1).normalized();
  const DistortionStats fold = map_distortion(o, S);
  EXPECT_GE(fold.faces_under_1pct, 0.5);
  EXPECT_TRUE(std::isinf(fold.area_log2_p99_abs));
}

TEST(Distortion, FoldedFaceShowsAsNegativeAreaRatio) {
  const Mesh m = octahedron();
  Eigen::MatrixX3d S = m.V;
  S.row(4) = Eigen::RowVector3d(0.1, 0.2, -1).normalized();
  const DistortionStats d = map_distortion(m, S);
  EXPECT_LT(d.area_ratio_min, 0);
  EXPECT_GT(d.angle_error_max_deg, 90);
}

TEST(Distortion, MismatchedMapThrows) {
  const Mesh m = octahedron();
  EXPECT_THROW(map_distortion(m, Eigen::MatrixX3d(5, 3)), Error);
}

}  // namespace
}  // namespace spheremorph
