// B posed onto A through the sphere maps (features/sphere_pose.h): the turn of B's sphere found
// by the search, and a bent copy posed back onto the mesh it was bent from.
#include "spheremorph/features/sphere_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "bent_partner.h"
#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/sphere_map.h"

using namespace spheremorph;
using namespace spheremorph::test;

namespace {

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

struct Case {
  Mesh A, B;
  Eigen::MatrixX3d S_a, S_b;
  Eigen::Matrix3d Q;  ///< S_b = Q S_a, row by row
};

/// spot and a copy bent by 45° (the same connectivity), whose map is spot's map turned by Q: the
/// pose's partners at the right rotation are exact.
const Case& bent_spot() {
  static const Case c = [] {
    Case k;
    k.A = usable_mesh("spot.obj");
    k.B = bent_partner(k.A, 7, 45, false);
    SphereMapOptions o;
    o.objective = SphereObjective::Equiareal;
    k.S_a = map_to_sphere(k.A, o).S;
    k.Q = Eigen::AngleAxisd(2.2, Eigen::Vector3d(-0.4, 1, 0.7).normalized()).toRotationMatrix();
    k.S_b = k.S_a * k.Q.transpose();
    return k;
  }();
  return c;
}

/// How far the pose's turn is from the true one (B's map is A's turned by Q), in degrees.
double miss_degrees(const Case& c, const SpherePose& p) {
  return degrees(Eigen::AngleAxisd(p.rotation * c.Q).angle());
}

/// The mean distance of each posed vertex from its own on A, over √area(A).
double own_vertex_error(const Case& c, const SpherePose& p) {
  double error = 0;
  for (Eigen::Index v = 0; v < c.A.V.rows(); ++v) error += (p.X.row(v) - c.A.V.row(v)).norm();
  return error / (static_cast<double>(c.A.V.rows()) * std::sqrt(surface_area(c.A)));
}

}  // namespace

TEST(SpherePose, FindsTheTurnOfBsSphereAndPosesABentCopyBackOntoTheMesh) {
  const Case& c = bent_spot();
  const SpherePose p = search_sphere_pose(c.A, c.S_a, c.B, c.S_b);
  const double miss = miss_degrees(c, p), error = own_vertex_error(c, p);
  std::printf(
      "rotation %.2f deg from the true one; fit %.4f; posed vertex to its own %.4f of "
      "sqrt(area); %d rotations evaluated\n",
      miss, p.fit, error, p.evaluations);
  EXPECT_LT(miss, 3.0);
  EXPECT_LT(p.fit, 0.015);  // the pose turns B's edges but does not undo its 15% stretch
  EXPECT_LT(error, 0.02);
  ASSERT_EQ(p.X.rows(), c.B.V.rows());
  EXPECT_TRUE(p.X.allFinite());
  // One clearly best turn: every other turn of the candidates scores worse by a margin.
  std::printf("ambiguity %.3f (runner-up score %.4f, score %.4f, stretch %.3f)\n", p.ambiguity,
              p.runner_up_score, p.score, p.stretch);
  EXPECT_LT(p.ambiguity, 0.85);
  EXPECT_GT(p.runner_up_score, p.score);
  EXPECT_DOUBLE_EQ(p.score, p.fit + SpherePoseOptions{}.stretch_weight * p.stretch);
}

// A large B is searched on a proxy (its vertices sampled, triangulated through its map) and posed
// whole at the chosen turn: made to happen here by a proxy of 1000 of spot's 2930 vertices.
TEST(SpherePose, ALargeBIsSearchedOnAProxyAndPosedWhole) {
  const Case& c = bent_spot();
  SpherePoseOptions o;
  o.proxy_vertices = 1000;
  const SpherePose p = search_sphere_pose(c.A, c.S_a, c.B, c.S_b, o);
  const SpherePose whole = search_sphere_pose(c.A, c.S_a, c.B, c.S_b);
  const double miss = miss_degrees(c, p), error = own_vertex_error(c, p);
  std::printf(
      "proxy: rotation %.2f deg from the true one (whole: %.2f); fit %.4f (%.4f); posed "
      "vertex to its own %.4f of sqrt(area); ambiguity %.3f (%.3f)\n",
      miss, miss_degrees(c, whole), p.fit, whole.fit, error, p.ambiguity, whole.ambiguity);
  EXPECT_LT(miss, 3.0);
  EXPECT_LT(error, 0.02);
  EXPECT_LT(p.ambiguity, 0.85);
  ASSERT_EQ(p.X.rows(), c.B.V.rows());
  // The fit and score are the whole B's at that turn.
  const SpherePose at = pose_on_spheres(c.A, c.S_a, c.B, c.S_b, p.rotation);
  EXPECT_EQ(p.fit, at.fit);
  EXPECT_EQ(p.score, at.score);
  EXPECT_EQ(p.X, at.X);
}

// A different shape fits several turns about as well: spot_small posed onto bunny_small fits
// A to 1.3% once bent, like a bent copy, but its best turn is not clearly the best (measured
// 0.95; the bent copies of ground truth 2 0.64-0.80, docs/features.md).
TEST(SpherePose, ADifferentShapeFitsSeveralTurnsAboutAsWell) {
  const Mesh A = usable_mesh("bunny_small.obj"), B = usable_mesh("spot_small.obj");
  const SpherePose p = search_sphere_pose(A, map_to_sphere(A).S, B, map_to_sphere(B).S);
  std::printf("fit %.4f, ambiguity %.3f (runner-up score %.4f)\n", p.fit, p.ambiguity,
              p.runner_up_score);
  EXPECT_GT(p.ambiguity, 0.85);
  EXPECT_LE(p.ambiguity, 1.0);
}

TEST(SpherePose, AWrongTurnPosesWorseThanTheFoundOne) {
  const Case& c = bent_spot();
  const Eigen::Matrix3d right = c.Q.transpose();
  const SpherePose at = pose_on_spheres(c.A, c.S_a, c.B, c.S_b, right);
  const SpherePose off = pose_on_spheres(c.A, c.S_a, c.B, c.S_b,
                                         Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * right);
  std::printf("fit at the true turn %.4f, 40 deg off %.4f; stretch %.3f, %.3f\n", at.fit, off.fit,
              at.stretch, off.stretch);
  EXPECT_LT(2 * at.fit, off.fit);
  // Turning B's sphere the wrong way also asks its edges to stretch more to lie on A.
  EXPECT_LT(at.stretch, off.stretch);
}

TEST(SpherePose, RefusesBadOptions) {
  const Case& c = bent_spot();
  for (int k = 0; k < 7; ++k) {
    SpherePoseOptions o;
    if (k == 0) o.samples = 2;
    if (k == 1) o.radius = 0;
    if (k == 2) o.hold = -1;
    if (k == 3) o.candidates = 0;
    if (k == 4) o.stretch_weight = -0.1;
    if (k == 5) o.stretch_weight = std::numeric_limits<double>::infinity();
    if (k == 6) o.proxy_vertices = 50;
    try {
      search_sphere_pose(c.A, c.S_a, c.B, c.S_b, o);
      ADD_FAILURE() << "option set " << k << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
  }
}
