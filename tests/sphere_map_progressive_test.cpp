// map_to_sphere with the default initialiser (auto: progressive first, ours) on every usable
// shared mesh: progressive serves every one of them.
#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapProgressive, IsTheDefaultAndCertifiesEveryUsableSharedMesh) {
  EXPECT_EQ(SphereMapOptions{}.init, SphereInit::Auto);
  ASSERT_FALSE(SphereMapOptions{}.fallback_order.empty());
  EXPECT_EQ(SphereMapOptions{}.fallback_order.front(), SphereInit::Progressive);
  test::expect_maps(SphereMapOptions{}, {}, SphereInit::Progressive);
}

}  // namespace
}  // namespace spheremorph
