// The fallback order of the default initial map (SphereInit::Auto): an attempt that fails moves
// on to the next initialiser, the map says which one served and why the others failed, an
// explicit init runs alone, and only errors another initialiser could get past are retried.
// Also issue 10's case: armadillo subdivided and rounded to 9 digits maps with the default.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "helpers.h"
#include "spheremorph/report/sphere_map_json.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {
namespace {

using json = nlohmann::json;

/// Laplace smoothing collapses on the wingnut (cli_map_test): a real initialiser failing by
/// itself, quickly, with no option tuned to make it fail.
const char* const kLaplaceFails = "wingnut.obj";

/// Auto with this fallback order and the quickest objective (the paper's): these tests are
/// about the order, not the optimisation.
SphereMapOptions auto_with(std::vector<SphereInit> order) {
  SphereMapOptions o;
  o.fallback_order = std::move(order);
  o.objective = SphereObjective::Paper;
  return o;
}

TEST(SphereMapFallback, DefaultIsAutoInTheDocumentedOrder) {
  const SphereMapOptions o;
  EXPECT_EQ(o.init, SphereInit::Auto);
  EXPECT_EQ(o.fallback_order, (std::vector<SphereInit>{SphereInit::Progressive, SphereInit::Thermal,
                                                       SphereInit::Tutte, SphereInit::Laplace}));
  EXPECT_STREQ(sphere_init_name(SphereInit::Auto), "auto");
  EXPECT_EQ(parse_sphere_init("auto"), SphereInit::Auto);
}

TEST(SphereMapFallback, AFailedInitialiserHandsOverToTheNext) {
  const Mesh mesh = test::usable_mesh(kLaplaceFails);
  const SphereMap map =
      map_to_sphere(mesh, auto_with({SphereInit::Laplace, SphereInit::Progressive}));
  EXPECT_TRUE(map.certificate.certified) << map.certificate.failure;
  EXPECT_EQ(map.stats.init_used, SphereInit::Progressive);
  ASSERT_EQ(map.stats.init_failures.size(), 1u);
  const SphereInitFailure& f = map.stats.init_failures[0];
  EXPECT_EQ(f.init, SphereInit::Laplace);
  EXPECT_EQ(f.code, ErrorCode::MapFailed);
  EXPECT_NE(f.message.find("laplace: "), std::string::npos) << f.message;
  EXPECT_GE(f.seconds, 0);
  // The attempt that served starts afresh: the same map as progressive alone, bit for bit.
  SphereMapOptions alone;
  alone.init = SphereInit::Progressive;
  alone.objective = SphereObjective::Paper;
  const SphereMap direct = map_to_sphere(mesh, alone);
  EXPECT_EQ(map.S, direct.S);
  EXPECT_EQ(map.stats.init_detail, direct.stats.init_detail);
  EXPECT_EQ(map.stats.iterations, direct.stats.iterations);
  EXPECT_TRUE(direct.stats.init_failures.empty());
}

// A failure after the initialiser (folds the optimisation cannot undo, found by the certificate)
// falls back too: tutte's known failure on the SMPL body (sphere_map_tutte_test).
TEST(SphereMapFallback, AMapThatFailsItsCertificateHandsOverToo) {
  const Mesh mesh = test::usable_mesh("human_man.obj");
  const SphereMap map =
      map_to_sphere(mesh, auto_with({SphereInit::Tutte, SphereInit::Progressive}));
  EXPECT_TRUE(map.certificate.certified) << map.certificate.failure;
  EXPECT_EQ(map.stats.init_used, SphereInit::Progressive);
  ASSERT_EQ(map.stats.init_failures.size(), 1u);
  EXPECT_EQ(map.stats.init_failures[0].init, SphereInit::Tutte);
  EXPECT_EQ(map.stats.init_failures[0].code, ErrorCode::MapFailed);
  EXPECT_NE(map.stats.init_failures[0].message.find("the tutte initial map had 687 folded faces"),
            std::string::npos)
      << map.stats.init_failures[0].message;
}

TEST(SphereMapFallback, AnExplicitInitRunsAloneAndItsErrorIsTheMaps) {
  const Mesh mesh = test::usable_mesh(kLaplaceFails);
  SphereMapOptions o;
  o.init = SphereInit::Laplace;
  o.objective = SphereObjective::Paper;
  const Error e = test::thrown_error([&] { map_to_sphere(mesh, o); });
  EXPECT_EQ(e.code(), ErrorCode::MapFailed);
  EXPECT_EQ(e.message().rfind("laplace: ", 0), 0u) << e.message();  // not wrapped in a list
  // The fallback order does not matter then.
  o.fallback_order = {SphereInit::Progressive};
  EXPECT_EQ(test::thrown_error([&] { map_to_sphere(mesh, o); }).message(), e.message());
  o.init = SphereInit::Progressive;
  o.fallback_order = {SphereInit::Laplace};
  const SphereMap map = map_to_sphere(mesh, o);
  EXPECT_EQ(map.stats.init_used, SphereInit::Progressive);
  EXPECT_TRUE(map.stats.init_failures.empty());
}

// Every attempt failing gives one MapFailed that names each initialiser with its code and
// message, in order: on the SMPL body tutte's start folds by rounding (sphere_map_tutte_test)
// and laplace smoothing, given 10 iterations, stops with folded faces left.
TEST(SphereMapFallback, WhenEveryAttemptFailsOneErrorListsEveryReason) {
  const Mesh mesh = test::usable_mesh("human_man.obj");
  SphereMapOptions o = auto_with({SphereInit::Tutte, SphereInit::Laplace});
  o.laplace_max_iterations = 10;
  const Error e = test::thrown_error([&] { map_to_sphere(mesh, o); });
  EXPECT_EQ(e.code(), ErrorCode::MapFailed) << e.what();
  const std::string& m = e.message();
  EXPECT_EQ(m.rfind("every initial map failed (auto tried 2): tutte: MAP_FAILED: the tutte "
                    "initial map had 687 folded faces",
                    0),
            0u)
      << m;
  const auto laplace = m.find("; laplace: MAP_FAILED: laplace: iteration cap 10 reached");
  EXPECT_NE(laplace, std::string::npos) << m;
}

// Errors about the input or the options would fail every initialiser alike: not retried.
TEST(SphereMapFallback, ErrorsAboutTheInputOrOptionsAreNotRetried) {
  const Mesh mesh = test::usable_mesh("spot_small.obj");
  SphereMapOptions o;
  o.laplace_max_iterations = -1;  // refused before any work, although laplace comes last
  int progress_calls = 0;
  o.progress = [&](const std::string&, double, const std::string&) { ++progress_calls; };
  EXPECT_EQ(test::thrown_error([&] { map_to_sphere(mesh, o); }).code(), ErrorCode::InvalidArgument);
  EXPECT_EQ(progress_calls, 0);
  o.laplace_max_iterations = 20000;
  o.fallback_order = {};
  EXPECT_EQ(test::thrown_error([&] { map_to_sphere(mesh, o); }).code(), ErrorCode::InvalidArgument);
  o.fallback_order = {SphereInit::Progressive, SphereInit::Auto};
  EXPECT_EQ(test::thrown_error([&] { map_to_sphere(mesh, o); }).code(), ErrorCode::InvalidArgument);
  // An option of the optimisation: the first attempt throws it and no other runs.
  o.fallback_order = {SphereInit::Progressive, SphereInit::Tutte};
  o.objective = SphereObjective::Area;
  o.optimise.max_iterations = -1;
  o.progress = nullptr;
  const Error e = test::thrown_error([&] { map_to_sphere(mesh, o); });
  EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
  EXPECT_EQ(std::string(e.message()).find("every initial map failed"), std::string::npos);
  // A zero-area mesh fails in the normalisation, before any attempt.
  Mesh flat = mesh;
  flat.V.setZero();
  EXPECT_EQ(test::thrown_error([&] { map_to_sphere(flat); }).code(), ErrorCode::ZeroArea);
}

TEST(SphereMapFallback, ProgressNamesEachAttemptUnderInit) {
  const Mesh mesh = test::usable_mesh(kLaplaceFails);
  SphereMapOptions o = auto_with({SphereInit::Laplace, SphereInit::Progressive});
  std::vector<std::string> notes;
  o.progress = [&](const std::string& stage, double, const std::string& note) {
    if (stage == "init" && note.rfind("auto: ", 0) == 0) notes.push_back(note);
  };
  map_to_sphere(mesh, o);
  EXPECT_EQ(notes, (std::vector<std::string>{"auto: laplace, attempt 1 of 2",
                                             "auto: progressive, attempt 2 of 2"}));
}

TEST(SphereMapFallback, TheReportNamesTheInitThatServedAndTheFailures) {
  const Mesh mesh = test::usable_mesh(kLaplaceFails);
  const SphereMapOptions o = auto_with({SphereInit::Laplace, SphereInit::Progressive});
  const json j = json::parse(json_text(sphere_map_json(map_to_sphere(mesh, o), o)));
  EXPECT_EQ(j["init"], "auto");
  EXPECT_EQ(j["init_used"], "progressive");
  ASSERT_EQ(j["init_failures"].size(), 1u);
  EXPECT_EQ(j["init_failures"][0]["init"], "laplace");
  EXPECT_EQ(j["init_failures"][0]["failure_code"], "MAP_FAILED");
  EXPECT_NE(j["init_failures"][0]["failure"].get<std::string>().find("laplace: "),
            std::string::npos);
  EXPECT_TRUE(j["init_failures"][0]["seconds"].is_number());
  EXPECT_EQ(j["certified"], true);
}

/// `mesh` written as OBJ with `digits` significant digits (as a user's tool would) and read back
/// with the lossless fixes; `changed` counts the coordinates the rounding moved.
Mesh rounded_through_obj(const Mesh& mesh, int digits, const std::string& name, int* changed) {
  std::string text;
  char line[128];
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    std::snprintf(line, sizeof line, "v %.*g %.*g %.*g\n", digits, mesh.V(v, 0), digits,
                  mesh.V(v, 1), digits, mesh.V(v, 2));
    text += line;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1,
                  mesh.F(f, 2) + 1);
    text += line;
  }
  const Mesh back = prepare_usable_mesh(read_soup(test::write_temp(name, text)));
  *changed = 0;
  if (back.V.rows() == mesh.V.rows())
    *changed = static_cast<int>((back.V.array() != mesh.V.array()).count());
  return back;
}

/// Issue 10: armadillo refined by 1-to-4 midpoint subdivision `levels` times and written as OBJ
/// with 9 significant digits, so that the flat four-triangle patches are no longer exactly flat,
/// maps with the default options; the report names the initialiser that served.
void expect_rounded_subdivision_maps(int levels) {
  const Mesh fine = subdivide_midpoint(test::usable_mesh("armadillo.obj"), levels);
  int changed = 0;
  const Mesh mesh =
      rounded_through_obj(fine, 9, "armadillo_x" + std::to_string(levels) + ".obj", &changed);
  ASSERT_EQ(mesh.V.rows(), fine.V.rows());
  ASSERT_EQ(mesh.F, fine.F);
  EXPECT_GT(changed, 0);  // the midpoints moved off their edges by rounding
  const SphereMapOptions o;
  const SphereMap map = map_to_sphere(mesh, o);
  EXPECT_TRUE(map.certificate.certified) << map.certificate.failure;
  EXPECT_EQ(map.certificate.flipped_faces, 0);
  EXPECT_NE(map.stats.init_used, SphereInit::Auto);
  const json j = json::parse(json_text(sphere_map_json(map, o)));
  EXPECT_EQ(j["init_used"], sphere_init_name(map.stats.init_used));
  EXPECT_EQ(j["init_failures"].size(), map.stats.init_failures.size());
  std::printf("armadillo x%d rounded to 9 digits (%lld vertices, %d coordinates moved): %s served",
              levels, static_cast<long long>(mesh.V.rows()), changed,
              sphere_init_name(map.stats.init_used));
  for (const SphereInitFailure& f : map.stats.init_failures) {
    std::printf(", after %s failed (%s: %s)", sphere_init_name(f.init), error_code_name(f.code),
                f.message.c_str());
  }
  std::printf("; %.2f s init, %.2f s optimise\n", map.stats.seconds_init,
              map.stats.seconds_optimise);
}

TEST(SphereMapFallback, ArmadilloSubdividedOnceAndRoundedMapsWithTheDefault) {
  expect_rounded_subdivision_maps(1);
}

// 233k vertices, about 5 s in Release: left out under the sanitizers (Makefile). Three levels
// (933k vertices) map too, progressive serving, in about 30 s: too long for the suite, so only
// docs/sphere_map.md records it.
TEST(SphereMapFallback, ArmadilloSubdividedTwiceAndRoundedMapsWithTheDefault) {
  expect_rounded_subdivision_maps(2);
}

}  // namespace
}  // namespace spheremorph
