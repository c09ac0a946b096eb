// map_to_sphere with the paper's first initialiser (laplace) on every usable shared mesh. The
// smoothing stalls on shapes with long or thin parts, as the paper warns: those are named here.
#include "sphere_map_matrix.h"

namespace spheremorph {
namespace {

TEST(SphereMapLaplace, EveryUsableSharedMesh) {
  SphereMapOptions o;
  o.init = SphereInit::Laplace;
  o.objective = SphereObjective::Paper;  // the initialiser's matrix, with the paper's optimisation
  // Capped so that the horse (48k vertices, thousands of smoothing iterations) fails quickly;
  // every other success below needs fewer (plane, the most: 6269 with the default cap).
  o.laplace_max_iterations = 7000;
  test::expect_maps(o, {{"wingnut.obj", "no progress"},
                        {"human_man.obj", "no progress"},
                        {"human_woman.obj", "no progress"},
                        {"cat.obj", "no progress"},
                        {"armadillo.obj", "no progress"},
                        {"horse.ply", "laplace"}});
}

}  // namespace
}  // namespace spheremorph
