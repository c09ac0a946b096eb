// Tests of closest_point_on_triangle: each region of the plane (the interior, the three edges,
// the three corners) on a triangle whose answers are known, and against a dense sampling of random
// triangles (acute, obtuse, slivers) for random points.
#include "core/closest_point.h"

#include <gtest/gtest.h>

#include <random>

namespace spheremorph::test {
namespace {

using detail::closest_point_on_triangle;
using detail::TrianglePoint;

const Eigen::Vector3d kA(0, 0, 0), kB(2, 0, 0), kC(0, 2, 0);

void expect_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_LT((got - want).norm(), 1e-12) << got.transpose() << " against " << want.transpose();
}

void expect_consistent(const TrianglePoint& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
  EXPECT_GE(q.barycentric.minCoeff(), 0);
  EXPECT_NEAR(q.barycentric.sum(), 1, 1e-12);
  const Eigen::Vector3d from_weights =
      q.barycentric(0) * a + q.barycentric(1) * b + q.barycentric(2) * c;
  EXPECT_LT((from_weights - q.point).norm(), 1e-9 * (1 + q.point.norm()));
}

TEST(ClosestPointOnTriangle, EachRegionOfTheRightTriangle) {
  // Above the interior: the foot of the perpendicular.
  TrianglePoint q = closest_point_on_triangle({0.5, 0.5, 3}, kA, kB, kC);
  expect_near(q.point, {0.5, 0.5, 0});
  expect_near(q.barycentric, {0.5, 0.25, 0.25});
  // Beyond each corner.
  expect_near(closest_point_on_triangle({-1, -1, 1}, kA, kB, kC).point, kA);
  expect_near(closest_point_on_triangle({3, -0.5, -1}, kA, kB, kC).point, kB);
  expect_near(closest_point_on_triangle({-0.5, 3, 0}, kA, kB, kC).point, kC);
  // Beyond each edge: the foot on the edge.
  q = closest_point_on_triangle({1.5, -2, 1}, kA, kB, kC);  // edge ab
  expect_near(q.point, {1.5, 0, 0});
  expect_near(q.barycentric, {0.25, 0.75, 0});
  q = closest_point_on_triangle({-2, 0.5, -1}, kA, kB, kC);  // edge ac
  expect_near(q.point, {0, 0.5, 0});
  expect_near(q.barycentric, {0.75, 0, 0.25});
  q = closest_point_on_triangle({2, 1, 5}, kA, kB, kC);  // edge bc, at its middle's side
  expect_near(q.point, {1.5, 0.5, 0});
  expect_near(q.barycentric, {0, 0.75, 0.25});
  // A point of the triangle is its own nearest point.
  expect_near(closest_point_on_triangle({0.3, 1.1, 0}, kA, kB, kC).point, {0.3, 1.1, 0});
}

TEST(ClosestPointOnTriangle, NoSampleOfRandomTrianglesIsNearer) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const auto random_point = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  constexpr int kSteps = 60;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a = random_point(), b = random_point();
    // Every fourth triangle a sliver: c close to the segment ab.
    const Eigen::Vector3d c = trial % 4 == 0
                                  ? Eigen::Vector3d(0.3 * a + 0.7 * b + 1e-3 * random_point())
                                  : random_point();
    const Eigen::Vector3d p = 2 * random_point();
    const TrianglePoint q = closest_point_on_triangle(p, a, b, c);
    expect_consistent(q, a, b, c);
    const double d = (q.point - p).norm();
    double sampled = 1e300;
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; i + j <= kSteps; ++j) {
        const double u = static_cast<double>(i) / kSteps, v = static_cast<double>(j) / kSteps;
        sampled = std::min(sampled, (a + u * (b - a) + v * (c - a) - p).norm());
      }
    }
    EXPECT_LE(d, sampled + 1e-12) << "trial " << trial;
    // And within the grid's spacing of the best sample (a point of the triangle is never more
    // than a grid cell from a sample).
    const double cell = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / kSteps;
    EXPECT_GE(d, sampled - cell) << "trial " << trial;
  }
}

TEST(ClosestPointOnTriangle, DegenerateTrianglesGiveAPointOfTheirCorners) {
  // A segment (c on ab) and a point (all corners equal).
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0.5, 0, 0);
  const TrianglePoint q = closest_point_on_triangle({0.25, 1, 0}, a, b, c);
  expect_consistent(q, a, b, c);
  expect_near(q.point, {0.25, 0, 0});
  const TrianglePoint r = closest_point_on_triangle({1, 2, 3}, b, b, b);
  expect_consistent(r, b, b, b);
  expect_near(r.point, b);
}

}  // namespace
}  // namespace spheremorph::test
