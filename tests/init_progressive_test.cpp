// Tests of our coarse-to-fine initial map, progressive: fold-free on every usable shared mesh
// straight out of the initialiser, close to the radial directions, deterministic.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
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

// Coarse to fine: the hook sees each level once, in order, as a closed genus-0 mesh whose map is
// fold-free; a map it changes is taken back; a map it folds fails the init.
TEST(ProgressiveInit, LevelHookSeesEachLevelAndItsMapIsTakenBack) {
  const Mesh m = centred_mesh(usable_mesh("spot_small.obj"));
  ProgressiveInitOptions o;
  o.levels = {10, 100, 400};
  o.towards_directions = false;
  std::vector<Eigen::Index> seen;
  o.at_level = [&](const Mesh& partial, const std::vector<int>& ids, Eigen::MatrixX3d& S) {
    seen.push_back(partial.V.rows());
    EXPECT_EQ(partial.V.rows() - 3 * partial.F.rows() / 2 + partial.F.rows(), 2);  // V - E + F
    EXPECT_EQ(S.rows(), partial.V.rows());
    EXPECT_EQ(count_folded_faces(partial.F, S), 0);
    // Each vertex's id in the whole mesh, in increasing order.
    ASSERT_EQ(static_cast<Eigen::Index>(ids.size()), partial.V.rows());
    EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    for (std::size_t k = 0; k < ids.size(); ++k)
      EXPECT_EQ(partial.V.row(static_cast<Eigen::Index>(k)), m.V.row(ids[k]));
    // A rotation of the whole level keeps it fold-free; the refinement carries it on.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    S = (S * R.transpose()).eval();
  };
  const InitResult turned = progressive_init(m, o);
  EXPECT_EQ(seen, (std::vector<Eigen::Index>{10, 100, 400}));
  EXPECT_TRUE(certify_sphere_map(m.F, turned.S).certified);
  o.at_level = nullptr;
  const InitResult plain = progressive_init(m, o);
  EXPECT_FALSE(turned.S == plain.S);

  o.levels = {100};
  o.at_level = [](const Mesh&, const std::vector<int>&, Eigen::MatrixX3d& S) {
    S.col(0) *= -1;
  };  // a mirror folds all
  EXPECT_EQ(test::thrown_error([&] { progressive_init(m, o); }).code(), ErrorCode::MapFailed);
}

}  // namespace
}  // namespace spheremorph
