// The rotation-aware interpolation (morph/interpolate_arap.h): rigid motions stay rigid (where
// linear visibly shrinks), scale is geometric and the centroid moves on a line, a bent pair keeps
// its volume and edge lengths far better than linear, t = 0 and 1 are the ends bit for bit, the
// result does not depend on the thread count, and a real merged mesh (slivers, coincident
// vertices) gives finite, bounded frames.
#include "spheremorph/morph/interpolate_arap.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "helpers.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/morph/frame_figures.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/morph/self_intersections.h"

namespace spheremorph {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

Eigen::MatrixX3d rotated(const Eigen::MatrixX3d& V, double degrees, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * kDegree, axis.normalized()).toRotationMatrix();
  return V * R.transpose();
}

/// The largest |edge length of P / edge length of Q − 1| over the faces' edges.
double worst_length_change(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P,
                           const Eigen::MatrixX3d& Q, double factor = 1) {
  double worst = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3);
      const double q = factor * (Q.row(i) - Q.row(j)).norm();
      worst = std::max(worst, std::abs((P.row(i) - P.row(j)).norm() / q - 1));
    }
  }
  return worst;
}

/// The mesh bent about its middle principal axis by up to ±bend/2 along its major axis (as the
/// benchmark's and ../shared/tools/deform_pair.py's partners), rotated, scaled and moved.
Eigen::MatrixX3d bent(const Mesh& m, double bend_degrees, double turn_degrees, double scale) {
  const Eigen::RowVector3d c = m.V.colwise().mean();
  const Eigen::MatrixX3d X = m.V.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(X.transpose() * X);
  const Eigen::Vector3d major = axes.eigenvectors().col(2), middle = axes.eigenvectors().col(1);
  const Eigen::VectorXd along = X * major;
  const double reach = along.cwiseAbs().maxCoeff();
  Eigen::MatrixX3d Y(X.rows(), 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::AngleAxisd turn(0.5 * bend_degrees * kDegree * along(i) / reach, middle);
    Y.row(i) = (turn * X.row(i).transpose()).transpose();
  }
  Eigen::MatrixX3d out = scale * rotated(Y, turn_degrees, Eigen::Vector3d(0.3, 1, 0.2));
  out.rowwise() += c + Eigen::RowVector3d(2, -1, 0.5);
  return out;
}

TEST(ArapInterpolation, RigidRotationsStayRigidWhereLinearShrinks) {
  const Mesh m = test::usable_mesh("spot_small.obj");
  for (const double degrees : {90.0, 179.0, 270.0}) {
    const Eigen::MatrixX3d B = rotated(m.V, degrees, Eigen::Vector3d(0.2, 1, -0.4));
    const ArapInterpolator arap(m.F, m.V, B);
    const LinearInterpolator linear(m.V, B);
    for (const double t : {0.25, 0.5, 0.75}) {
      // Every frame is A turned: each edge keeps its length (to the solver's rounding).
      EXPECT_LT(worst_length_change(m.F, arap.positions(t), m.V), 1e-7) << degrees << "° t " << t;
    }
    const FrameFigures f = frame_figures(m.F, m.V, B, arap.positions(0.5), 0.5);
    EXPECT_LT(f.edge_deviation, 1e-8) << degrees;
    EXPECT_NEAR(f.volume_ratio, 1.0, 1e-8) << degrees;
    // Linear blends through a shrunken middle: across the axis by cos(45°) at a quarter turn
    // (half the volume), nearly to a line at half a turn (a quarter turn the other way at 270°).
    const FrameFigures g = frame_figures(m.F, m.V, B, linear.positions(0.5), 0.5);
    EXPECT_GT(g.edge_deviation, 0.15) << degrees;
    EXPECT_LT(g.volume_ratio, 0.55) << degrees;
    EXPECT_NEAR(arap.stats().rotation_degrees, degrees > 180 ? 360 - degrees : degrees, 1e-6);
  }
}

TEST(ArapInterpolation, ScaleIsGeometricAndTheCentroidMovesOnALine) {
  const Mesh m = test::usable_mesh("spot_small.obj");
  const Eigen::RowVector3d shift(3, -2, 5);
  const Eigen::MatrixX3d B = (4.0 * m.V).rowwise() + shift;
  const ArapInterpolator arap(m.F, m.V, B);
  EXPECT_NEAR(arap.stats().scale, 4.0, 1e-12);
  const Eigen::MatrixX3d P = arap.positions(0.5);
  // Every edge twice as long at t = 1/2 (4^(1/2)), not 2.5 times as linear's.
  EXPECT_LT(worst_length_change(m.F, P, m.V, 2.0), 1e-8);
  // P = 2 A + c: the centroid (vertices weighted by area, the same for A and B here) halfway
  // between the two ends' centroids, cA and 4 cA + shift.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m.V.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    for (int k = 0; k < 3; ++k) w[m.F(f, k)] += (b - a).cross(c - a).norm();
  }
  const Eigen::RowVector3d ca = (m.V.transpose() * w).transpose() / w.sum();
  const Eigen::MatrixX3d offset = P - 2.0 * m.V;
  const Eigen::RowVector3d expected = 0.5 * ca + 0.5 * shift;
  EXPECT_LT((offset.rowwise() - expected).cwiseAbs().maxCoeff(), 1e-9 * shift.norm());
}

TEST(ArapInterpolation, ABentPairKeepsItsVolumeAndLengthsBetterThanLinear) {
  for (const char* name : {"hand.obj", "armadillo.obj"}) {
    const Mesh m = test::usable_mesh(name);
    const Eigen::MatrixX3d B = bent(m, 70, 120, 1.5);
    const ArapInterpolator arap(m.F, m.V, B);
    const FrameFigures a = frame_figures(m.F, m.V, B, arap.positions(0.5), 0.5);
    const FrameFigures l =
        frame_figures(m.F, m.V, B, LinearInterpolator(m.V, B).positions(0.5), 0.5);
    EXPECT_LT(a.edge_deviation, 0.5 * l.edge_deviation) << name;
    EXPECT_GT(a.volume_ratio, 0.8) << name;
    EXPECT_LT(a.volume_ratio, 1.25) << name;
    EXPECT_LT(l.volume_ratio, 0.8) << name;  // the collapse arap is for
  }
}

TEST(ArapInterpolation, TheEndsAreExactCopiesAndTIsChecked) {
  const Mesh m = test::usable_mesh("spot_small.obj");
  const Eigen::MatrixX3d B = bent(m, 50, 30, 1.2);
  const ArapInterpolator arap(m.F, m.V, B);
  EXPECT_TRUE((arap.positions(0.0).array() == m.V.array()).all());
  EXPECT_TRUE((arap.positions(1.0).array() == B.array()).all());
  // The frames run into the ends without a jump.
  EXPECT_LT((arap.positions(1e-9) - m.V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((arap.positions(1 - 1e-9) - B).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(arap.name(), "arap");
  for (const double t : {-0.1, 1.5, std::nan("")}) {
    EXPECT_EQ(test::thrown_error([&] { (void)arap.positions(t); }).code(),
              ErrorCode::InvalidArgument);
  }
  EXPECT_EQ(test::thrown_error([&] { ArapInterpolator(m.F, m.V, B.topRows(10)); }).code(),
            ErrorCode::InvalidArgument);
  Eigen::MatrixX3i bad = m.F;
  bad(0, 0) = static_cast<int>(m.V.rows());
  EXPECT_EQ(test::thrown_error([&] { ArapInterpolator(bad, m.V, B); }).code(),
            ErrorCode::InvalidArgument);
}

TEST(ArapInterpolation, TheSameBitsForOneAndTwoThreads) {
  // Over the size at which a frame's transformations are computed in parallel.
  const Mesh m = subdivide_midpoint(test::usable_mesh("spot_small.obj"), 3);
  ASSERT_GT(m.V.rows(), 50'000);
  const Eigen::MatrixX3d B = bent(m, 40, 60, 1.3);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Eigen::MatrixX3d one = ArapInterpolator(m.F, m.V, B).positions(0.4);
  omp_set_num_threads(2);
  const Eigen::MatrixX3d two = ArapInterpolator(m.F, m.V, B).positions(0.4);
  omp_set_num_threads(threads);
  EXPECT_TRUE((one.array() == two.array()).all());
}

TEST(ArapInterpolation, AMergedMeshOfTheOverlayGivesFiniteBoundedFrames) {
  // spot_small into bunny_small with the paper objective's maps and no features: the merged mesh
  // has slivers and vertices that coincide.
  MorphOptions options;
  options.features = FeatureMode::Off;
  options.map.objective = SphereObjective::Paper;
  const MorphResult r = morph_meshes(test::usable_mesh("spot_small.obj"),
                                     test::usable_mesh("bunny_small.obj"), options);
  const MergedMesh& merged = r.overlay.merged;
  const ArapInterpolator arap(merged);
  const Eigen::RowVector3d lo =
      merged.PA.colwise().minCoeff().cwiseMin(merged.PB.colwise().minCoeff());
  const Eigen::RowVector3d hi =
      merged.PA.colwise().maxCoeff().cwiseMax(merged.PB.colwise().maxCoeff());
  const double size = (hi - lo).norm();
  for (const double t : {0.1, 0.5, 0.9}) {
    const Eigen::MatrixX3d P = arap.positions(t);
    ASSERT_TRUE(P.allFinite()) << t;
    // Within a few times the ends' extent of their box.
    const Eigen::RowVector3d c = 0.5 * (lo + hi);
    EXPECT_LT((P.rowwise() - c).rowwise().norm().maxCoeff(), 2 * size) << t;
  }
  EXPECT_LT(arap.stats().fit_a, 1e-9);
}

TEST(ArapInterpolation, OnTheOverlaysMergedMeshItSolvesOnTheInputsAndKeepsSliversApart) {
  const Mesh a = test::usable_mesh("spot_small.obj"), b = test::usable_mesh("bunny_small.obj");
  // The paper objective's maps without features: the merged mesh full of slivers that this
  // test is about (the default maps leave far fewer).
  MorphOptions options;
  options.features = FeatureMode::Off;
  options.map.objective = SphereObjective::Paper;
  const MorphResult r = morph_meshes(a, b, options);
  const MergedMesh& merged = r.overlay.merged;
  ASSERT_EQ(merged.FA.rows(), a.F.rows());
  ASSERT_EQ(merged.FB.rows(), b.F.rows());
  const ArapInterpolator carried(merged);
  EXPECT_TRUE(carried.stats().carried);
  EXPECT_EQ(carried.stats().solved_vertices, a.V.rows() + b.V.rows());
  EXPECT_GT(carried.stats().carry_detail, 0.0);
  EXPECT_TRUE((carried.positions(0.0).array() == merged.PA.array()).all());
  EXPECT_TRUE((carried.positions(1.0).array() == merged.PB.array()).all());
  EXPECT_LT((carried.positions(1e-9) - merged.PA).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((carried.positions(1 - 1e-9) - merged.PB).cwiseAbs().maxCoeff(), 1e-6);
  // The same merged mesh made by hand (no input faces): solved on itself.
  MergedMesh by_hand = merged;
  by_hand.FA.resize(0, 3);
  by_hand.FB.resize(0, 3);
  const ArapInterpolator direct(by_hand);
  EXPECT_FALSE(direct.stats().carried);
  EXPECT_EQ(direct.stats().solved_vertices, merged.vertex_count());
  // Solved on the merged mesh, its slivers' frames are noise and nearly coincident faces cross
  // in between; carried from the inputs they stay apart, at least as well as with linear.
  const LinearInterpolator linear(merged);
  std::int64_t sum_carried = 0, sum_linear = 0;
  for (const double t : {0.25, 0.5, 0.75}) {
    const std::int64_t c = self_intersections(merged.F, carried.positions(t)).pairs;
    const std::int64_t d = self_intersections(merged.F, direct.positions(t)).pairs;
    sum_carried += c;
    sum_linear += self_intersections(merged.F, linear.positions(t)).pairs;
    EXPECT_LE(4 * c, d) << t;
  }
  EXPECT_LE(sum_carried, sum_linear);
  // Input faces that do not fit the merged mesh are refused.
  MergedMesh short_a = merged;
  short_a.FA = merged.FA.topRows(merged.FA.rows() / 2);
  EXPECT_EQ(test::thrown_error([&] { ArapInterpolator{short_a}; }).code(),
            ErrorCode::InvalidArgument);
  MergedMesh bad_source = merged;
  bad_source.source(0, 0) = static_cast<std::int32_t>(a.V.rows());
  EXPECT_EQ(test::thrown_error([&] { ArapInterpolator{bad_source}; }).code(),
            ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace spheremorph
