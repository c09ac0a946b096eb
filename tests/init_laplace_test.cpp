// Tests of laplace_init (paper §3.1): radial projection, then area-weighted centroid smoothing.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

using test::bent_ellipsoid;
using test::icosphere;
using test::noise;

// The unit icosphere with its northern cap pushed sideways (x += shift exp(-(x² + y²) / width²)
// for z > 0): a local overhang that the radial projection folds.
Mesh sheared_bump(int levels, double shift, double width) {
  Mesh m = icosphere(levels);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    if (m.V(v, 2) > 0) m.V(v, 0) += shift * std::exp(-(x * x + y * y) / (width * width));
  }
  return centred_mesh(m);
}

std::int64_t count_folded(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F) {
  std::int64_t n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Point3 a{S(F(f, 0), 0), S(F(f, 0), 1), S(F(f, 0), 2)};
    const Point3 b{S(F(f, 1), 0), S(F(f, 1), 1), S(F(f, 1), 2)};
    const Point3 c{S(F(f, 2), 0), S(F(f, 2), 1), S(F(f, 2), 2)};
    n += orient_sphere_exact(a, b, c) <= 0 ? 1 : 0;
  }
  return n;
}

std::int64_t radial_folds(const Mesh& m) { return count_folded(m.V.rowwise().normalized(), m.F); }

double max_unit_error(const Eigen::MatrixX3d& S) {
  return (S.rowwise().norm().array() - 1).abs().maxCoeff();
}

// What every successful laplace_init must give: one unit vector per vertex, no folded face.
void expect_valid(const Mesh& m, const InitResult& r) {
  ASSERT_EQ(r.S.rows(), m.V.rows());
  EXPECT_TRUE(r.S.allFinite());
  EXPECT_LE(max_unit_error(r.S), 1e-15);
  EXPECT_EQ(count_folded(r.S, m.F), 0);
}

// The Error that laplace_init throws; a test failure when it succeeds.
Error init_error(const Mesh& m, const LaplaceInitOptions& options = {}) {
  try {
    const InitResult r = laplace_init(m, options);
    ADD_FAILURE() << "laplace_init succeeded: " << r.detail;
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorCode::Internal, "no error");
}

TEST(LaplaceInit, StarShapedPerturbedIcosphereIsItsRadialProjection) {
  Mesh m = icosphere(4);
  // Radial noise only: det[ra a, rb b, rc c] = ra rb rc det[a, b, c] > 0, so the mesh is star
  // shaped about the centre and its radial projection has no fold.
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    m.V.row(v) *= 1 + 0.2 * noise(static_cast<std::uint64_t>(v));
  m.V /= m.V.rowwise().norm().maxCoeff();
  const InitResult r = laplace_init(m);
  expect_valid(m, r);
  EXPECT_EQ(r.iterations, 0);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const Eigen::RowVector3d p = m.V.row(v);
    const Eigen::RowVector3d s = p.normalized();
    ASSERT_EQ(r.S.row(v), s) << "vertex " << v;
  }
  EXPECT_NE(r.detail.find("no folded"), std::string::npos) << r.detail;
}

TEST(LaplaceInit, MildlyBentEllipsoidUnfolds) {
  const Mesh m = bent_ellipsoid(3, 2.0, 0.5, 1.2);
  const std::int64_t before = radial_folds(m);
  ASSERT_GT(before, 0) << "the test mesh should not be star shaped";
  const InitResult r = laplace_init(m);
  std::printf("bent ellipsoid: %lld folded in the radial projection, %d iterations\n",
              static_cast<long long>(before), r.iterations);
  expect_valid(m, r);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.detail, "radial projection had " + std::to_string(before) + " folded faces; " +
                          std::to_string(r.iterations) + " smoothing iterations");
}

// A long thin ellipsoid bent through ±143°: the smoothing gathers the vertices before it
// unfolds the limb (measured: collapse at iteration ~340 with ~630 of 1280 faces folded).
TEST(LaplaceInit, LongBentTubeCollapses) {
  const Mesh m = bent_ellipsoid(3, 3.0, 0.4, 1.2);
  ASSERT_GT(radial_folds(m), 0);
  const Error e = init_error(m);
  EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
  const std::string msg = e.message();
  EXPECT_NE(msg.find("collapse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at smoothing iteration"), std::string::npos) << msg;
  EXPECT_NE(msg.find("folded faces left"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in all)"), std::string::npos) << msg;  // format_ids' list
}

// A thinner, longer tube at a finer level: the folded count has its minimum within the first
// few dozen iterations and then rises (measured: 2280 folded at the start, fewest 2188 at
// iteration 18). With a cap of 400 the no-progress window is 100 iterations.
TEST(LaplaceInit, NoProgressIsAFailure) {
  const Mesh m = bent_ellipsoid(4, 4.0, 0.25, 1.5);
  LaplaceInitOptions o;
  o.max_iterations = 400;
  const Error e = init_error(m, o);
  EXPECT_EQ(e.code(), ErrorCode::MapFailed);
  EXPECT_NE(e.message().find("no progress (the folded count has not gone below "),
            std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("for 100 iterations) at smoothing iteration"), std::string::npos)
      << e.what();
  std::printf("%s\n", e.what());
}

TEST(LaplaceInit, IterationCapIsAFailureNamingTheFoldsLeft) {
  const Mesh m = bent_ellipsoid(3, 2.0, 0.5, 1.2);
  LaplaceInitOptions o;
  o.max_iterations = 3;
  const Error e = init_error(m, o);
  EXPECT_EQ(e.code(), ErrorCode::MapFailed);
  EXPECT_NE(e.message().find("iteration cap 3 reached at smoothing iteration 3;"),
            std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("folded faces left ("), std::string::npos) << e.what();
  o.max_iterations = 0;  // no smoothing allowed: only a fold-free radial projection passes
  EXPECT_EQ(init_error(m, o).code(), ErrorCode::MapFailed);
  o.max_iterations = -1;
  EXPECT_EQ(init_error(m, o).code(), ErrorCode::InvalidArgument);
}

TEST(LaplaceInit, ProgressAtMostEveryPercent) {
  const Mesh m = bent_ellipsoid(3, 2.0, 0.5, 1.2);
  LaplaceInitOptions o;
  o.max_iterations = 1000;
  std::vector<double> fractions;
  o.progress = [&](const std::string& stage, double f, const std::string& note) {
    EXPECT_EQ(stage, "init");
    fractions.push_back(f);
    EXPECT_EQ(note.rfind("laplace: ", 0), 0u) << note;
  };
  const InitResult r = laplace_init(m, o);
  ASSERT_GE(fractions.size(), 2u);
  // Every 10 iterations (1% of 1000) while smoothing, and once at the end.
  EXPECT_EQ(fractions.size(), static_cast<std::size_t>((r.iterations - 1) / 10 + 2));
  EXPECT_EQ(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
}

TEST(LaplaceInit, VertexAtTheCentreTakesADirection) {
  // Octahedron with vertex 0 moved from +x to the centre: its neighbours' directions (±y, ±z)
  // cancel, so it takes its outward vertex normal, +x, and the map is the octahedron's.
  Mesh m = to_mesh(test::octahedron());
  m.V.row(0).setZero();
  InitResult r = laplace_init(m);
  expect_valid(m, r);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.S.row(0), Eigen::RowVector3d(1, 0, 0));

  // Now one neighbour moves off the axis: the neighbours' mean direction decides.
  m.V.row(2) << 0.3, 1, 0;
  r = laplace_init(m);
  expect_valid(m, r);
  Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
  for (int n : {2, 3, 4, 5}) mean += m.V.row(n).normalized();
  EXPECT_LT((r.S.row(0) - mean.normalized()).norm(), 1e-15) << r.S.row(0);
}

TEST(LaplaceInit, RejectsBadInput) {
  Mesh m = to_mesh(test::octahedron());
  m.V(1, 2) = std::nan("");
  EXPECT_EQ(init_error(m).code(), ErrorCode::InvalidArgument);
  m = to_mesh(test::octahedron());
  m.F(0, 0) = 6;
  EXPECT_EQ(init_error(m).code(), ErrorCode::InvalidArgument);
}

TEST(LaplaceInit, SameBitsForAnyThreadCount) {
  // 327680 faces: enough for the parallel passes.
  const Mesh m = sheared_bump(7, 0.5, 0.2);
  ASSERT_GT(radial_folds(m), 0);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const InitResult one = laplace_init(m);
  omp_set_num_threads(2);
  const InitResult two = laplace_init(m);
  omp_set_num_threads(threads);
  expect_valid(m, one);
  std::printf("sheared bump: %lld faces, %d iterations\n", static_cast<long long>(m.F.rows()),
              one.iterations);
  EXPECT_GT(one.iterations, 0);
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_TRUE(one.S == two.S);
}

// Every usable shared mesh, as loaded and centred: success (no folds, unit vectors) or the
// failure measured for it. Prints iterations and seconds per mesh.
TEST(LaplaceInit, SharedMeshes) {
  struct Case {
    const char* name;
    const char* expect;  // "ok", or a phrase of the MapFailed message
    int max_iterations = 20000;
  };
  const Case cases[] = {
      {"fish.obj", "ok"},
      {"spot_small.obj", "ok"},
      {"bunny_small.obj", "ok"},
      {"goathead.obj", "ok"},
      {"spot.obj", "ok"},
      {"spot_quads.obj", "ok"},
      // Its thin wings collapse: the folded count doubles, then |mean S| passes 0.999 (~2490).
      {"wingnut.obj", "collapse"},
      {"bunny.obj", "ok"},
      {"penguin.obj", "ok"},
      {"max_planck.obj", "ok"},
      {"human_man.obj", "ok"},
      {"human_woman.obj", "ok"},
      {"cat.obj", "ok"},
      {"hand.obj", "ok"},
      {"plane.obj", "ok"},
      {"fandisk.obj", "ok"},
      {"armadillo.obj", "ok"},
      // With the default cap (20000) the horse still has 3386 of 96966 faces folded at the end
      // (about 27 s on one core); the count falls slowly all along (11824 left at 1000). A
      // smaller cap keeps this test short; it must still end with folds.
      {"horse.ply", "iteration cap 1000 reached", 1000},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Mesh m = centred_mesh(test::usable_mesh(c.name));
    const std::int64_t before = radial_folds(m);
    LaplaceInitOptions o;
    o.max_iterations = c.max_iterations;
    const auto start = std::chrono::steady_clock::now();
    std::string outcome;
    InitResult r;
    try {
      r = laplace_init(m, o);
      outcome = "ok";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
      outcome = e.message();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%-16s V %6lld F %6lld radial folds %6lld  %8.3f s  %s\n", c.name,
                static_cast<long long>(m.V.rows()), static_cast<long long>(m.F.rows()),
                static_cast<long long>(before), seconds,
                outcome == "ok" ? ("ok, " + std::to_string(r.iterations) + " iterations").c_str()
                                : outcome.substr(0, 160).c_str());
    std::fflush(stdout);
    if (std::string(c.expect) == "ok") {
      EXPECT_EQ(outcome, "ok");
      if (outcome == "ok") expect_valid(m, r);
    } else {
      EXPECT_NE(outcome.find(c.expect), std::string::npos) << outcome;
      EXPECT_NE(outcome.find("folded faces left"), std::string::npos) << outcome;
    }
  }
}

}  // namespace
}  // namespace spheremorph
