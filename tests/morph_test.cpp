// morph_meshes and morph_json on small generated meshes: the stages in order, the refusals that
// come before any work, the input frames kept, and the report's keys.
#include "spheremorph/morph/morph.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/report/morph_json.h"

using namespace spheremorph;
using spheremorph::test::bent_ellipsoid;
using spheremorph::test::star_sphere;

namespace {

// Two different genus-0 shapes of a few hundred vertices: a bumpy sphere and a bent ellipsoid.
Mesh shape_a() { return star_sphere(3, 0.2); }
Mesh shape_b() { return bent_ellipsoid(2, 2.0, 0.6, 3.0); }

}  // namespace

TEST(Morph, FeatureModeNamesRoundTrip) {
  for (const FeatureMode m : {FeatureMode::Off, FeatureMode::Auto, FeatureMode::Paper}) {
    EXPECT_EQ(parse_feature_mode(feature_mode_name(m)), m);
  }
  EXPECT_STREQ(feature_mode_name(FeatureMode::Off), "off");
  EXPECT_FALSE(parse_feature_mode("sometimes").has_value());
  EXPECT_EQ(MorphOptions{}.features, FeatureMode::Auto);
}

TEST(Morph, FeaturesRemapBAndTheReportSaysHow) {
  MorphOptions o;
  o.features = FeatureMode::Paper;
  o.map.objective = SphereObjective::Equiareal;
  std::vector<std::string> stages;
  o.progress = [&](const std::string& stage, double, const std::string&) {
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
  };
  const MorphResult r = morph_meshes(shape_a(), shape_b(), o);
  EXPECT_TRUE(r.invariants.ok);
  EXPECT_TRUE(r.map_b.certificate.certified);
  EXPECT_GT(r.seconds.features, 0.0);
  EXPECT_NE(std::find(stages.begin(), stages.end(), "features"), stages.end());
  EXPECT_EQ(r.features.remap.angle_final.size(), r.features.pairs.size());
}

// A budget the prediction exceeds is refused before either map is made.
TEST(Morph, OverTheBudgetIsRefusedBeforeMapping) {
  std::vector<std::string> stages;
  MorphOptions o;
  o.overlay.max_faces = 100;
  o.progress = [&](const std::string& stage, double, const std::string&) {
    stages.push_back(stage);
  };
  try {
    morph_meshes(shape_a(), shape_b(), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge);
    EXPECT_EQ(e.stage(), Stage::Overlay);  // the budget is the overlay's
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(stages.empty());
}

// The error says which stage failed; nobody needs to follow the progress to know. Laplace
// smoothing collapses on the wingnut (see cli_map_test), so the map of B fails.
TEST(Morph, AFailedMapIsMarkedWithItsStage) {
  MorphOptions o;
  o.map.init = SphereInit::Laplace;
  const Mesh wingnut = spheremorph::test::usable_mesh("wingnut.obj");
  for (const bool b_fails : {true, false}) {
    try {
      if (b_fails) morph_meshes(shape_a(), wingnut, o);
      if (!b_fails) morph_meshes(wingnut, shape_a(), o);
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
      EXPECT_EQ(e.stage(), b_fails ? Stage::MapB : Stage::MapA) << e.what();
    }
  }
}

TEST(Morph, WhenBothMapsFailAsTheyRunSideBySideAsFailureIsReported) {
  // Meshes of about one size: the two maps run at the same time on two threads (morph.cpp).
  MorphOptions o;
  o.map.init = SphereInit::Laplace;
  const Mesh wingnut = spheremorph::test::usable_mesh("wingnut.obj");
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    try {
      morph_meshes(wingnut, wingnut, o);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
      EXPECT_EQ(e.stage(), Stage::MapA) << threads << ": " << e.what();
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(Morph, MapsSideBySideGiveTheSameMorphAsOneAfterTheOther) {
  MorphOptions o;
  o.features = FeatureMode::Paper;
  omp_set_num_threads(1);  // one after the other
  const MorphResult one = morph_meshes(shape_a(), shape_b(), o);
  omp_set_num_threads(2);  // side by side
  const MorphResult two = morph_meshes(shape_a(), shape_b(), o);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_TRUE(one.map_a.S == two.map_a.S);
  EXPECT_TRUE(one.map_b.S == two.map_b.S);
  EXPECT_TRUE(one.overlay.merged.PA == two.overlay.merged.PA);
  EXPECT_TRUE(one.overlay.merged.PB == two.overlay.merged.PB);
  EXPECT_TRUE(one.overlay.merged.F == two.overlay.merged.F);
}

TEST(Morph, SmallPairRunsEveryStageInOrderAndKeepsTheInputFrames) {
  // A far from the origin and large, B small: the maps normalise copies, the merged mesh stays
  // in each input's own frame.
  Mesh A = shape_a();
  A.V = (A.V * 250.0).rowwise() + Eigen::RowVector3d(1000, -20, 5);
  const Mesh B = shape_b();
  std::vector<std::string> firsts;
  std::mutex lock;  // the two maps may run side by side and report at the same time
  MorphOptions o;
  o.progress = [&](const std::string& stage, double, const std::string&) {
    const std::lock_guard<std::mutex> hold(lock);
    if (firsts.empty() || firsts.back() != stage) firsts.push_back(stage);
  };
  const MorphResult r = morph_meshes(A, B, o);
  // The maps (in turns when they run side by side), then the feature stage (auto, the default),
  // then the overlay and the check.
  ASSERT_GE(firsts.size(), 5u);
  const auto is_map = [](const std::string& s) { return s == "map A" || s == "map B"; };
  const auto maps_end = std::find_if_not(firsts.begin(), firsts.end(), is_map);
  const std::vector<std::string> maps(firsts.begin(), maps_end);
  ASSERT_FALSE(maps.empty());
  EXPECT_EQ(maps.front(), "map A");
  EXPECT_NE(std::find(maps.begin(), maps.end(), "map B"), maps.end());
  EXPECT_EQ(std::string(*maps_end), "features");
  for (auto s = maps_end; s != firsts.end() - 2; ++s) EXPECT_FALSE(is_map(*s)) << *s;
  EXPECT_EQ(std::vector<std::string>(firsts.end() - 2, firsts.end()),
            (std::vector<std::string>{"overlay", "check"}));
  EXPECT_TRUE(r.map_a.certificate.certified);
  EXPECT_TRUE(r.map_b.certificate.certified);
  EXPECT_TRUE(r.invariants.ok) << r.invariants.failure;
  const MergedMesh& m = r.overlay.merged;
  EXPECT_EQ(m.face_count(), 2 * m.vertex_count() - 4);
  EXPECT_GT(r.overlay.stats.actual.crossings, 0);
  for (const double s :
       {r.seconds.map_a, r.seconds.map_b, r.seconds.features, r.seconds.overlay, r.seconds.check}) {
    EXPECT_GE(s, 0);
  }
  // The bounding boxes of PA and PB are those of A and B: both surfaces, input frames.
  const double scale_a = (A.V.colwise().maxCoeff() - A.V.colwise().minCoeff()).norm();
  const double scale_b = (B.V.colwise().maxCoeff() - B.V.colwise().minCoeff()).norm();
  EXPECT_LE((m.PA.colwise().maxCoeff() - A.V.colwise().maxCoeff()).norm(), 1e-9 * scale_a);
  EXPECT_LE((m.PA.colwise().minCoeff() - A.V.colwise().minCoeff()).norm(), 1e-9 * scale_a);
  EXPECT_LE((m.PB.colwise().maxCoeff() - B.V.colwise().maxCoeff()).norm(), 1e-9 * scale_b);
  EXPECT_LE((m.PB.colwise().minCoeff() - B.V.colwise().minCoeff()).norm(), 1e-9 * scale_b);

  const nlohmann::json j = nlohmann::json::parse(json_text(morph_json(r, o)));
  for (const char* k : {"features", "map_a", "map_b", "feature_stage", "overlay", "merged",
                        "invariants", "seconds"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["features"], "auto");
  EXPECT_EQ(j["map_a"]["certified"], true);
  EXPECT_EQ(j["map_b"]["vertices"], B.V.rows());
  EXPECT_EQ(j["overlay"]["actual"]["crossings"], r.overlay.stats.actual.crossings);
  EXPECT_EQ(j["overlay"]["predicted"]["crossings"], r.overlay.stats.predicted.crossings);
  EXPECT_TRUE(j["overlay"]["max_faces"].is_null());
  EXPECT_EQ(j["merged"]["vertices"], m.vertex_count());
  EXPECT_EQ(j["merged"]["faces"], m.face_count());
  EXPECT_EQ(j["invariants"]["ok"], true);
  EXPECT_TRUE(j["invariants"]["failure"].is_null());
  EXPECT_EQ(j["invariants"]["euler"], 2);
  for (const char* k : {"map_a", "map_b", "overlay", "check"}) {
    EXPECT_TRUE(j["seconds"][k].is_number()) << k;
  }
}

// The map options' own callback still hears the map stages, named per mesh (every map reports
// at least its certify stage).
TEST(Morph, TheMapOptionsOwnProgressCallbackIsKept) {
  std::vector<std::string> map_stages;
  std::mutex lock;  // the two maps may run side by side
  MorphOptions o;
  o.map.progress = [&](const std::string& stage, double, const std::string&) {
    const std::lock_guard<std::mutex> hold(lock);
    map_stages.push_back(stage);
  };
  const MorphResult r = morph_meshes(shape_a(), shape_b(), o);
  EXPECT_TRUE(r.invariants.ok);
  bool a = false, b = false;
  for (const std::string& s : map_stages) {
    a = a || s.rfind("map A ", 0) == 0;
    b = b || s.rfind("map B ", 0) == 0;
  }
  EXPECT_TRUE(a && b) << map_stages.size();
}
