// End-to-end tests of `spheremorph morph`: exit codes, the .glb, the frames, the report,
// determinism, and that a failed run leaves no morph behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "gltf_validator.h"
#include "helpers.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"

namespace fs = std::filesystem;
using namespace spheremorph;
using spheremorph::test::CliRun;
using spheremorph::test::q;
using spheremorph::test::run_cli;
using spheremorph::test::shared_mesh;
using spheremorph::test::temp_dir;
using spheremorph::test::write_temp;
using json = nlohmann::json;

namespace {

std::string tmp(const std::string& name) { return (temp_dir() / name).string(); }
json read_json(const std::string& path) { return json::parse(read_file(path)); }

// The two smallest usable shared meshes: a morph of them takes well under a second.
const std::string kA = shared_mesh("spot_small.obj");  // 829 vertices, 1654 faces
const std::string kB = shared_mesh("fish.obj");        // 945 vertices, 1886 faces

std::string morph_args(const std::string& a, const std::string& b, const std::string& out) {
  return "morph " + q(a) + " " + q(b) + " -o " + q(out);
}

const char* const kReportKeys[] = {
    "file_a",     "file_b",        "output",       "frames",  "features", "max_faces",
    "vertices_a", "faces_a",       "vertices_b",   "faces_b", "seconds",  "map_a",
    "map_b",      "feature_stage", "landmarks",    "overlay", "merged",   "invariants",
    "failure",    "failure_code",  "failed_stage", "fixes_a", "fixes_b"};

/// The positions of an OBJ frame as a matrix.
Eigen::MatrixX3d frame_positions(const std::string& path) {
  const PolygonSoup s = read_soup(path);
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(s.positions.size()), 3);
  for (std::size_t v = 0; v < s.positions.size(); ++v) {
    const auto& p = s.positions[v];
    P.row(static_cast<Eigen::Index>(v)) << p[0], p[1], p[2];
  }
  return P;
}

/// Largest difference, relative to the larger magnitude (float32 keeps about 7 digits).
double max_relative_difference(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double scale = std::max({1.0, std::abs(a(i, k)), std::abs(b(i, k))});
      worst = std::max(worst, std::abs(a(i, k) - b(i, k)) / scale);
    }
  }
  return worst;
}

}  // namespace

TEST(CliMorph, Help) {
  const CliRun h = run_cli("morph --help");
  EXPECT_EQ(h.code, 0);
  for (const char* word :
       {"--features", "--frames", "--frames-dir", "--report", "--max-faces", "merged", "--init",
        "--objective", "--max-iterations", ".glb", "Exit codes", "7"}) {
    EXPECT_NE(h.out.find(word), std::string::npos) << word;
  }
  const CliRun top = run_cli("--help");
  EXPECT_NE(top.out.find("morph"), std::string::npos);
}

TEST(CliMorph, SmallPairWritesTheGlbTheFramesAndTheReport) {
  const std::string out = tmp("spot_fish.glb"), report = tmp("spot_fish.json");
  const std::string frames = tmp("spot_fish_frames");
  const CliRun r = run_cli(morph_args(kA, kB, out) + " --interpolation linear --frames 5" +
                           " --frames-dir " + q(frames) + " --report " + q(report));
  ASSERT_EQ(r.code, 0);
  ASSERT_TRUE(fs::exists(out));

  const json j = read_json(report);
  for (const char* k : kReportKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["file_a"], kA);
  EXPECT_EQ(j["file_b"], kB);
  EXPECT_EQ(j["output"], out);
  EXPECT_EQ(j["features"], "auto");
  EXPECT_TRUE(j["failure"].is_null());
  EXPECT_TRUE(j["failed_stage"].is_null());
  EXPECT_EQ(j["vertices_a"], 829);
  EXPECT_EQ(j["faces_a"], 1654);
  EXPECT_EQ(j["vertices_b"], 945);
  EXPECT_EQ(j["faces_b"], 1886);
  for (const char* k :
       {"read", "validate", "map_a", "map_b", "overlay", "check", "export", "total"}) {
    ASSERT_TRUE(j["seconds"][k].is_number()) << k;
    EXPECT_GE(j["seconds"][k].get<double>(), 0) << k;
  }
  for (const char* m : {"map_a", "map_b"}) {
    EXPECT_EQ(j[m]["certified"], true) << m;
    EXPECT_EQ(j[m]["init"], "auto") << m;
    EXPECT_EQ(j[m]["init_used"], "progressive") << m;
    EXPECT_EQ(j[m]["init_failures"], json::array()) << m;
    EXPECT_EQ(j[m]["flipped_faces"], 0) << m;
    EXPECT_NEAR(j[m]["area_sum_over_4pi"].get<double>(), 1.0, 1e-9) << m;
  }
  EXPECT_EQ(j["map_a"]["vertices"], 829);
  EXPECT_EQ(j["map_b"]["vertices"], 945);

  const json& inv = j["invariants"];
  EXPECT_EQ(inv["ok"], true);
  EXPECT_TRUE(inv["failure"].is_null());
  for (const char* k : {"closed", "manifold", "oriented", "connected", "genus0"}) {
    EXPECT_EQ(inv[k], true) << k;
  }
  EXPECT_EQ(inv["euler"], 2);
  EXPECT_GE(inv["bary_min_a"].get<double>(), -1e-12);
  EXPECT_GE(inv["bary_min_b"].get<double>(), -1e-12);
  EXPECT_LE(inv["bary_sum_error"].get<double>(), 1e-12);
  EXPECT_LE(inv["surface_distance_a"].get<double>(), 1e-9);
  EXPECT_LE(inv["surface_distance_b"].get<double>(), 1e-9);
  EXPECT_NEAR(inv["sphere_area_sum_over_4pi"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(inv["negative_sphere_faces"], 0);
  EXPECT_EQ(inv["inexact_input_vertices"], 0);

  // Predicted against actual, and the counts of a merged genus-0 triangulation.
  const json& ov = j["overlay"];
  for (const char* k : {"predicted", "actual"}) {
    for (const char* c : {"crossings", "vertices", "faces"}) {
      EXPECT_TRUE(ov[k][c].is_number_integer()) << k << " " << c;
    }
  }
  const std::int64_t V = j["merged"]["vertices"], F = j["merged"]["faces"];
  const std::int64_t K = ov["actual"]["crossings"];
  EXPECT_EQ(ov["actual"]["vertices"], V);
  EXPECT_EQ(ov["actual"]["faces"], F);
  EXPECT_EQ(F, 2 * V - 4);
  EXPECT_GT(K, 0);
  EXPECT_EQ(V, 829 + 945 - ov["coincident_vertices"].get<std::int64_t>() + K);
  EXPECT_EQ(j["merged"]["origins"]["crossing"], K);

  // The .glb holds the merged mesh: base = A's side, target = B's side.
  const MorphGlbContents glb = read_morph_glb(out);
  EXPECT_EQ(glb.F.rows(), F);
  EXPECT_EQ(glb.base.rows(), V);
  EXPECT_EQ(glb.target.rows(), V);
  EXPECT_GE(glb.animations, 1);

  // Five frames, t = 0 first (the .glb's base) and t = 1 last (its target).
  ASSERT_EQ(j["frames"]["count"], 5);
  ASSERT_EQ(j["frames"]["files"].size(), 5u);
  std::vector<std::string> files;
  for (const auto& f : j["frames"]["files"]) files.push_back(f.get<std::string>());
  for (const std::string& f : files) {
    EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(fs::path(f).parent_path(), fs::path(frames)) << f;
  }
  std::size_t in_dir = 0;
  for (const auto& e : fs::directory_iterator(frames)) in_dir += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(in_dir, 5u);
  const Eigen::MatrixX3d first = frame_positions(files.front());
  const Eigen::MatrixX3d last = frame_positions(files.back());
  ASSERT_EQ(first.rows(), V);
  ASSERT_EQ(last.rows(), V);
  EXPECT_LE(max_relative_difference(first, glb.base), 1e-6);
  EXPECT_LE(max_relative_difference(last, glb.target), 1e-6);
  // The middle frame is the average of the ends (linear interpolation).
  const Eigen::MatrixX3d middle = frame_positions(files[2]);
  EXPECT_LE(max_relative_difference(middle, 0.5 * (first + last)), 1e-12);
  // The frames share the merged faces.
  const PolygonSoup s = read_soup(files[1]);
  EXPECT_EQ(s.face_count(), F);
}

// A mesh morphed into itself: both maps are the same, so every vertex of B lies on a vertex of
// A, there are no crossings and the merged mesh is A.
TEST(CliMorph, ArapCarriesKeyframesAndReportsTheMiddleFrame) {
  const std::string out = tmp("arap.glb"), report = tmp("arap.json"), dir = tmp("arap_frames");
  const CliRun r = run_cli("morph " + q(shared_mesh("spot_small.obj")) + " " +
                               q(shared_mesh("bunny_small.obj")) + " -o " + q(out) +
                               " --interpolation arap --keyframes 4 --frames 3 --frames-dir " +
                               q(dir) + " --report " + q(report) + test::kQuickMorph,
                           true);
  ASSERT_EQ(r.code, 0) << r.out;
  const MorphGlbContents glb = read_morph_glb(out);
  ASSERT_EQ(glb.targets.size(), 4u);  // t = 1/4, 1/2, 3/4 and B
  test::expect_valid_gltf({out});
  const nlohmann::json j = nlohmann::json::parse(read_file(report));
  const nlohmann::json& in = j.at("interpolation");
  EXPECT_EQ(in.at("mode"), "arap");
  EXPECT_EQ(in.at("keyframes"), 4);
  EXPECT_EQ(in.at("solved_on"), "inputs");          // carried from A's and B's own meshes
  EXPECT_EQ(in.at("solved_vertices"), 829 + 1839);  // spot_small and bunny_small
  for (const char* k : {"seconds_setup", "seconds_factor", "seconds_frame"})
    EXPECT_GE(in.at(k).get<double>(), 0.0) << k;
  for (const char* k : {"middle", "middle_linear"}) {
    EXPECT_GE(in.at(k).at("edge_deviation").get<double>(), 0.0) << k;
    EXPECT_GT(in.at(k).at("volume_ratio").get<double>(), 0.0) << k;
  }
  // The middle frame written as OBJ is the arap shape at t = 1/2, the .glb's second target.
  const PolygonSoup middle = read_soup(dir + "/arap_1.obj");
  ASSERT_EQ(middle.vertex_count(), glb.base.rows());
  double worst = 0;
  for (Eigen::Index v = 0; v < glb.base.rows(); ++v)
    for (int c = 0; c < 3; ++c)
      worst = std::max(
          worst, std::abs(middle.positions[static_cast<std::size_t>(v)][c] - glb.targets[1](v, c)));
  EXPECT_LT(worst, 1e-4);
  // arap is the default, with 8 shapes; linear has one target.
  const auto small_morph = [](const std::string& out, const std::string& options) {
    return run_cli(
               "-q " +
               morph_args(shared_mesh("spot_small.obj"), shared_mesh("bunny_small.obj"), tmp(out)) +
               options)
        .code;
  };
  EXPECT_EQ(small_morph("default.glb", ""), 0);
  EXPECT_EQ(read_morph_glb(tmp("default.glb")).targets.size(), 8u);
  EXPECT_EQ(small_morph("linear.glb", " --interpolation linear"), 0);
  EXPECT_EQ(read_morph_glb(tmp("linear.glb")).targets.size(), 1u);
  EXPECT_EQ(small_morph("x.glb", " --interpolation cubic"), 4);
  EXPECT_EQ(small_morph("x.glb", " --interpolation arap --keyframes 1"), 4);
}

TEST(CliMorph, MeshIntoItselfMergesIntoItself) {
  const std::string out = tmp("spot_spot.glb"), report = tmp("spot_spot.json");
  ASSERT_EQ(run_cli(morph_args(kA, kA, out) + " --report " + q(report)).code, 0);
  const json j = read_json(report);
  EXPECT_EQ(j["merged"]["vertices"], 829);
  EXPECT_EQ(j["merged"]["faces"], 1654);
  EXPECT_EQ(j["overlay"]["actual"]["crossings"], 0);
  EXPECT_EQ(j["overlay"]["coincident_vertices"], 829);
  EXPECT_EQ(j["invariants"]["ok"], true);
  const MorphGlbContents glb = read_morph_glb(out);
  EXPECT_LE(max_relative_difference(glb.base, glb.target), 1e-6);
}

TEST(CliMorph, UsageErrorsExit4BeforeReadingAndWriteNothing) {
  const std::string report = tmp("usage.json");
  const std::string glb = tmp("usage.glb");
  for (const char* ext : {"obj", "gltf", "ply", "xyz"}) {
    const std::string bad = tmp(std::string("usage.") + ext);
    EXPECT_EQ(run_cli(morph_args(kA, kB, bad) + " --report " + q(report)).code, 4) << ext;
    EXPECT_FALSE(fs::exists(bad)) << ext;
  }
  const std::string dir = tmp("usage_frames");
  const CliRun no_dir = run_cli(morph_args(kA, kB, glb) + " --frames 5", true);
  EXPECT_EQ(no_dir.code, 4);
  EXPECT_NE(no_dir.out.find("--frames-dir"), std::string::npos) << no_dir.out;
  EXPECT_EQ(run_cli(morph_args(kA, kB, glb) + " --frames 1 --frames-dir " + q(dir)).code, 4);
  EXPECT_EQ(run_cli(morph_args(kA, kB, glb) + " --frames-dir " + q(dir)).code, 4);
  EXPECT_EQ(run_cli(morph_args(kA, kB, glb) + " --features sometimes").code, 4);
  EXPECT_EQ(run_cli(morph_args(kA, kB, glb) + " --init harmonic").code, 4);
  EXPECT_EQ(run_cli(morph_args(kA, kB, glb) + " --max-faces -3").code, 4);
  EXPECT_EQ(run_cli("morph " + q(kA) + " " + q(kB)).code, 4);      // no -o
  EXPECT_EQ(run_cli("morph " + q(kA) + " -o " + q(glb)).code, 4);  // no B
  EXPECT_FALSE(fs::exists(glb));
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(report));  // refused before reading: no report either
}

TEST(CliMorph, UnreadableInputExits2) {
  const std::string out = tmp("unreadable.glb");
  EXPECT_EQ(run_cli(morph_args(tmp("missing.obj"), kB, out)).code, 2);
  EXPECT_EQ(run_cli(morph_args(kA, tmp("missing.obj"), out)).code, 2);
  const std::string bad = write_temp("morph_bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n");
  EXPECT_EQ(run_cli(morph_args(kA, bad, out)).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliMorph, UnusableInputExits1WithTheReasonAndNoOutput) {
  const std::string out = tmp("bob.glb"), report = tmp("bob.json");
  const CliRun r =
      run_cli(morph_args(kA, shared_mesh("bob.ply"), out) + " --report " + q(report), true);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("GENUS"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const json j = read_json(report);
  for (const char* k : kReportKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["failure_code"], "GENUS");
  EXPECT_EQ(j["failed_stage"], "validate");
  EXPECT_TRUE(j["output"].is_null());
  EXPECT_TRUE(j["map_a"].is_null());
  EXPECT_TRUE(j["seconds"]["read"].is_number());
  EXPECT_TRUE(j["seconds"]["export"].is_null());
}

// laplace smoothing collapses on wingnut (see cli_map_test): the map of B fails, exit 6.
TEST(CliMorph, FailedMapExits6AndNamesTheMesh) {
  const std::string out = tmp("wingnut.glb"), report = tmp("wingnut.json");
  const std::string wingnut = shared_mesh("wingnut.obj");
  const CliRun r =
      run_cli(morph_args(kA, wingnut, out) + " --init laplace --report " + q(report), true);
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.out.find("MAP_FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(wingnut), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const json j = read_json(report);
  EXPECT_EQ(j["failure_code"], "MAP_FAILED");
  EXPECT_EQ(j["failed_stage"], "map B");
  EXPECT_EQ(j["map_b"]["failure_code"], "MAP_FAILED");
  EXPECT_EQ(j["map_b"]["vertices"], 3047);
  EXPECT_TRUE(j["output"].is_null());
}

// The merged budget: refused with exit 7 from the prediction, before the maps are made, and
// --max-faces means the budget before or after the subcommand alike.
TEST(CliMorph, OverTheMergedBudgetExits7AndWritesNoGlb) {
  const std::string out = tmp("budget.glb"), report = tmp("budget.json");
  const CliRun r =
      run_cli(morph_args(kA, kB, out) + " --max-faces 1000 --report " + q(report), true);
  EXPECT_EQ(r.code, 7);
  EXPECT_NE(r.out.find("TOO_LARGE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--max-faces"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const json j = read_json(report);
  EXPECT_EQ(j["failure_code"], "TOO_LARGE");
  EXPECT_EQ(j["failed_stage"], "overlay");
  EXPECT_EQ(j["max_faces"], 1000);
  EXPECT_TRUE(j["output"].is_null());
  EXPECT_TRUE(j["map_a"].is_null());

  EXPECT_EQ(run_cli("--max-faces 1000 " + morph_args(kA, kB, out)).code, 7);
  EXPECT_FALSE(fs::exists(out));
  // A budget the pair fits: the global position does not turn it into a read limit either.
  EXPECT_EQ(run_cli("--max-faces 100000 " + morph_args(kA, kB, out)).code, 0);
  EXPECT_TRUE(fs::exists(out));
}

TEST(CliMorph, SameInputsGiveByteIdenticalOutputs) {
  const std::string a = tmp("same_a.glb"), b = tmp("same_b.glb");
  const std::string fa = tmp("same_frames_a"), fb = tmp("same_frames_b");
  ASSERT_EQ(run_cli(morph_args(kA, kB, a) + " --frames 3 --frames-dir " + q(fa)).code, 0);
  ASSERT_EQ(run_cli(morph_args(kA, kB, b) + " --frames 3 --frames-dir " + q(fb)).code, 0);
  EXPECT_EQ(read_file(a), read_file(b));
  // The frames are named after each run's output, so compare them in order.
  std::vector<fs::path> xa, xb;
  for (const auto& e : fs::directory_iterator(fa)) xa.push_back(e.path());
  for (const auto& e : fs::directory_iterator(fb)) xb.push_back(e.path());
  std::sort(xa.begin(), xa.end());
  std::sort(xb.begin(), xb.end());
  ASSERT_EQ(xa.size(), 3u);
  ASSERT_EQ(xb.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read_file(xa[i].string()), read_file(xb[i].string())) << xa[i];
  }
}

TEST(CliMorph, QuietPrintsNothingAndTheSummaryNamesTheFigures) {
  const std::string out = tmp("quiet.glb");
  const CliRun quiet = run_cli("--quiet " + morph_args(kA, kB, out) + test::kQuickMorph, true);
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out, "");
  const CliRun loud = run_cli(morph_args(kA, kB, out) + test::kQuickMorph, true);
  EXPECT_EQ(loud.code, 0);
  for (const char* word : {"wrote", "merged", "vertices", "faces", "crossings", "invariants ok"}) {
    EXPECT_NE(loud.out.find(word), std::string::npos) << word << "\n" << loud.out;
  }
  const CliRun verbose = run_cli("-v " + morph_args(kA, kB, out) + test::kQuickMorph, true);
  EXPECT_EQ(verbose.code, 0);
  for (const char* word :
       {"map A", "map B", "init progressive", "certified", "overlay", "predicted", "invariants"}) {
    EXPECT_NE(verbose.out.find(word), std::string::npos) << word << "\n" << verbose.out;
  }
}

// A failed export is exit 3 and leaves no .glb: the frames go first, the .glb last.
TEST(CliMorph, UnwritableOutputsExit3BeforeAnyWorkAndLeaveNothing) {
  // Every output's path is checked before the inputs are read: a missing input is not even
  // looked at (exit 3, not 2), and nothing is written, not even the report.
  const std::string missing_input = tmp("no-such-input.obj");
  const std::string report = tmp("unwritable.json");
  const std::string out = tmp("unwritable.glb");
  const std::string missing_dir = tmp("no-such-dir") + "/x.glb";
  const CliRun glb =
      run_cli(morph_args(missing_input, kB, missing_dir) + " --report " + q(report), true);
  EXPECT_EQ(glb.code, 3) << glb.out;
  EXPECT_NE(glb.out.find("does not exist"), std::string::npos) << glb.out;
  EXPECT_FALSE(fs::exists(missing_dir));
  EXPECT_FALSE(fs::exists(report));

  // The report's folder is missing: the .glb is not written (it used to be).
  const std::string bad_report = tmp("no-such-report-dir") + "/r.json";
  const CliRun r = run_cli(morph_args(kA, kB, out) + " --report " + q(bad_report), true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(bad_report), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  // The frames folder is a file, or lies under one: no frame, no .glb, no folder made.
  const std::string not_a_dir = write_temp("frames_is_a_file", "x");
  for (const std::string& dir : {not_a_dir, not_a_dir + "/sub"}) {
    EXPECT_EQ(run_cli(morph_args(kA, kB, out) + " --frames 3 --frames-dir " + q(dir)).code, 3)
        << dir;
    EXPECT_FALSE(fs::exists(out)) << dir;
  }
  EXPECT_EQ(read_file(not_a_dir), "x");

  // With a frames folder to make and an unwritable report, the folder is not made.
  const std::string frames_dir = tmp("frames_never_made");
  EXPECT_EQ(run_cli(morph_args(kA, kB, out) + " --frames 3 --frames-dir " + q(frames_dir) +
                    " --report " + q(bad_report))
                .code,
            3);
  EXPECT_FALSE(fs::exists(frames_dir));
  EXPECT_FALSE(fs::exists(out));

  // -o and --report on one file would overwrite each other: a usage error.
  const CliRun same = run_cli(morph_args(kA, kB, out) + " --report " + q(out), true);
  EXPECT_EQ(same.code, 4) << same.out;
  EXPECT_NE(same.out.find("the same file"), std::string::npos) << same.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliMorph, FramesOverTheCapAreRefusedBeforeAnyWork) {
  const std::string out = tmp("many_frames.glb");
  const std::string dir = tmp("many_frames");
  for (const char* n : {"1000000000", "100000000", "10001"}) {
    const CliRun r =
        run_cli(morph_args(kA, kB, out) + " --frames " + n + " --frames-dir " + q(dir), true);
    EXPECT_EQ(r.code, 4) << n << r.out;
    EXPECT_NE(r.out.find("at most 10000 frames"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir)) << n;
    EXPECT_FALSE(fs::exists(out)) << n;
  }
}

TEST(CliMorph, FramesOverTheSizeBudgetAreRefusedBeforeAnythingIsWritten) {
  const auto run = [](const std::string& a, const std::string& b, const std::string& name) {
    const std::string out = tmp(name + ".glb"), dir = tmp(name + "_frames");
    const CliRun r = run_cli("morph " + q(shared_mesh(a)) + " " + q(shared_mesh(b)) + " -o " +
                                 q(out) + " --frames 10000 --frames-dir " + q(dir) + " --report " +
                                 q(tmp(name + ".json")) + test::kQuickMorph,
                             true);
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("over the budget of 17179869184 bytes"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir));
    const json j = read_json(tmp(name + ".json"));
    EXPECT_EQ(j["failure_code"], "TOO_LARGE");
    EXPECT_TRUE(j["output"].is_null());
    EXPECT_TRUE(j["frames"]["files"].empty());
    return j;
  };
  // Armadillo alone (14587 vertices, 29170 faces) makes frames of up to 2.1 MB by the bound:
  // 21 GB for 10000, refused from the inputs' sizes before any map is made.
  EXPECT_TRUE(run("armadillo.obj", "spot_small.obj", "budget_inputs")["map_a"].is_null());
  // bunny (3301 vertices) and spot (2930) fit alone; their merged mesh of 23721 vertices does
  // not: refused after the overlay, before any file is written.
  EXPECT_EQ(run("bunny.obj", "spot.obj", "budget_merged")["invariants"]["ok"], true);
}

TEST(CliMorph, OutputOnASymlinkWritesThroughTheLink) {
  const fs::path dir = temp_dir() / "morph_symlink";
  fs::create_directories(dir / "real");
  const std::string target = (dir / "real" / "m.glb").string();
  write_temp("morph_symlink/real/m.glb", "old");
  fs::create_symlink("real/m.glb", dir / "link.glb");
  ASSERT_EQ(run_cli(morph_args(kA, kB, (dir / "link.glb").string()) + " --features off").code, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "link.glb"));
  EXPECT_GT(fs::file_size(target), 1000u);
  EXPECT_EQ(read_morph_glb((dir / "link.glb").string()).F.rows(), read_morph_glb(target).F.rows());
}
