// The features command and the feature options of morph, through the tool: outputs, reports,
// landmark files good and bad, exit codes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "helpers.h"

using namespace spheremorph;
using namespace spheremorph::test;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) {
  return (temp_dir() / ("cli_features_" + name)).string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = tmp(name);
  std::ofstream(path) << text;
  return path;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

const std::string kA = shared_mesh("spot_small.obj");
const std::string kB = shared_mesh("fish.obj");

/// The distance from x to the triangle (a, b, c): the nearest of its interior, edges and corners.
double triangle_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0) {
    const Eigen::Vector3d p = x - (x - a).dot(n) / n.squaredNorm() * n;  // onto the plane
    const bool inside = (b - a).cross(p - a).dot(n) >= 0 && (c - b).cross(p - b).dot(n) >= 0 &&
                        (a - c).cross(p - c).dot(n) >= 0;
    if (inside) return (x - p).norm();
  }
  const auto segment = [&x](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t =
        std::clamp((x - u).dot(v - u) / std::max((v - u).squaredNorm(), 1e-300), 0.0, 1.0);
    return (x - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

/// The distance from x to the surface of `m` (brute force over its faces).
double surface_distance(const Eigen::Vector3d& x, const Mesh& m) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    best = std::min(
        best, triangle_distance(x, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))));
  return best;
}

}  // namespace

TEST(CliFeatures, WritesThePlyWithConcavityRegionAndColourAndTheJson) {
  const std::string ply = tmp("spot.ply"), json = tmp("spot.json");
  fs::remove(ply);
  fs::remove(json);
  const CliRun r = run_cli(
      "features " + q(shared_mesh("spot.obj")) + " -o " + q(ply) + " --json " + q(json), true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("regions"), std::string::npos) << r.out;
  const std::string bytes = read_file(ply);
  for (const char* p : {"property float concavity", "property int region", "property uchar red"}) {
    EXPECT_NE(bytes.find(p), std::string::npos) << p;
  }
  const PolygonSoup back = read_soup(ply);
  EXPECT_EQ(back.vertex_count(), 2930);
  const nlohmann::json j = read_json(json);
  for (const char* k : {"vertices", "faces", "area", "options", "hull", "concavity", "regions",
                        "graph", "points", "seconds", "file", "output"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  double share = 0;
  for (const auto& region : j["regions"]) share += region["area_share"].get<double>();
  EXPECT_NEAR(share, 1.0, 1e-9);
  EXPECT_GE(j["regions"].size(), 2u);
  EXPECT_GE(j["points"].size(), 2u);
}

TEST(CliFeatures, RefusesAnOutputThatIsNotPlyAndAMeshThatIsNotUsable) {
  const std::string obj = tmp("x.obj");
  EXPECT_EQ(run_cli("features " + q(kA) + " -o " + q(obj)).code, 4);
  EXPECT_FALSE(fs::exists(obj));
  const std::string ply = tmp("holes.ply");
  EXPECT_EQ(run_cli("features " + q(shared_mesh("bunny_holes.obj")) + " -o " + q(ply)).code, 1);
  EXPECT_FALSE(fs::exists(ply));
  EXPECT_EQ(run_cli("features " + q(kA) + " -o " + q(ply) + " --concavity-threshold 0").code, 4);
}

TEST(CliFeatures, MorphWithPaperFeaturesReportsTheFeatureStage) {
  const std::string glb = tmp("paper.glb"), report = tmp("paper.json");
  const CliRun r = run_cli(
      "morph " + q(kA) + " " + q(kB) + " -o " + q(glb) + " --features paper --report " + q(report),
      true);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = read_json(report);
  EXPECT_EQ(j["features"], "paper");
  EXPECT_EQ(j["map_b"]["objective"], "equiareal");  // the default objective with features
  const auto& f = j["feature_stage"];
  ASSERT_TRUE(f.is_object());
  for (const char* k : {"regions_a", "regions_b", "top_a", "top_b", "similarity", "alignment",
                        "region_pairs", "pairs", "mismatch", "remap", "seconds"}) {
    EXPECT_TRUE(f.contains(k)) << k;
  }
  EXPECT_EQ(j["invariants"]["ok"], true);
  EXPECT_GE(j["seconds"]["features"].get<double>(), 0.0);
}

TEST(CliFeatures, LandmarksAloneAreMetAndEveryPairReportsItsAngle) {
  const std::string lm =
      write_text("good.txt", "# spot_small to fish\n0 0\n\n100 200  # a comment\n400 600\n");
  const std::string glb = tmp("landmarks.glb"), report = tmp("landmarks.json");
  const CliRun r = run_cli("morph " + q(kA) + " " + q(kB) + " -o " + q(glb) +
                               " --features off --landmarks " + q(lm) + " --report " + q(report),
                           true);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = read_json(report);
  ASSERT_EQ(j["feature_stage"]["pairs"].size(), 3u);
  for (const auto& p : j["feature_stage"]["pairs"]) {
    EXPECT_LT(p["angle_final_deg"].get<double>(), 2.0) << p;
  }
}

TEST(CliFeatures, BadLandmarkFilesAreUsageErrorsNamingTheLine) {
  const std::string glb = tmp("bad.glb");
  const auto run = [&](const std::string& name, const std::string& text) {
    fs::remove(glb);
    const CliRun r = run_cli("morph " + q(kA) + " " + q(kB) + " -o " + q(glb) + " --landmarks " +
                                 q(write_text(name, text)),
                             true);
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_FALSE(fs::exists(glb));
    return r.out;
  };
  EXPECT_NE(run("range.txt", "0 0\n1 99999\n").find(":2:"), std::string::npos);
  EXPECT_NE(run("repeat.txt", "0 0\n5 6\n5 7\n").find(":3:"), std::string::npos);
  EXPECT_NE(run("words.txt", "0 0\nfive six\n").find(":2:"), std::string::npos);
  EXPECT_NE(run("negative.txt", "-1 0\n").find(":1:"), std::string::npos);
  EXPECT_NE(run("three.txt", "1 2 3\n").find(":1:"), std::string::npos);
  const CliRun missing = run_cli(
      "morph " + q(kA) + " " + q(kB) + " -o " + q(glb) + " --landmarks " + q(tmp("none.txt")),
      true);
  EXPECT_EQ(missing.code, 4) << missing.out;
}

TEST(CliFeatures, LandmarksThatNoFoldFreeMapMeetsAreWarnedAboutAndReported) {
  // Eight vertices of spot_small paired with the vertices at their mirror images (x -> -x): a
  // mirror reverses the order around the sphere, which no fold-free map can follow.
  const Mesh m = usable_mesh("spot_small.obj");
  std::string text;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Index v = k * 97 + 5;
    Eigen::RowVector3d p = m.V.row(v);
    p.x() = -p.x();
    Eigen::Index w = 0;
    (m.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&w);
    if (w == v) continue;
    text += std::to_string(v) + " " + std::to_string(w) + "\n";
  }
  const std::string lm = write_text("mirror.txt", text);
  const std::string glb = tmp("mirror.glb"), report = tmp("mirror.json");
  const CliRun r =
      run_cli("morph " + q(kA) + " " + q(kA) + " -o " + q(glb) +
                  " --objective equiareal --landmarks " + q(lm) + " --report " + q(report),
              true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + lm + ":"), std::string::npos) << r.out;
  const nlohmann::json j = read_json(report);
  double worst = 0;
  for (const auto& p : j["feature_stage"]["pairs"]) {
    worst = std::max(worst, p["angle_final_deg"].get<double>());
  }
  EXPECT_GT(worst, 2.0);
  EXPECT_EQ(j["map_b"]["certified"], true);
}

TEST(CliFeatures, RefineRoundsNeedAutoAndBoundTheRefiningRemaps) {
  const std::string glb = tmp("rounds.glb"), report = tmp("rounds.json");
  fs::remove(glb);
  for (const char* mode : {"off", "paper"}) {
    const CliRun r = run_cli("morph " + q(kA) + " " + q(kB) + " -o " + q(glb) + " --features " +
                                 mode + " --refine-rounds 2",
                             true);
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("--refine-rounds needs --features auto"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(glb));
  }
  EXPECT_EQ(run_cli("morph " + q(kA) + " " + q(kB) + " -o " + q(glb) +
                    " --features auto --refine-rounds 0")
                .code,
            4);
  // B is A turned and scaled, so auto refines; one round: the mismatch before and after it.
  const Mesh a = usable_mesh("spot_small.obj");
  Mesh b = a;
  b.V =
      (a.V * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix().transpose()) * 1.5;
  const std::string path_b = tmp("rounds_b.obj");
  write_mesh(path_b, b);
  const CliRun r = run_cli("morph " + q(kA) + " " + q(path_b) + " -o " + q(glb) +
                               " --features auto --refine-rounds 1 --report " + q(report),
                           true);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = read_json(report);
  ASSERT_EQ(j["feature_stage"]["refined"], true);
  EXPECT_EQ(j["feature_stage"]["mismatch"].size(), 2u);
  EXPECT_EQ(j["feature_stage"]["refine_rounds"], 1);
  EXPECT_EQ(j["feature_stage"]["refine_weight"], 2.0);
  // A turned copy fits after the registration: the sphere pose is not tried.
  EXPECT_EQ(j["feature_stage"]["posed"], false);
  EXPECT_EQ(j["feature_stage"]["pose_fit"], 0.0);
  EXPECT_EQ(j["feature_stage"]["pose_ambiguity"], 0.0);
  EXPECT_EQ(j["feature_stage"]["pose_evaluations"], 0);
  EXPECT_EQ(j["feature_stage"]["seconds"]["pose"], 0.0);
}

TEST(CliFeatures, AlignedExportsBMovedOntoAAndNeedsFeatures) {
  const std::string glb = tmp("aligned.glb");
  fs::remove(glb);
  EXPECT_EQ(
      run_cli("morph " + q(kA) + " " + q(kB) + " -o " + q(glb) + " --features off --aligned").code,
      4);
  EXPECT_FALSE(fs::exists(glb));
  // B is spot_small itself turned and scaled: aligned, t = 1 lies on A again.
  const Mesh a = usable_mesh("spot_small.obj");
  Mesh b = a;
  b.V = ((a.V * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose()) *
         3.0)
            .rowwise() +
        Eigen::RowVector3d(1, 2, 3);
  const std::string path_b = tmp("turned.obj");
  write_mesh(path_b, b);
  const std::string frames = tmp("aligned_frames");
  fs::remove_all(frames);
  const CliRun r = run_cli("morph " + q(kA) + " " + q(path_b) + " -o " + q(glb) +
                               " --features paper --aligned --frames 2 --frames-dir " + q(frames),
                           true);
  ASSERT_EQ(r.code, 0) << r.out;
  const PolygonSoup last = read_soup(frames + "/cli_features_aligned_1.obj");
  double worst = 0;
  const double diagonal = (a.V.colwise().maxCoeff() - a.V.colwise().minCoeff()).norm();
  for (const auto& p : last.positions)
    worst = std::max(worst, surface_distance(Eigen::Vector3d(p[0], p[1], p[2]), a));
  std::printf("aligned t = 1: %.2e of the diagonal from A at the worst point\n", worst / diagonal);
  // Every point of the aligned t = 1 frame is on A: B is A's copy, and the similarity of the top
  // three regions is recovered to 1e-9 (the frames keep every digit of their doubles).
  EXPECT_LT(worst / diagonal, 1e-9);
}
