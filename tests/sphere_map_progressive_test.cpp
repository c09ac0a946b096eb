// map_to_sphere with the defaults (auto: progressive first, ours; the equiareal objective) on
// every usable shared mesh: progressive serves every one of them, and every map is close to
// area-preserving (issue 10's target, also in bench_equiareal's table).
#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapProgressive, IsTheDefaultAndCertifiesEveryUsableSharedMesh) {
  EXPECT_EQ(SphereMapOptions{}.init, SphereInit::Auto);
  ASSERT_FALSE(SphereMapOptions{}.fallback_order.empty());
  EXPECT_EQ(SphereMapOptions{}.fallback_order.front(), SphereInit::Progressive);
  EXPECT_EQ(SphereMapOptions{}.objective, SphereObjective::Equiareal);
  test::expect_maps(SphereMapOptions{}, {}, SphereInit::Progressive);
}

}  // namespace
}  // namespace spheremorph
