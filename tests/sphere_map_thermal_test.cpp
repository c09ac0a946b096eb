// map_to_sphere with the thermal initialiser on every usable shared mesh, plus the stage's own
// properties (default options): determinism with threads, frames, star-shaped meshes, names.
#include <omp.h>

#include <cstring>

#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapThermal, CertifiesEveryUsableSharedMesh) {
  SphereMapOptions o;
  o.init = SphereInit::Thermal;
  o.objective = SphereObjective::Paper;  // the initialiser's matrix, with the paper's optimisation
  test::expect_maps(o, {});
}

TEST(SphereMap, StarShapedMeshIsItsRadialProjectionWithNoIteration) {
  const Mesh star = test::star_sphere(3, 0.2);
  for (SphereInit init : {SphereInit::Laplace, SphereInit::Tutte, SphereInit::Progressive}) {
    SCOPED_TRACE(sphere_init_name(init));
    SphereMapOptions o;
    o.init = init;
    o.objective = SphereObjective::Paper;  // its optimum; the equiareal objective evens the areas
    const SphereMap map = map_to_sphere(star, o);
    EXPECT_EQ(map.stats.init_iterations, 0);
    EXPECT_EQ(map.stats.iterations, 0);
    const Mesh centred = centred_mesh(star);
    for (Eigen::Index v = 0; v < star.V.rows(); ++v) {
      // The radial projection, to rounding (each initialiser normalises in its own way).
      ASSERT_LE((map.S.row(v) - centred.V.row(v) / centred.V.row(v).norm()).norm(), 4e-16) << v;
    }
    EXPECT_TRUE(map.certificate.certified);
  }
}

TEST(SphereMap, SameBytesWithOneOrTwoThreads) {
  const Mesh mesh = test::usable_mesh("cat.obj");
  omp_set_num_threads(1);
  const SphereMap one = map_to_sphere(mesh);
  omp_set_num_threads(2);
  const SphereMap two = map_to_sphere(mesh);
  ASSERT_EQ(one.S.rows(), two.S.rows());
  EXPECT_EQ(0, std::memcmp(one.S.data(), two.S.data(), sizeof(double) * one.S.size()));
}

TEST(SphereMap, FrameTakesTheMeshBackToItsInputPlace) {
  const Mesh mesh = test::usable_mesh("spot_small.obj");
  const SphereMap map = map_to_sphere(mesh);
  const Eigen::MatrixX3d back = from_frame(map.frame, to_frame(map.frame, mesh.V));
  const double diagonal = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  EXPECT_LE((back - mesh.V).cwiseAbs().maxCoeff(), 1e-15 * diagonal * 4);
}

TEST(SphereMap, UnknownNamesAreRefusedAndKnownOnesRoundTrip) {
  for (SphereInit i : {SphereInit::Auto, SphereInit::Laplace, SphereInit::Thermal,
                       SphereInit::Tutte, SphereInit::Progressive}) {
    EXPECT_EQ(parse_sphere_init(sphere_init_name(i)), i);
  }
  for (SphereObjective o :
       {SphereObjective::Paper, SphereObjective::Area, SphereObjective::Equiareal}) {
    EXPECT_EQ(parse_sphere_objective(sphere_objective_name(o)), o);
  }
  EXPECT_FALSE(parse_sphere_init("choi"));
  EXPECT_FALSE(parse_sphere_objective("Paper"));
}

}  // namespace
}  // namespace spheremorph
