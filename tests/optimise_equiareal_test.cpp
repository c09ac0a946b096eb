// Tests of optimise_equiareal (the equiareal objective: face area shares towards surface shares,
// with a MIPS regulariser).
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "helpers.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_map.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

using test::icosphere;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void expect_certified(const Mesh& m, const Eigen::MatrixX3d& S) {
  const SphereCertificate c = certify_sphere_map(m.F, S);
  EXPECT_TRUE(c.certified) << c.failure;
}

// The icosphere on itself: the chord triangles are the mesh triangles (MIPS at its minimum 2) and
// each face's spherical share is within a few per cent of its flat share, so the optimum is close.
TEST(OptimiseEquiareal, AreaPreservingIcosphereStaysPut) {
  const Mesh m = icosphere(3);
  Eigen::MatrixX3d S = m.V;
  const EquiarealResult r = optimise_equiareal(m, S);
  const double moved = (S - m.V).rowwise().norm().maxCoeff();
  std::printf("icosphere: mean |log2| %.4g -> %.4g, energy %.4g -> %.4g, %d sweeps, moved %.3g\n",
              r.objective_initial, r.objective_final, r.energy_initial, r.energy_final,
              r.iterations, moved);
  expect_certified(m, S);
  EXPECT_LE(r.objective_final, r.objective_initial);
  EXPECT_LT(r.objective_initial, 0.02);
  EXPECT_LT(moved, 0.01);  // the mean edge is 0.17 long
}

// Measured (300 iterations): spot_small 0.078 / 0.75 / 26.3°, bunny_small 0.047 / 0.76 / 18.8°; the
// paper objective's maps of the same starts 2.74 / 3e-5 / 24.6° and 2.31 / 1e-10 / 15.7°.
struct Case {
  const char* name;
  double log2_mean_max;  // area_log2_mean_abs of the equiareal map at most
  double ratio_min_min;  // area_ratio_min at least
  double angle_max;      // angle_error_mean_deg at most
};

// From the progressive map (map_to_sphere's default start), against the paper objective's map of
// the same start.
TEST(OptimiseEquiareal, SharedMeshesBeatThePaperObjective) {
  for (const Case& c :
       {Case{"spot_small.obj", 0.1, 0.5, 28}, Case{"bunny_small.obj", 0.07, 0.45, 21}}) {
    SCOPED_TRACE(c.name);
    const Mesh m = centred_mesh(test::usable_mesh(c.name));
    const Eigen::MatrixX3d start = progressive_init(m).S;
    Eigen::MatrixX3d paper = start, equiareal = start;
    OptimiseOptions po;
    po.shrink = 1;  // as map_to_sphere does for a progressive start
    optimise_paper(m, paper, po);
    auto t0 = std::chrono::steady_clock::now();
    const EquiarealResult r = optimise_equiareal(m, equiareal);
    const double seconds = seconds_since(t0);
    expect_certified(m, equiareal);
    const DistortionStats dp = map_distortion(m, paper), de = map_distortion(m, equiareal);
    std::printf(
        "%s: paper mean |log2| %.4f min ratio %.3g angle %.2f; equiareal %.4f min %.3g angle "
        "%.2f (%d sweeps, %d stages, lambda %.2g, %.2f s)\n",
        c.name, dp.area_log2_mean_abs, dp.area_ratio_min, dp.angle_error_mean_deg,
        de.area_log2_mean_abs, de.area_ratio_min, de.angle_error_mean_deg, r.iterations, r.stages,
        r.lambda_final, seconds);
    EXPECT_LT(de.area_log2_mean_abs, c.log2_mean_max);
    EXPECT_LT(de.area_log2_mean_abs, 0.05 * dp.area_log2_mean_abs);
    EXPECT_LT(de.angle_error_mean_deg, c.angle_max);
    EXPECT_GT(de.area_ratio_min, c.ratio_min_min);
    EXPECT_GT(de.area_ratio_min, dp.area_ratio_min);
    EXPECT_LT(r.objective_final, r.objective_initial);
    EXPECT_LT(r.energy_final, r.energy_initial);
  }
}

// A warm start (a finer level of the coarse-to-fine hierarchy) runs only the last stage of λ:
// from an optimised map a short warm run keeps the areas it reached, where a cold run of the same
// length starts again at λ = 0.3 and loosens them.
TEST(OptimiseEquiareal, AWarmStartKeepsTheAreasACoarseStartLoosens) {
  const Mesh m = centred_mesh(test::usable_mesh("spot_small.obj"));
  Eigen::MatrixX3d optimised = progressive_init(m).S;
  optimise_equiareal(m, optimised);
  OptimiseOptions o;
  o.max_iterations = 10;
  Eigen::MatrixX3d cold = optimised, warm = optimised;
  const EquiarealResult rc = optimise_equiareal(m, cold, o);
  o.warm_start = true;
  const EquiarealResult rw = optimise_equiareal(m, warm, o);
  expect_certified(m, warm);
  std::printf("from mean |log2| %.4f: cold %.4f (lambda %.2g), warm %.4f (lambda %.2g)\n",
              rw.objective_initial, rc.objective_final, rc.lambda_final, rw.objective_final,
              rw.lambda_final);
  EXPECT_EQ(rw.lambda_final, 0.04);  // the last stage's
  EXPECT_LE(rw.objective_final, rw.objective_initial);
  EXPECT_GT(rc.objective_final, rc.objective_initial);
}

TEST(OptimiseEquiareal, SameBitsForOneAndTwoThreads) {
  // 163842 vertices: colour classes of more than kParallelEquiarealClass, which run in parallel.
  const Mesh m = icosphere(7);
  const detail::Colouring colouring =
      detail::colour_vertices(detail::vertex_rings(m.F, m.V.rows()));
  std::int64_t largest = 0;
  for (std::size_t c = 0; c + 1 < colouring.class_offset.size(); ++c)
    largest = std::max(largest, colouring.class_offset[c + 1] - colouring.class_offset[c]);
  ASSERT_GE(largest, detail::kParallelEquiarealClass);
  Eigen::MatrixX3d start = m.V;
  for (Eigen::Index v = 0; v < start.rows(); ++v)
    start.row(v) = (m.V.row(v) + Eigen::RowVector3d(0.3, -0.1, 0.5)).normalized();
  OptimiseOptions o;
  o.max_iterations = 2;
  const auto run = [&](int threads, Eigen::MatrixX3d& S) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    const EquiarealResult r = optimise_equiareal(m, S, o);
    omp_set_num_threads(saved);
    return r;
  };
  Eigen::MatrixX3d one = start, two = start;
  const EquiarealResult r1 = run(1, one), r2 = run(2, two);
  EXPECT_TRUE(one == two);
  EXPECT_EQ(r1.moved_vertices, r2.moved_vertices);
  EXPECT_EQ(r1.energy_final, r2.energy_final);
  EXPECT_GT(r1.moved_vertices, 0);
  expect_certified(m, one);
}

TEST(OptimiseEquiareal, RejectsBadInput) {
  const Mesh m = icosphere(1);
  const auto code = [&](Eigen::MatrixX3d S, const OptimiseOptions& o) {
    return test::thrown_error([&] { optimise_equiareal(m, S, o); }).code();
  };
  EXPECT_EQ(code(m.V.topRows(10), {}), ErrorCode::InvalidArgument);
  Eigen::MatrixX3d S = m.V;
  S(3, 1) = std::nan("");
  EXPECT_EQ(code(S, {}), ErrorCode::InvalidArgument);
  OptimiseOptions o;
  o.tolerance = -1;
  EXPECT_EQ(code(m.V, o), ErrorCode::InvalidArgument);
  Mesh bad = m;
  bad.F(0, 0) = static_cast<int>(m.V.rows());
  EXPECT_EQ(test::thrown_error([&] {
              Eigen::MatrixX3d T = m.V;
              optimise_equiareal(bad, T);
            }).code(),
            ErrorCode::InvalidArgument);
}

/// Ten vertices spread over the map S (farthest-point sampling, away from the poles), each with a
/// target 30 degrees east of it (along the great circle towards z × S(v)): a swirl, not a rotation.
std::vector<SphereTarget> thirty_degree_targets(const Eigen::MatrixX3d& S, bool hard) {
  std::vector<SphereTarget> targets;
  const double angle = 30 * std::numbers::pi / 180;
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(S.rows(), 4);
  int v = 0;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d p = S.row(v).transpose();
    const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(p).normalized();
    SphereTarget x;
    x.vertex = v;
    x.position = (std::cos(angle) * p + std::sin(angle) * east).normalized();
    x.hard = hard;
    x.weight = 100;
    targets.push_back(x);
    for (Eigen::Index u = 0; u < S.rows(); ++u)
      nearest(u) = std::min(nearest(u), (S.row(u) - S.row(v)).norm());
    Eigen::Index next = 0;
    for (Eigen::Index u = 0; u < S.rows(); ++u)
      if (std::abs(S(u, 2)) < 0.8 && nearest(u) > nearest(next)) next = u;
    v = static_cast<int>(next);
  }
  return targets;
}

// Issue 10, item 2: ten vertices of an equiareal map moved by 30 degrees each, soft and hard. They
// arrive (hard: exactly), the map stays certified and its distortion stays low.
TEST(OptimiseEquiareal, TargetsMoveVerticesThirtyDegreesWithoutFolding) {
  const Mesh m = centred_mesh(test::usable_mesh("spot_small.obj"));
  Eigen::MatrixX3d base = progressive_init(m).S;
  optimise_equiareal(m, base);
  const DistortionStats before = map_distortion(m, base);
  for (const bool hard : {false, true}) {
    SCOPED_TRACE(hard ? "hard" : "soft");
    Eigen::MatrixX3d S = base;
    OptimiseOptions o;
    o.targets = thirty_degree_targets(base, hard);
    const EquiarealResult r = optimise_equiareal(m, S, o);
    for (double a : r.target_angle) std::printf(" %.2f", a * 180 / std::numbers::pi);
    std::printf(" degrees left after %d iterations\n", r.iterations);
    const DistortionStats after = map_distortion(m, S);
    std::printf(
        "%s targets: remaining max %.3g deg, %d pinned; median |log2| %.3f -> %.3f, "
        "min ratio %.3g -> %.3g, angle %.1f -> %.1f\n",
        hard ? "hard" : "soft", r.target_angle_max * 180 / std::numbers::pi, r.targets_pinned,
        before.area_log2_median_abs, after.area_log2_median_abs, before.area_ratio_min,
        after.area_ratio_min, before.angle_error_mean_deg, after.angle_error_mean_deg);
    expect_certified(m, S);
    ASSERT_EQ(r.target_angle.size(), 10u);
    if (hard) {
      EXPECT_EQ(r.targets_pinned, 10);
      for (const SphereTarget& x : o.targets)
        EXPECT_TRUE(S.row(x.vertex) == x.position.transpose());
    } else {
      EXPECT_EQ(r.targets_pinned, 0);
      EXPECT_LT(r.target_angle_max * 180 / std::numbers::pi, 1.0);  // of 30
    }
    EXPECT_LT(after.area_log2_median_abs, 0.2);
    EXPECT_GT(after.area_ratio_min, 0.05);
  }
}

// A pin set that cannot be met without folding: vertex a pinned onto its neighbour b, which is
// pinned where it is. The map stays certified; b is held, a remains away and the result says how
// far.
TEST(OptimiseEquiareal, TargetsThatWouldFoldAreMissedAndReported) {
  const Mesh m = icosphere(3);
  Eigen::MatrixX3d S = m.V;
  const int a = m.F(0, 0), b = m.F(0, 1);
  OptimiseOptions o;
  o.max_iterations = 100;
  SphereTarget ta, tb;
  ta.vertex = a;
  ta.position = m.V.row(b).transpose();
  ta.hard = true;
  tb.vertex = b;
  tb.position = m.V.row(b).transpose();
  tb.hard = true;
  o.targets = {ta, tb};
  const EquiarealResult r = optimise_equiareal(m, S, o);
  expect_certified(m, S);
  EXPECT_EQ(r.targets_pinned, 1);
  ASSERT_EQ(r.target_angle.size(), 2u);
  EXPECT_GT(r.target_angle[0], 0);
  EXPECT_EQ(r.target_angle[1], 0);
  EXPECT_EQ(r.target_angle_max, r.target_angle[0]);
  EXPECT_TRUE(S.row(b) == m.V.row(b));
}

TEST(OptimiseEquiareal, RejectsBadTargets) {
  const Mesh m = icosphere(1);
  const auto code = [&](SphereTarget x, bool twice = false) {
    OptimiseOptions o;
    o.targets = {x};
    if (twice) o.targets.push_back(x);
    Eigen::MatrixX3d S = m.V;
    return test::thrown_error([&] { optimise_equiareal(m, S, o); }).code();
  };
  SphereTarget x;
  x.vertex = static_cast<int>(m.V.rows());
  EXPECT_EQ(code(x), ErrorCode::InvalidArgument);
  x.vertex = 0;
  EXPECT_EQ(code(x, true), ErrorCode::InvalidArgument);
  x.position = Eigen::Vector3d(1, 1, 0);
  EXPECT_EQ(code(x), ErrorCode::InvalidArgument);
  x.position = Eigen::Vector3d::UnitX();
  x.weight = 0;
  EXPECT_EQ(code(x), ErrorCode::InvalidArgument);
  x.weight = std::nan("");
  EXPECT_EQ(code(x), ErrorCode::InvalidArgument);
  OptimiseOptions o;
  o.targets = {SphereTarget{}};
  Eigen::MatrixX3d S = m.V;
  EXPECT_EQ(test::thrown_error([&] { optimise_area(m, S, o); }).code(), ErrorCode::InvalidArgument);
}

// map_to_sphere turns its start onto three or more targets before it optimises: a bad target
// among them is still refused by name, never read out of range (icosphere(2) is too small for
// coarse-to-fine levels, so the whole mesh takes them; spot_small has levels, which filter them).
TEST(OptimiseEquiareal, MapToSphereRefusesABadTargetAmongSeveral) {
  for (const Mesh& m : {icosphere(2), test::usable_mesh("spot_small.obj")}) {
    SphereMapOptions o;
    o.objective = SphereObjective::Equiareal;
    o.init = SphereInit::Progressive;
    for (int k = 0; k < 3; ++k) {
      SphereTarget t;
      t.vertex = 10 * k;
      t.position = Eigen::Vector3d(k == 0, k == 1, k == 2);
      o.optimise.targets.push_back(t);
    }
    for (const int bad : {static_cast<int>(m.V.rows()), -1}) {
      o.optimise.targets[1].vertex = bad;
      EXPECT_EQ(test::thrown_error([&] { map_to_sphere(m, o); }).code(), ErrorCode::InvalidArgument)
          << m.V.rows() << " vertices, target vertex " << bad;
    }
  }
}

// map_to_sphere passes targets to the equiareal objective and refuses them with the others, which
// would drop them silently.
TEST(OptimiseEquiareal, MapToSphereTakesTargetsOnlyWithTheEquiarealObjective) {
  const Mesh m = test::usable_mesh("spot_small.obj");
  SphereMapOptions o;
  o.objective = SphereObjective::Equiareal;
  o.optimise.max_iterations = 100;
  const SphereMap free = map_to_sphere(m, o);
  EXPECT_GT(free.stats.global_steps, 0);
  EXPECT_TRUE(free.stats.target_angle.empty());
  SphereTarget x;
  x.vertex = 7;
  const Eigen::Vector3d p = free.S.row(7).transpose();
  const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(p).normalized();
  x.position = (std::cos(0.3) * p + std::sin(0.3) * east).normalized();
  x.hard = true;
  o.optimise.targets = {x};
  const SphereMap map = map_to_sphere(m, o);
  EXPECT_TRUE(map.certificate.certified);
  EXPECT_EQ(map.stats.targets_pinned, 1);
  ASSERT_EQ(map.stats.target_angle.size(), 1u);
  EXPECT_EQ(map.stats.target_angle[0], 0);
  // Pinned exactly, and the final turn towards the radial directions is skipped with targets.
  EXPECT_TRUE(map.S.row(7) == x.position.transpose());
  for (const SphereObjective other : {SphereObjective::Paper, SphereObjective::Area}) {
    o.objective = other;
    EXPECT_EQ(test::thrown_error([&] { map_to_sphere(m, o); }).code(), ErrorCode::InvalidArgument);
  }
}

// From the progressive start, map_to_sphere optimises the coarser levels of its hierarchy first
// (250 vertices or more, each twice the last) and then the whole mesh with a third of the
// iterations. On wingnut (3,047 vertices: levels 380, 761, 1523) that ends far less distorted
// than the whole mesh alone from the same start with all the iterations (measured: median |log2|
// 0.047 against 0.32).
TEST(OptimiseEquiareal, CoarseToFineFromTheProgressiveStartBeatsTheWholeMeshAlone) {
  const Mesh mesh = test::usable_mesh("wingnut.obj");
  SphereMapOptions o;
  o.init = SphereInit::Progressive;
  o.objective = SphereObjective::Equiareal;
  const SphereMap map = map_to_sphere(mesh, o);
  EXPECT_TRUE(map.certificate.certified);
  EXPECT_EQ(map.stats.equiareal_levels, 3);
  EXPECT_LE(map.stats.iterations, 100);

  const Mesh m = centred_mesh(mesh);
  Eigen::MatrixX3d alone = progressive_init(m).S;
  optimise_equiareal(m, alone);
  const DistortionStats d = map.distortion, a = map_distortion(m, alone);
  std::printf(
      "wingnut: coarse to fine median |log2| %.3f, angle %.1f; whole mesh alone %.3f, %.1f\n",
      d.area_log2_median_abs, d.angle_error_mean_deg, a.area_log2_median_abs,
      a.angle_error_mean_deg);
  EXPECT_LT(d.area_log2_median_abs, 0.1);
  EXPECT_LT(d.area_log2_median_abs, 0.5 * a.area_log2_median_abs);
  EXPECT_EQ(d.faces_under_1pct, 0);
}

}  // namespace
}  // namespace spheremorph
