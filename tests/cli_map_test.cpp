// End-to-end tests of `spheremorph map`: exit codes, the output mesh, the report, determinism.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "helpers.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_map.h"

namespace fs = std::filesystem;
using namespace spheremorph;
using spheremorph::test::cli_path;
using spheremorph::test::shared_mesh;
using spheremorph::test::temp_dir;
using spheremorph::test::write_temp;
using json = nlohmann::json;

namespace {

using spheremorph::test::CliRun;
using spheremorph::test::q;
using spheremorph::test::run_cli;
std::string tmp(const std::string& name) { return (temp_dir() / name).string(); }

/// The library's default initial map, which the command uses without --init ("auto").
std::string default_init() { return sphere_init_name(SphereMapOptions{}.init); }
/// The initialiser that serves the default on the shared meshes: the first of the fallback order.
std::string default_init_used() { return sphere_init_name(kSphereInitFallbackOrder.front()); }

json read_json(const std::string& path) { return json::parse(read_file(path)); }

/// Checks an output of `map` against its input: the faces of prepare_usable_mesh(input) in the
/// same order, unit vectors as positions, and a certificate.
void expect_sphere_map_of(const std::string& input, const std::string& output) {
  const Mesh in = prepare_usable_mesh(read_soup(input));
  const PolygonSoup out = read_soup(output);
  ASSERT_EQ(static_cast<Eigen::Index>(out.positions.size()), in.V.rows());
  ASSERT_EQ(out.face_count(), in.F.rows());
  Eigen::MatrixX3i F(in.F.rows(), 3);
  for (std::int64_t f = 0; f < out.face_count(); ++f) {
    ASSERT_EQ(out.face_size(f), 3) << "face " << f;
    for (int k = 0; k < 3; ++k) F(f, k) = out.face_begin(f)[k];
  }
  ASSERT_EQ(F, in.F);
  Eigen::MatrixX3d S(in.V.rows(), 3);
  for (std::size_t v = 0; v < out.positions.size(); ++v) {
    const auto& p = out.positions[v];
    const double norm = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    ASSERT_LE(std::abs(norm - 1), 1e-12) << "vertex " << v;
    S.row(static_cast<Eigen::Index>(v)) << p[0], p[1], p[2];
  }
  const SphereCertificate c = certify_sphere_map(F, S);
  EXPECT_TRUE(c.certified) << c.failure;
  EXPECT_EQ(c.flipped_faces, 0);
}

const char* const kReportKeys[] = {"file",
                                   "vertices",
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
                                   "fixes",
                                   "frame",
                                   "init_detail",
                                   "init_failures",
                                   "failure"};

}  // namespace

TEST(CliMap, Help) {
  const CliRun h = run_cli("map --help");
  EXPECT_EQ(h.code, 0);
  for (const char* word :
       {"--init", "laplace", "thermal", "tutte", "--objective", "paper", "area", "equiareal",
        "--max-iterations", "--report", "certified", "Exit codes"}) {
    EXPECT_NE(h.out.find(word), std::string::npos) << word;
  }
  const CliRun top = run_cli("--help");
  EXPECT_NE(top.out.find("map"), std::string::npos);
}

TEST(CliMap, DefaultMapOfSpotSmallIsCertifiedAndReported) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("spot_small_sphere.obj");
  const std::string report = tmp("spot_small_report.json");
  ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --report " + q(report)).code, 0);
  expect_sphere_map_of(in, out);
  const json j = read_json(report);
  for (const char* k : kReportKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["file"], in);
  EXPECT_EQ(j["output"], out);
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["flipped_faces"], 0);
  EXPECT_EQ(j["vertices"], 829);
  EXPECT_EQ(j["faces"], 1654);
  EXPECT_EQ(j["constraints"], 829 + 3 * 1654);
  EXPECT_EQ(j["init"], default_init());
  EXPECT_EQ(j["init_used"], default_init_used());
  EXPECT_EQ(j["init_failures"], json::array());
  EXPECT_EQ(j["objective"], "equiareal");
  EXPECT_TRUE(j["failure"].is_null());
  EXPECT_NEAR(j["area_sum_over_4pi"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(j["min_face_area_ratio"].get<double>(), 0);
  EXPECT_LE(j["max_norm_error"].get<double>(), 1e-12);
  // The default objective's promise (issue 10): close to area-preserving, no face crushed.
  EXPECT_LE(j["distortion"]["area_log2_median_abs"].get<double>(), 0.2);
  EXPECT_EQ(j["distortion"]["faces_under_1pct"].get<double>(), 0.0);
  EXPECT_GT(j["global_steps"].get<int>(), 0);
  for (const char* k :
       {"read", "prepare", "normalise", "init", "optimise", "certify", "write", "total"}) {
    ASSERT_TRUE(j["seconds"].contains(k)) << k;
    EXPECT_TRUE(j["seconds"][k].is_number()) << k;
    EXPECT_GE(j["seconds"][k].get<double>(), 0) << k;
  }
  for (const char* k : {"area_ratio_min", "area_ratio_max", "area_log2_mean_abs",
                        "angle_error_mean_deg", "angle_error_max_deg", "conformal_mean",
                        "direction_mean_deg", "area_log2_median_abs", "area_log2_p99_abs",
                        "faces_under_1pct", "faces_under_10pct", "chord_angle_error_mean_deg"}) {
    EXPECT_TRUE(j["distortion"].contains(k)) << k;
  }
  EXPECT_TRUE(j["fixes"].is_array());
  EXPECT_EQ(j["frame"]["centre"].size(), 3u);
  EXPECT_GT(j["frame"]["scale"].get<double>(), 0);
}

// The report's per-face distortion figures are those of the project's independent checker,
// ../shared/tools/sphere_check.py (numpy), run on the written map and the input: the median
// |log2 area ratio|, the share of faces under 1% of their share and the chord-triangle angle
// error. Both the default and the area objective, so that the figures are not all near 0.
TEST(CliMap, DistortionFiguresAgreeWithTheIndependentChecker) {
  const std::string checker = spheremorph::test::shared_dir() + "/tools/sphere_check.py";
  ASSERT_TRUE(fs::exists(checker)) << checker;
  for (const char* mesh : {"spot_small.obj", "bunny_small.obj"}) {
    for (const char* objective : {"paper", "area"}) {
      const std::string in = shared_mesh(mesh);
      const std::string stem = std::string("checked_") + objective + "_" + mesh;
      const std::string out = tmp(stem), report = tmp(stem + ".json");
      ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --objective " + objective +
                        " --report " + q(report))
                    .code,
                0);
      const json d = read_json(report)["distortion"];
      const CliRun check = spheremorph::test::run_shell("/usr/bin/python3 " + q(checker) + " " +
                                                        q(out) + " " + q(in) + " --json 2>&1");
      ASSERT_EQ(check.code, 0) << "sphere_check.py (needs python3-numpy: run "
                                  "scripts/install-deps.sh): "
                               << check.out;
      const json c = json::parse(check.out);
      ASSERT_TRUE(c["same_faces"].get<bool>()) << mesh;
      const std::string what = std::string(mesh) + " " + objective;
      EXPECT_NEAR(d["area_log2_median_abs"].get<double>(),
                  c["area_distortion_median_abs_log2"].get<double>(), 1e-9)
          << what;
      EXPECT_NEAR(d["faces_under_1pct"].get<double>(), c["faces_under_1pct_area"].get<double>(),
                  1e-12)
          << what;
      EXPECT_NEAR(d["chord_angle_error_mean_deg"].get<double>(),
                  c["angle_distortion_mean_deg"].get<double>(), 1e-9)
          << what;
      EXPECT_LE(d["area_log2_median_abs"].get<double>(), d["area_log2_p99_abs"].get<double>());
      EXPECT_LE(d["faces_under_1pct"].get<double>(), d["faces_under_10pct"].get<double>());
    }
  }
}

TEST(CliMap, PlyOutputHoldsTheSameMap) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string obj = tmp("spot_small_same.obj"), ply = tmp("spot_small_same.ply");
  ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(obj)).code, 0);
  ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(ply)).code, 0);
  expect_sphere_map_of(in, ply);
  // Both writers keep the doubles exactly.
  EXPECT_EQ(read_soup(obj).positions, read_soup(ply).positions);
}

TEST(CliMap, EveryInitIsAccepted) {
  const std::string in = shared_mesh("spot_small.obj");
  for (const char* init : {"auto", "laplace", "thermal", "tutte", "progressive"}) {
    SCOPED_TRACE(init);
    const std::string out = tmp(std::string("spot_small_") + init + ".obj");
    const std::string report = tmp(std::string("spot_small_") + init + ".json");
    const CliRun r =
        run_cli("map " + q(in) + " -o " + q(out) + " --init " + init + " --report " + q(report) +
                " --objective paper");  // the quickest objective: this test is about --init
    ASSERT_EQ(r.code, 0);
    expect_sphere_map_of(in, out);
    const json j = read_json(report);
    EXPECT_EQ(j["init"], init);
    EXPECT_EQ(j["init_used"], std::string(init) == "auto" ? default_init_used() : init);
    EXPECT_EQ(j["certified"], true);
  }
}

TEST(CliMap, AreaObjectiveReportsItsAreaError) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("spot_small_area.obj"), report = tmp("spot_small_area.json");
  ASSERT_EQ(
      run_cli("map " + q(in) + " -o " + q(out) + " --objective area --report " + q(report)).code,
      0);
  expect_sphere_map_of(in, out);
  const json j = read_json(report);
  EXPECT_EQ(j["objective"], "area");
  ASSERT_TRUE(j["area_error_max"].is_number());
  EXPECT_GE(j["area_error_max"].get<double>(), 0);
}

TEST(CliMap, EquiarealObjectiveIsReported) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("spot_small_equiareal.obj"),
                    report = tmp("spot_small_equiareal.json");
  ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(out) +
                    " --objective equiareal --max-iterations 100 --report " + q(report))
                .code,
            0);
  expect_sphere_map_of(in, out);
  const json j = read_json(report);
  EXPECT_EQ(j["objective"], "equiareal");
  EXPECT_EQ(j["certified"], true);
  EXPECT_TRUE(j["area_error_max"].is_null());
  ASSERT_TRUE(j["global_steps"].is_number_integer());
  EXPECT_GT(j["global_steps"].get<int>(), 0);
  EXPECT_LE(j["global_steps"].get<int>(), 100);
  // The progressive start's mean |log2 area ratio| is 2.7 (the paper objective keeps it there).
  EXPECT_LT(j["distortion"]["area_log2_mean_abs"].get<double>(), 0.3);
}

// No sweeps: the initial map, at most rigidly rotated to a better objective, still certified.
TEST(CliMap, MaxIterationsZeroRunsNoSweeps) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("spot_small_it0.obj"), report = tmp("spot_small_it0.json");
  ASSERT_EQ(
      run_cli("map " + q(in) + " -o " + q(out) + " --max-iterations 0 --report " + q(report)).code,
      0);
  expect_sphere_map_of(in, out);
  const json j = read_json(report);
  EXPECT_EQ(j["iterations"], 0);
  EXPECT_EQ(j["max_iterations"], 0);
  EXPECT_GE(j["objective_final"].get<double>(), j["objective_initial"].get<double>());
}

TEST(CliMap, UsageErrorsExit4AndWriteNothing) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("usage.obj");
  EXPECT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --init harmonic").code, 4);
  EXPECT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --objective volume").code, 4);
  EXPECT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --max-iterations -1").code, 4);
  EXPECT_EQ(run_cli("map " + q(in)).code, 4);  // no -o
  EXPECT_FALSE(fs::exists(out));
  // Only .obj and .ply hold a sphere map; the extension is refused before any work.
  for (const char* ext : {"off", "stl", "glb", "xyz"}) {
    const std::string bad = tmp(std::string("usage.") + ext);
    const std::string report = tmp(std::string("usage_") + ext + ".json");
    EXPECT_EQ(run_cli("map " + q(in) + " -o " + q(bad) + " --report " + q(report)).code, 4) << ext;
    EXPECT_FALSE(fs::exists(bad)) << ext;
    EXPECT_FALSE(fs::exists(report)) << ext;
  }
}

TEST(CliMap, UnwritableReportExits3BeforeAnyWorkAndWritesNoOutput) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("no_report.obj");
  const std::string report = tmp("no-such-dir") + "/r.json";
  const CliRun r = run_cli("map " + q(in) + " -o " + q(out) + " --report " + q(report), true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(report), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));  // it used to be written before the report failed
  // Checked before the input is read: a missing input is not even looked at.
  EXPECT_EQ(
      run_cli("map " + q(tmp("missing.obj")) + " -o " + q(out) + " --report " + q(report)).code, 3);
  // An output that is a folder, or lies under a file.
  const fs::path folder = temp_dir() / "a_folder.obj";
  fs::create_directories(folder);
  const CliRun f = run_cli("map " + q(in) + " -o " + q(folder.string()), true);
  EXPECT_EQ(f.code, 3) << f.out;
  EXPECT_NE(f.out.find("is a directory"), std::string::npos) << f.out;
  const std::string file = write_temp("map_plain_file", "x");
  EXPECT_EQ(run_cli("map " + q(in) + " -o " + q(file + "/m.obj")).code, 3);
  EXPECT_EQ(read_file(file), "x");
}

TEST(CliMap, OutputAndReportAreWrittenTogether) {
  const std::string in = shared_mesh("spot_small.obj");
  const std::string out = tmp("together.obj"), report = tmp("together.json");
  ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(out) + " --report " + q(report)).code, 0);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_EQ(read_json(report)["output"], out);
  // No temporary file is left beside them.
  for (const auto& e : fs::directory_iterator(temp_dir())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(CliMap, UnreadableInputExits2) {
  const std::string out = tmp("unreadable.obj");
  EXPECT_EQ(run_cli("map " + q(tmp("does-not-exist.obj")) + " -o " + q(out)).code, 2);
  const std::string bad = write_temp("map_bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n");
  EXPECT_EQ(run_cli("map " + q(bad) + " -o " + q(out)).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliMap, UnusableInputExits1WithTheReasonAndNoOutput) {
  const std::string out = tmp("bob_sphere.obj"), report = tmp("bob_report.json");
  const CliRun r = run_cli(
      "map " + q(shared_mesh("bob.ply")) + " -o " + q(out) + " --report " + q(report), true);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("genus"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const json j = read_json(report);
  EXPECT_EQ(j["certified"], false);
  EXPECT_EQ(j["failure_code"], "GENUS");
  EXPECT_TRUE(j["output"].is_null());
}

TEST(CliMap, SameInputGivesByteIdenticalOutputs) {
  const std::string in = shared_mesh("bunny.obj");
  for (const char* ext : {"obj", "ply"}) {
    const std::string a = tmp(std::string("bunny_a.") + ext);
    const std::string b = tmp(std::string("bunny_b.") + ext);
    ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(a)).code, 0);
    ASSERT_EQ(run_cli("map " + q(in) + " -o " + q(b)).code, 0);
    EXPECT_EQ(read_file(a), read_file(b)) << ext;
  }
}

TEST(CliMap, QuietPrintsNothingOnSuccess) {
  const std::string out = tmp("quiet.obj");
  const CliRun r =
      run_cli("--quiet map " + q(shared_mesh("spot_small.obj")) + " -o " + q(out), true);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "");
  // Without --quiet the one-line summary names the figures.
  const CliRun loud = run_cli("map " + q(shared_mesh("spot_small.obj")) + " -o " + q(out), true);
  EXPECT_EQ(loud.code, 0);
  for (const std::string word :
       {std::string("829 vertices"), "init " + default_init_used(), std::string("iterations"),
        std::string("certified"), std::string("0 flipped faces"), std::string("area sum"),
        std::string("min face area ratio")}) {
    EXPECT_NE(loud.out.find(word), std::string::npos) << word << "\n" << loud.out;
  }
}

// horse.ply is oriented inward: the lossless fixes flip it, the report lists the flip, and the
// output has the flipped faces (those of prepare_usable_mesh).
TEST(CliMap, InwardHorseMapsAfterTheAutomaticFlip) {
  const std::string in = shared_mesh("horse.ply");
  const std::string out = tmp("horse_sphere.ply"), report = tmp("horse_report.json");
  // The quickest objective: this test is about the flip.
  ASSERT_EQ(
      run_cli("map " + q(in) + " -o " + q(out) + " --report " + q(report) + " --objective paper")
          .code,
      0);
  expect_sphere_map_of(in, out);
  const json j = read_json(report);
  EXPECT_EQ(j["vertices"], 48485);
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["flipped_faces"], 0);
  bool flip = false;
  for (const auto& f : j["fixes"]) flip = flip || f["step"] == "flip";
  EXPECT_TRUE(flip) << j["fixes"].dump();
}

// laplace smoothing collapses on wingnut (the vertices gather in a small cap, paper §3.1's known
// weakness): exit 6, nothing written, and the report says why.
TEST(CliMap, FailedMapExits6WithTheReasonInTheReport) {
  const std::string out = tmp("wingnut_laplace.obj"), report = tmp("wingnut_laplace.json");
  const CliRun r = run_cli("map " + q(shared_mesh("wingnut.obj")) + " -o " + q(out) +
                               " --init laplace --report " + q(report),
                           true);
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.out.find("MAP_FAILED"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const json j = read_json(report);
  for (const char* k : kReportKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["certified"], false);
  EXPECT_EQ(j["failure_code"], "MAP_FAILED");
  EXPECT_NE(j["failure"].get<std::string>().find("laplace"), std::string::npos);
  EXPECT_TRUE(j["output"].is_null());
  EXPECT_EQ(j["init"], "laplace");
  EXPECT_TRUE(j["init_used"].is_null());
  EXPECT_TRUE(j["init_failures"].is_null());
  EXPECT_EQ(j["vertices"], 3047);
  EXPECT_TRUE(j["seconds"]["read"].is_number());
  EXPECT_TRUE(j["seconds"]["write"].is_null());
}
