// Tests of our coarse-to-fine initial map, progressive: fold-free on every usable shared mesh
// straight out of the initialiser, close to the radial directions, deterministic.
#include <gtest/gtest.h>

#include <cstring>

#include "helpers.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

using test::usable_mesh;

TEST(ProgressiveInit, EveryUsableSharedMeshIsCertifiedBeforeAnyOptimisation) {
  for (const auto& name : test::usable_mesh_names()) {
    SCOPED_TRACE(name);
    const Mesh m = centred_mesh(usable_mesh(name));
    const InitResult r = progressive_init(m);
    const SphereCertificate c = certify_sphere_map(m.F, r.S);
    EXPECT_TRUE(c.certified) << c.failure;
    // Close to the optimum already: the mean cosine to the own direction (1 = radial).
    // Measured: 0.86 (spot_quads) to 1.0 (max_planck); laplace reaches 0.99+ where it succeeds.
    EXPECT_GT(paper_objective(m, r.S), 0.85) << r.detail;
  }
}

TEST(ProgressiveInit, StarShapedMeshKeepsItsRadialProjection) {
  const Mesh star = centred_mesh(test::star_sphere(3, 0.2));
  const InitResult r = progressive_init(star);
  EXPECT_NE(r.detail.find("radial"), std::string::npos) << r.detail;
  for (Eigen::Index v = 0; v < star.V.rows(); ++v) {
    ASSERT_EQ(r.S.row(v), star.V.row(v) / star.V.row(v).norm()) << v;
  }
}

TEST(ProgressiveInit, SimplifiesToATetrahedronAndUndoesEveryCollapse) {
  const Mesh m = centred_mesh(usable_mesh("fish.obj"));
  const InitResult r = progressive_init(m);
  EXPECT_EQ(r.iterations, m.V.rows() - 4) << r.detail;  // one collapse per vertex but four
  EXPECT_NE(r.detail.find("tetrahedron"), std::string::npos) << r.detail;
}

TEST(ProgressiveInit, IsDeterministic) {
  const Mesh m = centred_mesh(usable_mesh("hand.obj"));
  const InitResult a = progressive_init(m), b = progressive_init(m);
  EXPECT_EQ(0, std::memcmp(a.S.data(), b.S.data(), sizeof(double) * a.S.size()));
}

}  // namespace
}  // namespace spheremorph
