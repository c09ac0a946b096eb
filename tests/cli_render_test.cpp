// The render command through the tool: a morph the test makes itself drawn as a PNG at two t's,
// a sheet, a GIF, a mesh and its sphere map; bad command lines and inputs give their exit codes
// and leave no file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "helpers.h"
#include "spheremorph/render/image_files.h"

using namespace spheremorph;
using namespace spheremorph::test;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) { return (temp_dir() / ("cli_render_" + name)).string(); }

const Eigen::Vector3f kWhite(1, 1, 1);

/// A morph of two small shared meshes, made once per process, by the quickest pipeline (the paper
/// objective's maps, no feature stage): these tests are about the drawing.
const std::string& morph_glb() {
  static const std::string path = [] {
    const std::string out = tmp("morph.glb");
    const CliRun r = run_cli("-q morph " + q(shared_mesh("spot_small.obj")) + " " +
                                 q(shared_mesh("bunny_small.obj")) + " -o " + q(out) + kQuickMorph,
                             true);
    EXPECT_EQ(r.code, 0) << r.out;
    return out;
  }();
  return path;
}

Image read_png(const std::string& path) { return decode_png(read_file(path)); }

}  // namespace

TEST(CliRender, DrawsTheMorphAtTheTimeAsked) {
  const std::string a = tmp("t0.png"), b = tmp("t1.png");
  CliRun r = run_cli("render " + q(morph_glb()) + " -o " + q(a) + " --t 0 --size 160x120", true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + a), std::string::npos) << r.out;
  r = run_cli("render " + q(morph_glb()) + " -o " + q(b) + " --t 1 --size 160x120 --view front",
              true);
  ASSERT_EQ(r.code, 0) << r.out;
  const Image ia = read_png(a), ib = read_png(b);
  EXPECT_EQ(ia.width, 160);
  EXPECT_EQ(ia.height, 120);
  // Spot is much smaller than the bunny in their files: more surface at t = 1.
  EXPECT_GT(count_foreground(ia, kWhite), 50);
  EXPECT_GT(count_foreground(ib, kWhite), 4 * count_foreground(ia, kWhite));
}

TEST(CliRender, SheetHasKPanelsAndGifHasTheFrames) {
  const std::string sheet = tmp("sheet.png"), gif = tmp("anim.gif");
  CliRun r =
      run_cli("render " + q(morph_glb()) + " -o " + q(sheet) + " --sheet 4 --size 90x80", true);
  ASSERT_EQ(r.code, 0) << r.out;
  const Image s = read_png(sheet);
  EXPECT_EQ(s.width, 4 * 90);
  EXPECT_EQ(s.height, 80);
  r = run_cli("render " + q(morph_glb()) + " -o " + q(gif) + " --frames 6 --size 64x64 --wire",
              true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("6 frames"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(gif).substr(0, 6), "GIF89a");
}

TEST(CliRender, DrawsAMeshAndItsSphereMapInTheMeshsColours) {
  const std::string sphere = tmp("spot_sphere.ply"), a = tmp("mesh.png"), b = tmp("sphere.png");
  const std::string mesh = shared_mesh("spot_small.obj");
  ASSERT_EQ(run_cli("-q map " + q(mesh) + " -o " + q(sphere)).code, 0);
  ASSERT_EQ(run_cli("render " + q(mesh) + " -o " + q(a) + " --size 96x96").code, 0);
  ASSERT_EQ(
      run_cli("render " + q(sphere) + " -o " + q(b) + " --size 96x96 --colours-from " + q(mesh))
          .code,
      0);
  const Image ia = read_png(a), ib = read_png(b);
  EXPECT_GT(count_foreground(ia, kWhite), 500);
  // The sphere fills its disc.
  EXPECT_GT(count_foreground(ib, kWhite), count_foreground(ia, kWhite));
}

TEST(CliRender, DrawsTheOverlayOnTheSphereAndTheFeatureRegions) {
  // A morph with features carries the sphere and A's regions; the plain morph has neither.
  const std::string featured = tmp("featured.glb"), plain = tmp("plain.glb");
  ASSERT_EQ(run_cli("-q morph " + q(shared_mesh("spot_small.obj")) + " " +
                    q(shared_mesh("bunny_small.obj")) + " -o " + q(featured) + " --features paper")
                .code,
            0);
  ASSERT_EQ(run_cli("-q morph " + q(shared_mesh("spot_small.obj")) + " " +
                    q(shared_mesh("bunny_small.obj")) + " -o " + q(plain) + " --plain")
                .code,
            0);
  const std::string sphere = tmp("overlay.png"), regions = tmp("regions.png");
  CliRun r =
      run_cli("render " + q(featured) + " -o " + q(sphere) + " --sphere --wire --size 96x96", true);
  ASSERT_EQ(r.code, 0) << r.out;
  // The unit sphere fills its disc: more of the picture than spot_small at t = 0 does.
  const Image on_sphere = read_png(sphere);
  EXPECT_GT(count_foreground(on_sphere, kWhite), 96 * 96 / 2);
  r = run_cli("render " + q(featured) + " -o " + q(regions) + " --regions --t 1 --size 96x96",
              true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(count_foreground(read_png(regions), kWhite), 500);
  // A mesh's own regions.
  r = run_cli("render " + q(shared_mesh("spot.obj")) + " -o " + q(regions) + " --regions", true);
  ASSERT_EQ(r.code, 0) << r.out;
  // Asked of a file without them: a usage error that says what to do.
  r = run_cli("render " + q(plain) + " -o " + q(tmp("none.png")) + " --sphere", true);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("_SPHERE"), std::string::npos) << r.out;
  r = run_cli("render " + q(plain) + " -o " + q(tmp("none.png")) + " --regions", true);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("--features"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("render " + q(shared_mesh("spot_small.obj")) + " -o " + q(tmp("none.png")) +
                    " --sphere")
                .code,
            4);
  EXPECT_FALSE(fs::exists(tmp("none.png")));
}

TEST(CliRender, BadCommandLinesAndInputsFailCleanly) {
  const std::string out = tmp("never.png");
  fs::remove(out);
  // Unknown output kind, malformed size, animation of a plain mesh: usage errors.
  EXPECT_EQ(run_cli("render " + q(morph_glb()) + " -o " + q(tmp("x.jpg"))).code, 4);
  EXPECT_EQ(run_cli("render " + q(morph_glb()) + " -o " + q(out) + " --size 12x").code, 4);
  EXPECT_EQ(run_cli("render " + q(morph_glb()) + " -o " + q(out) + " --t 2").code, 4);
  EXPECT_EQ(run_cli("render " + q(morph_glb()) + " -o " + q(out) + " --view below").code, 4);
  EXPECT_EQ(run_cli("render " + q(shared_mesh("spot_small.obj")) + " -o " + q(tmp("m.gif"))).code,
            4);
  EXPECT_EQ(run_cli("render " + q(shared_mesh("spot_small.obj")) + " -o " + q(out) +
                    " --colours-from " + q(shared_mesh("bunny_small.obj")))
                .code,
            4);
  // A missing input is unreadable; a folder that does not exist cannot be written.
  EXPECT_EQ(run_cli("render " + q(tmp("absent.glb")) + " -o " + q(out)).code, 2);
  EXPECT_EQ(run_cli("render " + q(morph_glb()) + " -o " + q(tmp("no/such/dir/x.png"))).code, 3);
  // That is found before anything is read or drawn: a missing input is not even looked at.
  const CliRun early =
      run_cli("render " + q(tmp("absent.glb")) + " -o " + q(tmp("no/x.png")), true);
  EXPECT_EQ(early.code, 3) << early.out;
  EXPECT_NE(early.out.find("does not exist"), std::string::npos) << early.out;
  // 10000 frames of 4096x4096 would hold 503 GB of pictures: refused before anything is read.
  const CliRun big = run_cli("render " + q(tmp("absent.glb")) + " -o " + q(tmp("big.gif")) +
                                 " --frames 10000 --size 4096x4096",
                             true);
  EXPECT_EQ(big.code, 4) << big.out;
  EXPECT_NE(big.out.find("over the budget of 4294967296 bytes"), std::string::npos) << big.out;
  EXPECT_FALSE(fs::exists(tmp("big.gif")));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(tmp("x.jpg")));
  EXPECT_FALSE(fs::exists(tmp("m.gif")));
}

TEST(CliRender, Mp4WithoutFfmpegOnPathIsExit3WithAHint) {
  const std::string out = tmp("anim.mp4");
  const CliRun r = run_shell("PATH=/nonexistent " + cli_path() + " render " + q(morph_glb()) +
                             " -o " + q(out) + " 2>&1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("ffmpeg"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}
