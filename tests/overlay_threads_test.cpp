// The overlay's output does not depend on the number of threads (design.md invariant 5): the
// walks, the cell passes and the attribute loops each run in parallel above a size threshold.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>

#include "helpers.h"
#include "spheremorph/overlay/overlay.h"

namespace spheremorph {
namespace {

Overlay rotated_icosphere_overlay(int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  // Level 6 has 40962 vertices: above the threshold at which the overlay goes parallel.
  const Mesh A = test::icosphere(6);
  Mesh B = test::icosphere(5);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  B.V = B.V * R.transpose();
  Overlay o = overlay_sphere_maps(A, A.V, B, B.V);
  omp_set_num_threads(saved);
  return o;
}

TEST(OverlayThreads, SameMergedMeshWithOneAndTwoThreads) {
  const Overlay one = rotated_icosphere_overlay(1);
  const Overlay two = rotated_icosphere_overlay(2);
  ASSERT_GT(one.stats.actual.crossings, 0);
  EXPECT_EQ(one.merged.F, two.merged.F);
  EXPECT_EQ(one.merged.PA, two.merged.PA);
  EXPECT_EQ(one.merged.PB, two.merged.PB);
  EXPECT_EQ(one.merged.S, two.merged.S);
  EXPECT_EQ(one.merged.source, two.merged.source);
  EXPECT_EQ(one.merged.cell_face_a, two.merged.cell_face_a);
  EXPECT_EQ(one.merged.cell_face_b, two.merged.cell_face_b);
  EXPECT_EQ(one.stats.cells, two.stats.cells);
}

}  // namespace
}  // namespace spheremorph
