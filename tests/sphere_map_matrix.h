// The sphere-map stage on every usable shared mesh, for one initialiser: each map is certified,
// or fails with the error the caller expects for that mesh (paper initialisers only, plus the
// known rounding failure of tutte on the SMPL bodies). The paper objective's maps improve on
// their start; the equiareal objective's meet issue 10's distortion target.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "helpers.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph::test {

/// Maps every usable shared mesh with `options`; `expected_failures` names the meshes that must
/// fail, with a piece of the message that says why. Every map must be served by `served` (with
/// an explicit init: that init; with auto: without a failed attempt), unless it is Auto.
inline void expect_maps(const SphereMapOptions& options,
                        const std::map<std::string, std::string>& expected_failures,
                        SphereInit served = SphereInit::Auto) {
  for (const auto& name : usable_mesh_names()) {
    SCOPED_TRACE(name);
    const Mesh mesh = usable_mesh(name);
    const auto failure = expected_failures.find(name);
    try {
      const SphereMap map = map_to_sphere(mesh, options);
      EXPECT_TRUE(failure == expected_failures.end()) << "expected to fail: " << failure->second;
      EXPECT_TRUE(map.certificate.certified) << map.certificate.failure;
      EXPECT_EQ(map.certificate.flipped_faces, 0);
      EXPECT_NEAR(map.certificate.area_sum_over_4pi, 1.0, 1e-9);
      EXPECT_LE(map.certificate.max_norm_error, 1e-12);
      EXPECT_EQ(map.stats.constraints, mesh.V.rows() + 3 * mesh.F.rows());
      if (options.objective == SphereObjective::Paper) {
        EXPECT_GE(map.stats.objective_final, map.stats.objective_initial);
      }
      if (options.objective == SphereObjective::Equiareal) {
        // Close to area-preserving (median |log2 area ratio| at most 0.2; the largest, penguin's
        // and human_man's, about 0.17) with no face under 1% of its share.
        EXPECT_LE(map.distortion.area_log2_median_abs, 0.2);
        EXPECT_EQ(map.distortion.faces_under_1pct, 0.0);
        EXPECT_GE(map.distortion.area_ratio_min, 0.01);
      }
      EXPECT_EQ(map.S.rows(), mesh.V.rows());
      if (options.init != SphereInit::Auto) EXPECT_EQ(map.stats.init_used, options.init);
      if (served != SphereInit::Auto) {
        EXPECT_EQ(map.stats.init_used, served);
        EXPECT_TRUE(map.stats.init_failures.empty()) << map.stats.init_failures.front().message;
      }
    } catch (const Error& e) {
      ASSERT_TRUE(failure != expected_failures.end()) << e.what();
      EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
      EXPECT_NE(std::string(e.what()).find(failure->second), std::string::npos) << e.what();
    }
  }
}

}  // namespace spheremorph::test
