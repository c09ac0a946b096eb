// Tests of optimise_area (the area/angle variant of the sphere-map optimisation, eqs. 2-3).
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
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
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

using test::bent_ellipsoid;
using test::icosphere;
using test::noise;

// The faces that are not positively oriented, decided in exact arithmetic only.
std::vector<Eigen::Index> folded_faces(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F) {
  std::vector<Eigen::Index> ids;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Point3 a{S(F(f, 0), 0), S(F(f, 0), 1), S(F(f, 0), 2)};
    const Point3 b{S(F(f, 1), 0), S(F(f, 1), 1), S(F(f, 1), 2)};
    const Point3 c{S(F(f, 2), 0), S(F(f, 2), 1), S(F(f, 2), 2)};
    if (orient_sphere_exact(a, b, c) <= 0) ids.push_back(f);
  }
  return ids;
}
std::int64_t count_folded(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F) {
  return static_cast<std::int64_t>(folded_faces(S, F).size());
}

// max_f |A_f - 4π/#F| / (4π/#F), spherical areas by l'Huilier's theorem (not the formula the
// optimiser uses).
double area_error_max(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F) {
  const double target = 4 * M_PI / static_cast<double>(F.rows());
  double worst = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d A = S.row(F(f, 0)), B = S.row(F(f, 1)), C = S.row(F(f, 2));
    auto arc = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return std::atan2(p.cross(q).norm(), p.dot(q));
    };
    const double a = arc(B, C), b = arc(C, A), c = arc(A, B), s = (a + b + c) / 2;
    const double t =
        std::tan(s / 2) * std::tan((s - a) / 2) * std::tan((s - b) / 2) * std::tan((s - c) / 2);
    const double E = 4 * std::atan(std::sqrt(std::max(t, 0.0)));
    worst = std::max(worst, std::abs(E - target) / target);
  }
  return worst;
}

double mean_edge_cos(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F) {
  std::map<std::pair<int, int>, double> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges[std::minmax(a, b)] = S.row(a).dot(S.row(b));
    }
  double sum = 0;
  for (const auto& [e, c] : edges) sum += c;
  return sum / static_cast<double>(edges.size());
}

// A fold-free but very uneven map of the icosphere: S = normalise(v + c). The sphere v + c
// (|c| < 1) contains the centre, so central projection maps it bijectively and keeps every face
// positively oriented, while it crowds the faces near -c and stretches those near +c.
Eigen::MatrixX3d shifted_map(const Mesh& m, const Eigen::RowVector3d& c) {
  Eigen::MatrixX3d S = m.V;
  for (Eigen::Index v = 0; v < S.rows(); ++v) S.row(v) = (m.V.row(v) + c).normalized();
  return S;
}

void expect_feasible(const Mesh& m, const Eigen::MatrixX3d& S) {
  ASSERT_EQ(S.rows(), m.V.rows());
  EXPECT_TRUE(S.allFinite());
  EXPECT_LE((S.rowwise().norm().array() - 1).abs().maxCoeff(), 1e-15);
  EXPECT_EQ(count_folded(S, m.F), 0);
}

void print(const char* what, const Mesh& m, double error0, const AreaOptimiseResult& r,
           double seconds) {
  std::printf(
      "%-28s V %6lld: area error max %.4g -> %.4g, mean edge cos %.6f -> %.6f, %d sweeps%s, "
      "%lld moves, %.3f s\n",
      what, static_cast<long long>(m.V.rows()), error0, r.area_error_max, r.objective_initial,
      r.objective_final, r.iterations, r.converged ? " (converged)" : "",
      static_cast<long long>(r.moved_vertices), seconds);
  std::fflush(stdout);
}

AreaOptimiseResult run(const char* what, const Mesh& m, Eigen::MatrixX3d& S,
                       const OptimiseOptions& o = {}) {
  const double error0 = area_error_max(S, m.F);
  const auto start = std::chrono::steady_clock::now();
  const AreaOptimiseResult r = optimise_area(m, S, o);
  print(what, m, error0, r,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return r;
}

TEST(OptimiseArea, UnevenIcosphereMapEvensOut) {
  const Mesh m = icosphere(3);
  Eigen::MatrixX3d S = shifted_map(m, {0.1, 0.2, 0.6});
  ASSERT_EQ(count_folded(S, m.F), 0);
  const double error0 = area_error_max(S, m.F);
  const double cos0 = mean_edge_cos(S, m.F);
  const AreaOptimiseResult r = run("shifted icosphere", m, S);
  expect_feasible(m, S);
  EXPECT_EQ(r.constraints, m.V.rows() + 3 * m.F.rows());
  EXPECT_NEAR(r.objective_initial, cos0, 1e-12);
  EXPECT_NEAR(r.objective_final, mean_edge_cos(S, m.F), 1e-12);
  EXPECT_NEAR(r.area_error_max, area_error_max(S, m.F), 1e-9);
  EXPECT_LT(r.area_error_max, 0.1 * error0);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GE(r.moved_vertices, r.iterations);
}

TEST(OptimiseArea, RadialIcosphereStart) {
  Mesh m = icosphere(3);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    m.V.row(v) *= 1 + 0.2 * noise(static_cast<std::uint64_t>(v));
  Eigen::MatrixX3d S = m.V.rowwise().normalized();  // the radial projection: a valid start
  const double error0 = area_error_max(S, m.F);
  const AreaOptimiseResult r = run("radial icosphere", m, S);
  expect_feasible(m, S);
  EXPECT_LT(r.area_error_max, error0);
}

TEST(OptimiseArea, SameBitsForAnyThreadCount) {
  // 163842 vertices: four colour classes of more than 32768, which run in parallel.
  const Mesh m = icosphere(7);
  const Eigen::MatrixX3d start = shifted_map(m, {0.3, -0.1, 0.5});
  OptimiseOptions o;
  o.max_iterations = 4;
  const int threads = omp_get_max_threads();
  Eigen::MatrixX3d one = start, two = start;
  omp_set_num_threads(1);
  const AreaOptimiseResult r1 = optimise_area(m, one, o);
  omp_set_num_threads(2);
  const AreaOptimiseResult r2 = optimise_area(m, two, o);
  omp_set_num_threads(threads);
  EXPECT_TRUE(one == two);
  EXPECT_EQ(r1.moved_vertices, r2.moved_vertices);
  EXPECT_EQ(r1.area_error_max, r2.area_error_max);
  EXPECT_GT(r1.moved_vertices, 0);
  expect_feasible(m, one);
}

// From the paper's initial map (laplace_init succeeds on both, see init_laplace_test.cpp).
TEST(OptimiseArea, SharedMeshesFromLaplaceInit) {
  for (const char* name : {"spot_small.obj", "fish.obj"}) {
    SCOPED_TRACE(name);
    const Mesh m = centred_mesh(test::usable_mesh(name));
    InitResult init = laplace_init(m);
    Eigen::MatrixX3d S = init.S;
    ASSERT_EQ(count_folded(S, m.F), 0);
    const double error0 = area_error_max(S, m.F);
    const AreaOptimiseResult r = run(name, m, S);
    expect_feasible(m, S);
    EXPECT_LT(r.area_error_max, error0);
  }
}

// A start with folded faces (the radial projection of a non-star mesh) is accepted: a move is
// taken only when every face around the vertex is positive after it, so no face folds that was
// not folded before.
TEST(OptimiseArea, FoldedStartNeverGetsWorse) {
  const Mesh m = bent_ellipsoid(3, 2.0, 0.5, 1.2);
  Eigen::MatrixX3d S = m.V.rowwise().normalized();
  const std::vector<Eigen::Index> before = folded_faces(S, m.F);
  ASSERT_GT(before.size(), 0u);
  const AreaOptimiseResult r = optimise_area(m, S);
  const std::vector<Eigen::Index> after = folded_faces(S, m.F);
  std::printf("folded start: %zu folded faces before, %zu after, %lld moves\n", before.size(),
              after.size(), static_cast<long long>(r.moved_vertices));
  EXPECT_TRUE(std::includes(before.begin(), before.end(), after.begin(), after.end()));
  EXPECT_GT(r.moved_vertices, 0);
  EXPECT_LE((S.rowwise().norm().array() - 1).abs().maxCoeff(), 1e-15);
}

TEST(OptimiseArea, RejectsBadInput) {
  const Mesh m = icosphere(1);
  Eigen::MatrixX3d S = m.V.topRows(10);
  EXPECT_THROW(optimise_area(m, S), Error);
  S = m.V;
  S(3, 1) = std::nan("");
  try {
    optimise_area(m, S);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

}  // namespace
}  // namespace spheremorph
