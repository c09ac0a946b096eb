// Tests of sphere_map_json and sphere_map_failure_json on maps built by hand (no mapping run).
#include "spheremorph/report/sphere_map_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

using namespace spheremorph;
using json = nlohmann::json;

namespace {

SphereMap hand_made_map() {
  SphereMap m;
  m.S.resize(4, 3);
  m.S << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.S /= std::sqrt(3.0);
  m.frame.centre = Eigen::RowVector3d(0.5, -1.25, 2);
  m.frame.scale = 3.5;
  SphereMapStats& s = m.stats;
  s.vertices = 4;
  s.faces = 4;
  s.constraints = 16;
  s.init_iterations = 7;
  s.iterations = 12;
  s.converged = true;
  s.init_detail = "radial projection";
  s.init_used = SphereInit::Tutte;
  s.folded_at_start = 3;
  s.objective_initial = 0.25;
  s.objective_final = 0.75;
  s.area_error_max = 0.125;
  s.seconds_normalise = 0.001;
  s.seconds_init = 0.002;
  s.seconds_optimise = 0.003;
  s.seconds_certify = 0.004;
  SphereCertificate& c = m.certificate;
  c.certified = true;
  c.faces = 4;
  c.max_norm_error = 2e-16;
  c.area_sum_over_4pi = 1.0;
  c.min_face_area_ratio = 1.0;
  DistortionStats& d = m.distortion;
  d.area_ratio_min = 0.5;
  d.area_ratio_max = 2;
  d.area_log2_mean_abs = 0.3;
  d.angle_error_mean_deg = 4;
  d.angle_error_max_deg = 40;
  d.conformal_mean = 1.2;
  d.direction_mean_deg = 3;
  return m;
}

std::set<std::string> keys_of(const json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

}  // namespace

TEST(SphereMapJson, HasEveryDocumentedKeyWithTheMapsValues) {
  const SphereMap m = hand_made_map();
  SphereMapOptions o;
  o.init = SphereInit::Tutte;
  o.objective = SphereObjective::Paper;
  const json j = json::parse(json_text(sphere_map_json(m, o)));
  for (const char* k : {"vertices",
                        "faces",
                        "constraints",
                        "iterations",
                        "init_iterations",
                        "converged",
                        "seconds",
                        "init",
                        "init_used",
                        "objective",
                        "certified",
                        "flipped_faces",
                        "area_sum_over_4pi",
                        "min_face_area_ratio",
                        "max_norm_error",
                        "objective_initial",
                        "objective_final",
                        "area_error_max",
                        "global_steps",
                        "distortion",
                        "frame",
                        "init_detail",
                        "folded_at_start",
                        "init_failures",
                        "failure"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["faces"], 4);
  EXPECT_EQ(j["constraints"], 16);
  EXPECT_EQ(j["iterations"], 12);
  EXPECT_EQ(j["init_iterations"], 7);
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["init"], "tutte");
  EXPECT_EQ(j["init_used"], "tutte");
  EXPECT_EQ(j["init_failures"], json::array());
  EXPECT_EQ(j["objective"], "paper");
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["flipped_faces"], 0);
  EXPECT_EQ(j["area_sum_over_4pi"], 1.0);
  EXPECT_EQ(j["max_norm_error"], 2e-16);
  EXPECT_EQ(j["objective_initial"], 0.25);
  EXPECT_EQ(j["objective_final"], 0.75);
  EXPECT_TRUE(j["area_error_max"].is_null());  // the paper objective has no area error
  EXPECT_TRUE(j["global_steps"].is_null());    // nor whole-mesh steps
  EXPECT_EQ(j["seconds"]["normalise"], 0.001);
  EXPECT_EQ(j["seconds"]["init"], 0.002);
  EXPECT_EQ(j["seconds"]["optimise"], 0.003);
  EXPECT_EQ(j["seconds"]["certify"], 0.004);
  for (const char* k :
       {"area_ratio_min", "area_ratio_max", "area_log2_mean_abs", "angle_error_mean_deg",
        "angle_error_max_deg", "conformal_mean", "direction_mean_deg"}) {
    EXPECT_TRUE(j["distortion"][k].is_number()) << k;
  }
  EXPECT_EQ(j["distortion"]["angle_error_max_deg"], 40.0);
  EXPECT_EQ(j["frame"]["centre"], json::array({0.5, -1.25, 2.0}));
  EXPECT_EQ(j["frame"]["scale"], 3.5);
  EXPECT_EQ(j["init_detail"], "radial projection");
  EXPECT_EQ(j["folded_at_start"], 3);
  EXPECT_TRUE(j["failure"].is_null());
}

TEST(SphereMapJson, OptionsNameInitAndObjectiveAndAreaErrorAppearsForArea) {
  SphereMapOptions o;
  o.init = SphereInit::Thermal;
  o.objective = SphereObjective::Area;
  const json j = json::parse(json_text(sphere_map_json(hand_made_map(), o)));
  EXPECT_EQ(j["init"], "thermal");
  EXPECT_EQ(j["objective"], "area");
  EXPECT_EQ(j["area_error_max"], 0.125);
}

TEST(SphereMapJson, AutoNamesTheInitThatServedAndEveryFailedAttempt) {
  SphereMap m = hand_made_map();
  m.stats.init_used = SphereInit::Thermal;
  m.stats.init_failures = {
      {SphereInit::Progressive, ErrorCode::MapFailed,
       "progressive: no position for vertex 5711 next to vertex 31325 keeps its faces positive",
       1.5},
      {SphereInit::Tutte, ErrorCode::NotCertified, "the sphere map failed its certificate: x",
       std::numeric_limits<double>::quiet_NaN()}};
  const SphereMapOptions o;  // auto
  const json j = json::parse(json_text(sphere_map_json(m, o)));
  EXPECT_EQ(j["init"], "auto");
  EXPECT_EQ(j["init_used"], "thermal");
  ASSERT_EQ(j["init_failures"].size(), 2u);
  EXPECT_EQ(j["init_failures"][0],
            (json{{"init", "progressive"},
                  {"failure_code", "MAP_FAILED"},
                  {"failure",
                   "progressive: no position for vertex 5711 next to vertex 31325 keeps its "
                   "faces positive"},
                  {"seconds", 1.5}}));
  EXPECT_EQ(j["init_failures"][1]["init"], "tutte");
  EXPECT_EQ(j["init_failures"][1]["failure_code"], "NOT_CERTIFIED");
  EXPECT_TRUE(j["init_failures"][1]["seconds"].is_null());
  // Stats not made by map_to_sphere name no initialiser.
  m.stats.init_used = SphereInit::Auto;
  EXPECT_TRUE(json::parse(json_text(sphere_map_json(m, o)))["init_used"].is_null());
}

TEST(SphereMapJson, NonFiniteNumbersBecomeNull) {
  SphereMap m = hand_made_map();
  m.stats.objective_final = std::numeric_limits<double>::quiet_NaN();
  m.distortion.conformal_mean = std::numeric_limits<double>::infinity();
  const json j = json::parse(json_text(sphere_map_json(m, SphereMapOptions{})));
  EXPECT_TRUE(j["objective_final"].is_null());
  EXPECT_TRUE(j["distortion"]["conformal_mean"].is_null());
  EXPECT_EQ(j["objective_initial"], 0.25);
}

TEST(SphereMapJson, UncertifiedMapCarriesTheCertificatesFailure) {
  SphereMap m = hand_made_map();
  m.certificate.certified = false;
  m.certificate.flipped_faces = 2;
  m.certificate.failing_faces = {1, 3};
  m.certificate.failure = "2 faces not positively oriented: 1, 3";
  const json j = json::parse(json_text(sphere_map_json(m, SphereMapOptions{})));
  EXPECT_EQ(j["certified"], false);
  EXPECT_EQ(j["flipped_faces"], 2);
  EXPECT_EQ(j["failing_faces"], json::array({1, 3}));
  EXPECT_EQ(j["failure"], "2 faces not positively oriented: 1, 3");
  EXPECT_EQ(j["failure_code"], "NOT_CERTIFIED");
}

TEST(SphereMapJson, FailureHasTheSameKeysWithNulls) {
  SphereMapOptions o;
  o.init = SphereInit::Laplace;
  const Error e(ErrorCode::MapFailed, "laplace: collapsed after 40 iterations, 12 faces folded");
  const json f = json::parse(json_text(sphere_map_failure_json(829, 1654, o, e)));
  const json ok = json::parse(json_text(sphere_map_json(hand_made_map(), o)));
  EXPECT_EQ(keys_of(f), keys_of(ok));
  EXPECT_EQ(f["vertices"], 829);
  EXPECT_EQ(f["faces"], 1654);
  EXPECT_EQ(f["constraints"], 829 + 3 * 1654);
  EXPECT_EQ(f["init"], "laplace");
  EXPECT_TRUE(f["init_used"].is_null());
  EXPECT_TRUE(f["init_failures"].is_null());
  EXPECT_EQ(f["certified"], false);
  EXPECT_EQ(f["failure"], "laplace: collapsed after 40 iterations, 12 faces folded");
  EXPECT_EQ(f["failure_code"], "MAP_FAILED");
  for (const char* k : {"iterations", "flipped_faces", "area_sum_over_4pi", "min_face_area_ratio",
                        "distortion", "frame", "objective_final"}) {
    EXPECT_TRUE(f[k].is_null()) << k;
  }
  EXPECT_TRUE(f["seconds"]["init"].is_null());
  // Unknown counts are null, not negative.
  const json u = json::parse(json_text(sphere_map_failure_json(-1, -1, o, e)));
  EXPECT_TRUE(u["vertices"].is_null());
  EXPECT_TRUE(u["constraints"].is_null());
}

TEST(SphereMapJson, IndentPrettyPrints) {
  const std::string compact = json_text(sphere_map_json(hand_made_map(), SphereMapOptions{}));
  const std::string pretty = json_text(sphere_map_json(hand_made_map(), SphereMapOptions{}), 2);
  EXPECT_EQ(compact.find('\n'), std::string::npos);
  EXPECT_NE(pretty.find("\n  \"vertices\": 4"), std::string::npos);
  EXPECT_EQ(json::parse(compact), json::parse(pretty));
}
