// Tests of the paper's constrained optimisation: improves its objective, never folds, keeps the
// vertices on the sphere, stops at once at the optimum, and is deterministic with threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cstring>

#include "helpers.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

using test::usable_mesh;

TEST(OptimisePaper, ImprovesTheObjectiveAndStaysCertified) {
  for (const char* name : {"spot_small.obj", "fish.obj", "bunny.obj", "goathead.obj"}) {
    SCOPED_TRACE(name);
    const Mesh m = centred_mesh(usable_mesh(name));
    Eigen::MatrixX3d S = tutte_init(m).S;
    const double before = paper_objective(m, S);
    const OptimiseResult r = optimise_paper(m, S);
    EXPECT_EQ(r.constraints, m.V.rows() + 3 * m.F.rows());
    EXPECT_DOUBLE_EQ(r.objective_initial, before);
    EXPECT_GT(r.objective_final, r.objective_initial + 0.3);
    EXPECT_DOUBLE_EQ(r.objective_final, paper_objective(m, S));
    EXPECT_GT(r.iterations, 0);
    const SphereCertificate c = certify_sphere_map(m.F, S);
    EXPECT_TRUE(c.certified) << c.failure;
  }
}

TEST(OptimisePaper, EveryIterationKeepsEveryFacePositive) {
  const Mesh m = centred_mesh(usable_mesh("spot_small.obj"));
  Eigen::MatrixX3d S = tutte_init(m).S;
  OptimiseOptions o;
  o.max_iterations = 1;
  o.tolerance = -1;  // never stop early: one sweep at a time
  double previous = paper_objective(m, S);
  for (int sweep = 0; sweep < 40; ++sweep) {
    optimise_paper(m, S, o);
    ASSERT_EQ(count_folded_faces(m.F, S), 0) << "after sweep " << sweep;
    const double now = paper_objective(m, S);
    ASSERT_GE(now, previous) << "after sweep " << sweep;
    previous = now;
  }
  EXPECT_TRUE(certify_sphere_map(m.F, S).certified);
}

TEST(OptimisePaper, RadialProjectionOfAStarShapedMeshNeedsNoIteration) {
  const Mesh m = centred_mesh(test::star_sphere(3, 0.2));
  Eigen::MatrixX3d S = tutte_init(m).S;
  const Eigen::MatrixX3d start = S;
  const OptimiseResult r = optimise_paper(m, S);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(S, start);
  EXPECT_DOUBLE_EQ(r.objective_final, 1.0);
}

TEST(OptimisePaper, UnitAndRawTargetsGiveTheSameMap) {
  // Vertex-wise ascent: each vertex's own optimum does not depend on |M(v)| (see the source).
  const Mesh m = centred_mesh(usable_mesh("fish.obj"));
  Eigen::MatrixX3d a = tutte_init(m).S, b = a;
  OptimiseOptions unit, raw;
  raw.unit_targets = false;
  const OptimiseResult ra = optimise_paper(m, a, unit), rb = optimise_paper(m, b, raw);
  EXPECT_EQ(a, b);
  EXPECT_NE(ra.objective_final, rb.objective_final);  // only the weights of the report differ
}

TEST(OptimisePaper, UnfoldsTheFoldOfTheThermalMapOfTheHorse) {
  const Mesh m = centred_mesh(usable_mesh("horse.ply"));
  Eigen::MatrixX3d S = thermal_init(m).S;
  ASSERT_EQ(count_folded_faces(m.F, S), 1);  // face 96918, far from the date line
  OptimiseOptions o;
  o.max_iterations = 20;
  optimise_paper(m, S, o);
  EXPECT_EQ(count_folded_faces(m.F, S), 0);
  EXPECT_TRUE(certify_sphere_map(m.F, S).certified);
}

TEST(OptimisePaper, SameBytesWithOneOrTwoThreads) {
  // Big enough for the colour classes to run in parallel.
  const Mesh m = centred_mesh(subdivide_midpoint(usable_mesh("armadillo.obj"), 2));
  const Eigen::MatrixX3d start = tutte_init(m).S;
  OptimiseOptions o;
  o.max_iterations = 4;
  Eigen::MatrixX3d one = start, two = start;
  omp_set_num_threads(1);
  optimise_paper(m, one, o);
  omp_set_num_threads(2);
  optimise_paper(m, two, o);
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), sizeof(double) * one.size()));
  EXPECT_NE(one, start);
}

}  // namespace
}  // namespace spheremorph
