// map_to_sphere with our initialiser (tutte) on every usable shared mesh.
#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapTutte, EveryUsableSharedMesh) {
  SphereMapOptions o;
  o.init = SphereInit::Tutte;
  o.objective = SphereObjective::Paper;  // the initialiser's matrix, with the paper's optimisation
  // Known failure (an open problem of this initialiser, see docs/sphere_map.md): the harmonic
  // embedding crowds the SMPL bodies' fingers and toes below double precision; 687 faces fold
  // by rounding and the optimisation cannot spread them apart.
  test::expect_maps(o, {{"human_man.obj", "the tutte initial map had 687 folded faces"},
                        {"human_woman.obj", "the tutte initial map had 687 folded faces"}});
}

}  // namespace
}  // namespace spheremorph
