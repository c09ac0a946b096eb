// Tests of our initial map, tutte: the radial shortcut, the Tutte construction, certification on
// every usable shared mesh, determinism.
#include <gtest/gtest.h>

#include "helpers.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

using test::star_sphere;
using test::usable_mesh;

TEST(TutteInit, StarShapedMeshKeepsItsRadialProjectionExactly) {
  const Mesh star = centred_mesh(star_sphere(3, 0.2));
  const InitResult r = tutte_init(star);
  EXPECT_NE(r.detail.find("radial"), std::string::npos) << r.detail;
  EXPECT_EQ(r.iterations, 0);
  for (Eigen::Index v = 0; v < star.V.rows(); ++v) {
    ASSERT_EQ(r.S.row(v), star.V.row(v) / star.V.row(v).norm()) << "vertex " << v;
  }
}

TEST(TutteInit, WithoutTheRadialShortcutTheEmbeddingIsCertified) {
  const Mesh star = centred_mesh(star_sphere(3, 0.2));
  TutteInitOptions o;
  o.try_radial = false;
  const InitResult r = tutte_init(star, o);
  EXPECT_NE(r.detail.find("Tutte"), std::string::npos) << r.detail;
  const SphereCertificate c = certify_sphere_map(star.F, r.S);
  EXPECT_TRUE(c.certified) << c.failure;
}

TEST(TutteInit, CutVertexGoesToTheSouthPole) {
  const Mesh m = centred_mesh(usable_mesh("spot_small.obj"));
  const InitResult r = tutte_init(m);
  ASSERT_NE(r.detail.find("cutting vertex "), std::string::npos) << r.detail;
  const int v0 = std::stoi(r.detail.substr(r.detail.find("cutting vertex ") + 15));
  EXPECT_EQ(r.S.row(v0), Eigen::RowVector3d(0, 0, -1));
}

TEST(TutteInit, EveryUsableSharedMeshGetsAStartOnTheSphere) {
  // Fold-free in exact arithmetic; rounding folds faces in the crowded fingers and toes of the
  // SMPL bodies (687 of 13776), and nowhere else among the shared meshes.
  for (const auto& name : test::usable_mesh_names()) {
    SCOPED_TRACE(name);
    const Mesh m = centred_mesh(usable_mesh(name));
    const InitResult r = tutte_init(m);
    ASSERT_EQ(r.S.rows(), m.V.rows());
    const SphereCertificate c = certify_sphere_map(m.F, r.S);
    EXPECT_EQ(c.off_sphere_vertices, 0);
    const bool smpl = name == "human_man.obj" || name == "human_woman.obj";
    if (smpl) {
      EXPECT_EQ(c.flipped_faces, 687) << r.detail;
      EXPECT_NE(r.detail.find("687 faces folded by rounding"), std::string::npos) << r.detail;
    } else {
      EXPECT_TRUE(c.certified) << c.failure;
    }
  }
}

TEST(TutteInit, IsDeterministic) {
  const Mesh m = centred_mesh(usable_mesh("bunny.obj"));
  const InitResult a = tutte_init(m), b = tutte_init(m);
  ASSERT_EQ(a.S.rows(), b.S.rows());
  EXPECT_EQ(0, std::memcmp(a.S.data(), b.S.data(), sizeof(double) * a.S.size()));
}

}  // namespace
}  // namespace spheremorph
