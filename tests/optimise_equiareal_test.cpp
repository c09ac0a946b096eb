// Tests of optimise_equiareal (the equiareal objective: face area shares towards surface shares,
// with a MIPS regulariser).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/parallel.h"
#include "helpers.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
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

// Measured (300 sweeps): spot_small 0.080 / 0.74 / 26.5°, bunny_small 0.053 / 0.66 / 19.8°; the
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

}  // namespace
}  // namespace spheremorph
