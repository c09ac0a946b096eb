// map_to_sphere with the default initialiser (progressive, ours) on every usable shared mesh.
#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapProgressive, IsTheDefaultAndCertifiesEveryUsableSharedMesh) {
  EXPECT_EQ(SphereMapOptions{}.init, SphereInit::Progressive);
  test::expect_maps(SphereMapOptions{}, {});
}

}  // namespace
}  // namespace spheremorph
