// Tests of mesh_diameter: against brute force on random sets and meshes (exact, or within the
// proven factor), small and degenerate inputs, and the time at one million points.
#include "sphere/diameter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"

namespace spheremorph::test {
namespace {

using detail::Diameter;
using detail::mesh_diameter;

double distance(const Eigen::MatrixX3d& V, int a, int b) { return (V.row(a) - V.row(b)).norm(); }

double brute_force(const Eigen::MatrixX3d& V) {
  double best = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < V.rows(); ++j) {
      best = std::max(best, (V.row(i) - V.row(j)).squaredNorm());
    }
  }
  return std::sqrt(best);
}

// The result is a real pair of V, ordered, of the reported length, and the true diameter lies in
// [length, length / lower_bound_factor]. Returns whether the result was exact.
bool check_against_brute_force(const Eigen::MatrixX3d& V, const std::string& what) {
  const Diameter d = mesh_diameter(V);
  const double truth = brute_force(V);
  EXPECT_LT(d.pair[0], d.pair[1]) << what;
  EXPECT_GE(d.pair[0], 0) << what;
  EXPECT_LT(d.pair[1], V.rows()) << what;
  EXPECT_EQ(d.length, distance(V, d.pair[0], d.pair[1])) << what;
  EXPECT_GT(d.lower_bound_factor, 0.97) << what;
  EXPECT_LE(d.lower_bound_factor, 1.0) << what;
  EXPECT_LE(d.length, truth) << what;
  EXPECT_LE(truth, d.length / d.lower_bound_factor) << what;
  if (d.lower_bound_factor == 1) EXPECT_EQ(d.length, truth) << what;
  return d.lower_bound_factor == 1;
}

Eigen::MatrixX3d random_points(int n, int kind, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d V(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    switch (kind) {
      case 0:  // a cube
        p = Eigen::Vector3d(u(rng), u(rng), u(rng));
        break;
      case 1:  // a Gaussian cloud stretched along x
        p.x() *= 4;
        break;
      case 2:  // an ellipsoid surface
        p = p.normalized().cwiseProduct(Eigen::Vector3d(1, 0.7, 0.4));
        break;
      case 3:  // a flat disc far from the origin
        p = Eigen::Vector3d(u(rng), u(rng), 0) * 1e3 + Eigen::Vector3d(1e6, -2e6, 5e5);
        break;
      case 4:  // an integer grid: many ties
        p = Eigen::Vector3d(std::round(5 * u(rng)), std::round(5 * u(rng)), std::round(u(rng)));
        break;
      case 5:  // points on a round sphere: every point is nearly in a farthest pair
        p.normalize();
        break;
      default:  // collinear
        p = Eigen::Vector3d(1, 2, 3) * u(rng);
        break;
    }
    V.row(i) = p;
  }
  return V;
}

TEST(Diameter, MatchesBruteForceOnRandomSets) {
  std::mt19937_64 rng(20240611);
  int exact = 0, total = 0;
  for (int kind = 0; kind <= 6; ++kind) {
    // Small sets go straight to brute force; the larger ones through the pruning stages.
    for (int n : {7, 200, 3500, 9000}) {
      const Eigen::MatrixX3d V = random_points(n, kind, rng);
      exact +=
          check_against_brute_force(V, "kind " + std::to_string(kind) + " n " + std::to_string(n));
      ++total;
    }
  }
  // Only round spheres of more than 3000 points may end with a bound rather than exactly.
  EXPECT_GE(exact, total - 2);
}

TEST(Diameter, MatchesBruteForceOnMeshes) {
  for (const char* name :
       {"fish.obj", "spot_small.obj", "bunny.obj", "max_planck.obj", "armadillo.obj"}) {
    const Mesh mesh = prepare_usable_mesh(read_soup(shared_mesh(name)));
    EXPECT_TRUE(check_against_brute_force(mesh.V, name)) << name << " not exact";
  }
}

TEST(Diameter, BoundHoldsOnRoundSpheres) {
  // On a round sphere the candidates do not shrink, so the pruning gives up and the factor is a
  // proven bound rather than 1; it must still hold.
  std::mt19937_64 rng(5);
  for (int n : {5000, 20000}) {
    const Eigen::MatrixX3d V = random_points(n, 5, rng);
    check_against_brute_force(V, "sphere n " + std::to_string(n));
  }
}

TEST(Diameter, SmallAndDegenerateInputs) {
  Diameter d = mesh_diameter(Eigen::MatrixX3d(0, 3));
  EXPECT_EQ(d.length, 0);
  Eigen::MatrixX3d one(1, 3);
  one << 1, 2, 3;
  d = mesh_diameter(one);
  EXPECT_EQ(d.pair[0], 0);
  EXPECT_EQ(d.pair[1], 0);
  EXPECT_EQ(d.length, 0);

  Eigen::MatrixX3d two(2, 3);
  two << 1, 2, 3, 4, 6, 3;
  d = mesh_diameter(two);
  EXPECT_EQ(d.pair[0], 0);
  EXPECT_EQ(d.pair[1], 1);
  EXPECT_EQ(d.length, 5);
  EXPECT_EQ(d.lower_bound_factor, 1);

  // All points equal, also in the staged path.
  const Eigen::MatrixX3d same = Eigen::MatrixX3d::Constant(5000, 3, 0.25);
  d = mesh_diameter(same);
  EXPECT_EQ(d.length, 0);
  EXPECT_EQ(d.lower_bound_factor, 1);

  Eigen::MatrixX3d bad = Eigen::MatrixX3d::Zero(4, 3);
  bad(2, 1) = std::nan("");
  try {
    mesh_diameter(bad);
    ADD_FAILURE() << "no error for a NaN";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

TEST(Diameter, Deterministic) {
  std::mt19937_64 rng(11);
  const Eigen::MatrixX3d V = random_points(50000, 2, rng);
  const Diameter a = mesh_diameter(V), b = mesh_diameter(V);
  EXPECT_EQ(a.pair, b.pair);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.lower_bound_factor, b.lower_bound_factor);
}

// One million points: an ellipsoid (with its major axis ends planted, so the answer is known) and
// a round sphere (the worst case for the pruning). Its speed is measured by bench_sphere_map's
// thermal rows, not here.
TEST(Diameter, OneMillionPoints) {
  std::mt19937_64 rng(3);
  for (int kind : {2, 5}) {
    Eigen::MatrixX3d V = random_points(1000000, kind, rng);
    V.row(123456) << -1, 0, 0;
    V.row(654321) << 1, 0, 0;
    const Diameter d = mesh_diameter(V);
    if (kind == 2) {  // exact: the planted major axis
      EXPECT_EQ(d.pair[0], 123456);
      EXPECT_EQ(d.pair[1], 654321);
      EXPECT_EQ(d.length, 2);
      EXPECT_EQ(d.lower_bound_factor, 1);
    } else {  // all pairs are at most 2 apart (up to rounding) and one is exactly 2
      EXPECT_LE(d.length, 2 + 1e-12);
      EXPECT_GE(d.length / d.lower_bound_factor, 2);
      EXPECT_GT(d.lower_bound_factor, 0.99);
    }
  }
}

}  // namespace
}  // namespace spheremorph::test
