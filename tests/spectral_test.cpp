// The Laplace-Beltrami basis and ZoomOut (features/spectral.h): the sphere's eigenvalues, an
// M-orthonormal basis, small residuals, a map between a mesh and a moved, remeshed copy refined
// towards the truth, bad arguments refused.
#include "spheremorph/features/spectral.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "bent_partner.h"
#include "helpers.h"

using namespace spheremorph;
using namespace spheremorph::test;

namespace {

/// The mean distance on B, over √area(B), between b_of_a and the truth (vertex i ↔ i).
double error_of(const Mesh& B, const std::vector<std::int32_t>& b_of_a) {
  double sum = 0;
  for (std::size_t i = 0; i < b_of_a.size(); ++i) {
    sum += (B.V.row(b_of_a[i]) - B.V.row(static_cast<Eigen::Index>(i))).norm();
  }
  return sum / static_cast<double>(b_of_a.size()) / std::sqrt(surface_area(B));
}

}  // namespace

TEST(LaplaceBasis, TheSpheresEigenvaluesComeInTheirMultiplicities) {
  // On the sphere of unit area (r² = 1/4π) λ = 4π l(l + 1), 2l + 1 times: 0; 8π × 3; 24π × 5;
  // 48π × 7. The cotangent Laplacian of an icosphere of 10k vertices has them within 1%.
  const Mesh s = icosphere(5);
  const LaplaceBasis b = laplace_basis(s, 16);
  ASSERT_EQ(b.values.size(), 16);
  EXPECT_NEAR(b.values(0), 0, 1e-6);
  const double pi = std::numbers::pi;
  for (int i = 1; i < 16; ++i) {
    const int l = i < 4 ? 1 : i < 9 ? 2 : 3;
    const double exact = 4 * pi * l * (l + 1);
    EXPECT_NEAR(b.values(i), exact, 0.01 * exact) << "eigenvalue " << i;
  }
  EXPECT_NEAR(b.mass.sum(), 1, 1e-12);
  const Eigen::MatrixXd gram = b.vectors.transpose() * b.mass.asDiagonal() * b.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-8);
  for (int i = 0; i < 16; ++i) EXPECT_LT(b.residual(i), 1e-6 * (1 + b.values(i))) << i;
}

TEST(LaplaceBasis, AHundredPairsOfARealMeshConvergeAndDoNotDependOnItsSize) {
  const Mesh a = usable_mesh("spot.obj");
  Mesh big = a;
  big.V *= 7.5;
  const LaplaceBasis b = laplace_basis(a, 100), c = laplace_basis(big, 100);
  for (int i = 0; i < 100; ++i) {
    EXPECT_LT(b.residual(i), 1e-6 * (1 + b.values(i))) << "pair " << i;
    EXPECT_NEAR(b.values(i), c.values(i), 1e-6 * (1 + b.values(i))) << "pair " << i;
  }
  // Weyl's law: λ_k ≈ 4π k on a surface of unit area.
  EXPECT_NEAR(b.values(99) / (4 * std::numbers::pi * 99), 1, 0.25);
}

TEST(ZoomOut, AMapOntoABentRemeshedCopyComesBackTowardsTheTruth) {
  // B: spot bent by 40 degrees, stretched, bulged, moved and subdivided (its first vertices are
  // A's). The start: each vertex of A to a vertex of B a few rings off the truth, in one
  // direction (a slide, as the pose leaves). ZoomOut brings it back.
  const Mesh a = usable_mesh("spot.obj"), b = bent_partner(a, 5, 40, true);
  const LaplaceBasis ba = laplace_basis(a, 60), bb = laplace_basis(b, 60);
  std::vector<std::int32_t> slid(static_cast<std::size_t>(a.V.rows()));
  const Eigen::RowVector3d shift =
      0.06 * std::sqrt(surface_area(b)) * Eigen::RowVector3d(1, 1, 0).normalized();
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) {
    // The vertex of B nearest to the truth moved by `shift`.
    const Eigen::RowVector3d p = b.V.row(i) + shift;
    Eigen::Index best = 0;
    (b.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
    slid[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(best);
  }
  const double before = error_of(b, slid);
  ZoomOutOptions o;
  o.k_end = 60;
  const ZoomOutResult z = zoomout(a, ba, b, bb, slid, o);
  const double after = error_of(b, z.b_of_a);
  std::printf("zoomout on spot's bent copy: %.4f -> %.4f of sqrt(area)\n", before, after);
  EXPECT_GT(before, 0.04);
  EXPECT_LT(after, 0.5 * before);
  EXPECT_LT(after, 0.03);
  ASSERT_EQ(z.C.rows(), 60);
  // Its functional map is nearly orthogonal (the map nearly preserves area).
  EXPECT_LT((z.C.transpose() * z.C - Eigen::MatrixXd::Identity(60, 60)).norm() / std::sqrt(60.0),
            0.5);
  // The adjoint direction takes B's first vertices back near themselves on A.
  std::vector<Eigen::Index> rows;
  std::vector<std::int32_t> seeds;
  for (Eigen::Index i = 0; i < a.V.rows(); i += 7) {
    rows.push_back(i);
    seeds.push_back(static_cast<std::int32_t>(i));
  }
  const std::vector<std::int32_t> back = a_of_b(a, ba, bb, z.C, rows, seeds);
  double sum = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) sum += (a.V.row(back[k]) - a.V.row(rows[k])).norm();
  EXPECT_LT(sum / static_cast<double>(rows.size()) / std::sqrt(surface_area(a)), 0.03);
}

TEST(ZoomOut, RefusesBadSizesAndMaps) {
  const Mesh s = icosphere(2);
  const LaplaceBasis b = laplace_basis(s, 20);
  std::vector<std::int32_t> id(static_cast<std::size_t>(s.V.rows()));
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::int32_t>(i);
  const auto code = [&](auto&& f) { return thrown_error(f).code(); };
  EXPECT_EQ(code([&] { laplace_basis(s, 0); }), ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] { laplace_basis(s, static_cast<int>(s.V.rows())); }),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] { laplace_basis(s, 10, 10); }), ErrorCode::InvalidArgument);
  ZoomOutOptions o;
  o.k_end = 30;  // more than the bases hold
  EXPECT_EQ(code([&] { zoomout(s, b, s, b, id, o); }), ErrorCode::InvalidArgument);
  o.k_end = 20;
  o.k_step = 0;
  EXPECT_EQ(code([&] { zoomout(s, b, s, b, id, o); }), ErrorCode::InvalidArgument);
  o.k_step = 5;
  std::vector<std::int32_t> bad = id;
  bad[3] = static_cast<std::int32_t>(s.V.rows());
  EXPECT_EQ(code([&] { zoomout(s, b, s, b, bad, o); }), ErrorCode::InvalidArgument);
  bad.pop_back();
  EXPECT_EQ(code([&] { zoomout(s, b, s, b, bad, o); }), ErrorCode::InvalidArgument);
  // The identity is a fixed point.
  EXPECT_EQ(zoomout(s, b, s, b, id, o).b_of_a, id);
}
