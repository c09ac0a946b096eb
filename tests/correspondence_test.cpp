// Alignment and pairing of two meshes' features (paper §5): the similarity recovered from a
// moved copy, features paired to themselves, and the human pair of shared meshes.
#include "spheremorph/features/correspondence.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "helpers.h"
#include "spheremorph/features/features.h"

using namespace spheremorph;
using namespace spheremorph::test;

namespace {

/// `m` turned by `angle` about `axis`, scaled by `scale`, moved by `shift`.
Mesh moved_copy(const Mesh& m, double angle, const Eigen::Vector3d& axis, double scale,
                const Eigen::Vector3d& shift) {
  Mesh c = m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  c.V = ((m.V * R.transpose()) * scale).rowwise() + shift.transpose();
  return c;
}

}  // namespace

class MovedCopy : public ::testing::TestWithParam<const char*> {};

TEST_P(MovedCopy, RecoversTheSimilarityAndPairsEveryFeaturePointWithItself) {
  const Mesh a = usable_mesh(GetParam());
  const double angle = 2.1, scale = 0.37;
  const Eigen::Vector3d axis(0.3, -1, 0.5), shift(4, -7, 2);
  const Mesh b = moved_copy(a, angle, axis, scale, shift);
  const Features fa = detect_features(a), fb = detect_features(b);
  ASSERT_EQ(fa.regions.size(), fb.regions.size());
  ASSERT_EQ(fa.points.size(), fb.points.size());
  const Correspondence c = match_features(a, fa, b, fb);
  // T maps B back onto A: scale 1 / 0.37, rotation R^T.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  EXPECT_NEAR(c.b_to_a.scale * scale, 1.0, 1e-9);
  EXPECT_LT((c.b_to_a.rotation - R.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::MatrixX3d back = c.b_to_a.apply(b.V);
  EXPECT_LT((back - a.V).cwiseAbs().maxCoeff(), 1e-9 * std::sqrt(fa.area));
  EXPECT_EQ(c.regions.size(), fa.regions.size());
  for (const RegionPair& r : c.regions) EXPECT_EQ(r.a, r.b);
  EXPECT_EQ(c.points.size(), fa.points.size());
  for (const PointPair& p : c.points) {
    EXPECT_EQ(p.vertex_a, p.vertex_b);
    EXPECT_LT(p.distance, 1e-9);
  }
  std::printf("%s: %zu regions, %zu point pairs, %lld candidates, residual %.2e\n", GetParam(),
              c.regions.size(), c.points.size(), static_cast<long long>(c.candidates), c.residual);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, MovedCopy,
                         ::testing::Values("spot.obj", "human_man.obj", "armadillo.obj",
                                           "max_planck.obj"));

TEST(HumanPair, AlignsTheBodiesAndPairsFeaturePointsNearTheirTruePartners) {
  // human_man and human_woman share their connectivity: vertex i of one is vertex i of the other.
  const Mesh a = usable_mesh("human_man.obj"), b = usable_mesh("human_woman.obj");
  const Features fa = detect_features(a), fb = detect_features(b);
  const Correspondence c = match_features(a, fa, b, fb);
  const double root_a = std::sqrt(fa.area);
  const Eigen::MatrixX3d moved = c.b_to_a.apply(b.V);
  const double aligned = (moved - a.V).rowwise().norm().mean() / root_a;
  // A point pair is right when B's point, as a vertex of A, lies near A's point.
  double wrong = 0, sum = 0;
  for (const PointPair& p : c.points) {
    const double d = (a.V.row(p.vertex_a) - a.V.row(p.vertex_b)).norm() / root_a;
    sum += d;
    wrong += d > 0.05 ? 1 : 0;
  }
  std::printf(
      "regions A %zu B %zu, pairs %zu, points %zu, mean vertex distance after the "
      "alignment %.4f, mean true distance of the point pairs %.4f, %g over 5%%\n",
      fa.regions.size(), fb.regions.size(), c.regions.size(), c.points.size(), aligned,
      sum / std::max<std::size_t>(c.points.size(), 1), wrong);
  EXPECT_LT(aligned, 0.05);
  EXPECT_GE(c.points.size(), 10u);
  EXPECT_LE(wrong, 0.1 * static_cast<double>(c.points.size()));
}
