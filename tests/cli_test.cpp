// End-to-end tests of the spheremorph command: exit codes, --help, --json, no partial outputs.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "helpers.h"
#include "spheremorph/io/io.h"

namespace fs = std::filesystem;
using spheremorph::test::cli_path;
using spheremorph::test::shared_mesh;
using spheremorph::test::temp_dir;
using spheremorph::test::write_temp;

namespace {

using spheremorph::test::CliRun;
using spheremorph::test::q;
using spheremorph::test::run_cli;
using spheremorph::test::run_shell;

}  // namespace

TEST(Cli, VersionAndHelp) {
  CliRun v = run_cli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("spheremorph 0."), std::string::npos) << v.out;
  CliRun h = run_cli("--help");
  EXPECT_EQ(h.code, 0);
  for (const char* word : {"check", "repair", "convert", "Exit codes"}) {
    EXPECT_NE(h.out.find(word), std::string::npos) << word;
  }
  CliRun hc = run_cli("check --help");
  EXPECT_EQ(hc.code, 0);
  EXPECT_NE(hc.out.find("--json"), std::string::npos);
  CliRun hr = run_cli("repair --help");
  EXPECT_EQ(hr.code, 0);
  for (const char* flag : {"--fill-holes", "--remove-degenerate", "--largest-component",
                           "--split-nonmanifold", "--reorient", "--weld"}) {
    EXPECT_NE(hr.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(run_cli("convert --help").code, 0);
}

TEST(Cli, OpenMpThreadsSleepWhileTheyWaitUnlessTheUserSaysOtherwise) {
  // libgomp prints its settings at start-up with OMP_DISPLAY_ENV=verbose: a passive policy shows
  // as GOMP_SPINCOUNT '0' (the default, unset, also reads 'PASSIVE' but spins 300000 times). The
  // command runs itself again with OMP_WAIT_POLICY=passive when the variable is not set
  // (app/wait_policy.cpp), so the last settings printed are those.
  const std::string run = cli_path() + " --version 2>&1";
  const CliRun unset = run_shell("env -u OMP_WAIT_POLICY OMP_DISPLAY_ENV=verbose " + run);
  EXPECT_EQ(unset.code, 0);
  const std::size_t last = unset.out.rfind("GOMP_SPINCOUNT = ");
  ASSERT_NE(last, std::string::npos) << unset.out;
  EXPECT_EQ(unset.out.compare(last, 20, "GOMP_SPINCOUNT = '0'"), 0) << unset.out;
  EXPECT_NE(unset.out.find("spheremorph 0."), std::string::npos) << unset.out;
  const CliRun active = run_shell("env OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose " + run);
  EXPECT_EQ(active.code, 0);
  EXPECT_NE(active.out.find("OMP_WAIT_POLICY = 'ACTIVE'"), std::string::npos) << active.out;
  EXPECT_EQ(active.out.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << active.out;
}

TEST(Cli, UsageErrorsExit4) {
  EXPECT_EQ(run_cli("").code, 4);
  EXPECT_EQ(run_cli("frobnicate").code, 4);
  EXPECT_EQ(run_cli("repair " + q(shared_mesh("bunny.obj"))).code, 4);  // no -o
  EXPECT_EQ(
      run_cli("convert " + q(shared_mesh("bunny.obj")) + " " + q((temp_dir() / "x.xyz").string()))
          .code,
      4);
  EXPECT_FALSE(fs::exists(temp_dir() / "x.xyz"));
}

TEST(Cli, CheckExitCodes) {
  EXPECT_EQ(run_cli("check " + q(shared_mesh("bunny.obj"))).code, 0);
  EXPECT_EQ(run_cli("check " + q(shared_mesh("bob.ply"))).code, 1);
  const std::string bad = write_temp("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n");
  EXPECT_EQ(run_cli("check " + q(bad)).code, 2);
  // The worst verdict wins across several files.
  EXPECT_EQ(run_cli("check " + q(shared_mesh("bunny.obj")) + " " + q(shared_mesh("bob.ply"))).code,
            1);
  EXPECT_EQ(run_cli("check " + q(shared_mesh("bob.ply")) + " " + q(bad)).code, 2);
}

TEST(Cli, CheckJsonHasTheContractKeys) {
  const std::string bad = write_temp("bad2.obj", "v 0 0 0\nf 1 2 3\n");
  CliRun r = run_cli("check --json " + q(shared_mesh("bunny.obj")) + " " +
                     q(shared_mesh("skull.obj")) + " " + q(bad));
  EXPECT_EQ(r.code, 2);
  std::vector<nlohmann::json> objs;
  std::size_t start = 0;
  while (start < r.out.size()) {
    const std::size_t nl = r.out.find('\n', start);
    objs.push_back(nlohmann::json::parse(r.out.substr(start, nl - start)));
    start = nl == std::string::npos ? r.out.size() : nl + 1;
  }
  ASSERT_EQ(objs.size(), 3u);
  for (const auto& j : objs) {
    for (const char* k : {"file", "usable", "vertices", "faces", "components", "boundary_loops",
                          "nonmanifold_edges", "nonmanifold_vertices", "genus", "errors"}) {
      EXPECT_TRUE(j.contains(k)) << k;
    }
    EXPECT_TRUE(j["usable"].is_boolean());
    EXPECT_TRUE(j["errors"].is_array());
  }
  EXPECT_TRUE(objs[0]["usable"].get<bool>());
  EXPECT_EQ(objs[0]["vertices"], 3301);
  EXPECT_EQ(objs[0]["genus"], 0);
  EXPECT_TRUE(objs[0]["errors"].empty());
  EXPECT_FALSE(objs[1]["usable"].get<bool>());
  EXPECT_EQ(objs[1]["genus"], 2);
  EXPECT_EQ(objs[1]["errors"][0]["code"], "GENUS");
  EXPECT_FALSE(objs[2]["usable"].get<bool>());
  EXPECT_TRUE(objs[2]["genus"].is_null());
  EXPECT_EQ(objs[2]["errors"][0]["code"], "BAD_INDEX");
  EXPECT_EQ(objs[2]["errors"][0]["line"], 2);
}

TEST(Cli, RepairFillHolesWritesAUsableMesh) {
  for (const char* name : {"bunny_holes.obj", "hand_open.obj"}) {
    const std::string out = (temp_dir() / (std::string("filled_") + name)).string();
    CliRun r = run_cli("repair " + q(shared_mesh(name)) + " --fill-holes -o " + q(out));
    EXPECT_EQ(r.code, 0) << name;
    ASSERT_TRUE(fs::exists(out)) << name;
    EXPECT_EQ(run_cli("check " + q(out)).code, 0) << name;
  }
}

TEST(Cli, RepairThatFailsWritesNothing) {
  const std::string out = (temp_dir() / "bob_repaired.obj").string();
  const std::string report = (temp_dir() / "bob_report.json").string();
  CliRun r = run_cli("repair " + q(shared_mesh("bob.ply")) + " --fill-holes -o " + q(out) +
                         " --report " + q(report),
                     true);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("GENUS"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(report));
  // No temporary files are left behind either.
  for (const auto& e : fs::directory_iterator(temp_dir())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(Cli, RepairWithoutTheNeededFlagFails) {
  const std::string out = (temp_dir() / "hand_not_filled.obj").string();
  CliRun r = run_cli("repair " + q(shared_mesh("hand_open.obj")) + " -o " + q(out), true);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("NOT_CLOSED"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ConvertToEveryFormatAndBack) {
  for (const char* ext : {"obj", "off", "ply", "stl", "glb"}) {
    const std::string out = (temp_dir() / (std::string("spot.") + ext)).string();
    EXPECT_EQ(run_cli("convert " + q(shared_mesh("spot_quads.obj")) + " " + q(out)).code, 0) << ext;
    CliRun c = run_cli("check --json " + q(out));
    EXPECT_EQ(c.code, 0) << ext;
    auto j = nlohmann::json::parse(c.out);
    EXPECT_EQ(j["faces"], 5856) << ext;  // the quads were triangulated
    EXPECT_EQ(j["vertices"], 2930) << ext;
  }
}

TEST(Cli, MissingInputIsUnreadable) {
  EXPECT_EQ(run_cli("convert /nonexistent/a.obj " + q((temp_dir() / "a.ply").string())).code, 2);
  EXPECT_FALSE(fs::exists(temp_dir() / "a.ply"));
  // check goes on with the other files and reports the worst outcome.
  CliRun r = run_cli("check " + q(shared_mesh("bunny.obj")) + " /nonexistent/b.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bunny.obj: usable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/b.obj: unreadable"), std::string::npos) << r.out;
}

TEST(Cli, ParseErrorsAreUnreadableInEveryCommand) {
  const std::string bad = write_temp("two_corners.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
  const std::string out = (temp_dir() / "two_corners.ply").string();
  EXPECT_EQ(run_cli("check " + q(bad)).code, 2);
  EXPECT_EQ(run_cli("convert " + q(bad) + " " + q(out)).code, 2);
  EXPECT_EQ(run_cli("repair " + q(bad) + " -o " + q(out)).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GlobalOptionsBeforeOrAfterTheSubcommand) {
  EXPECT_EQ(run_cli("-q check " + q(shared_mesh("bunny.obj"))).code, 0);
  EXPECT_EQ(run_cli("check " + q(shared_mesh("bunny.obj")) + " -q").code, 0);
  EXPECT_EQ(run_cli("check --max-faces 7000 " + q(shared_mesh("bunny.obj"))).code,
            0);  // 6598 faces
  CliRun r = run_cli("check --max-faces 6000 " + q(shared_mesh("bunny.obj")), true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("TOO_LARGE"), std::string::npos) << r.out;
}

// Catalogue item 5: a binary STL whose facet count disagrees with its size is unreadable, unless
// --lenient, which reads the facets present and says so.
TEST(Cli, LenientReadsABinaryStlWithAWrongFacetCount) {
  std::string stl =
      spheremorph::encode_mesh(spheremorph::test::tetrahedron_mesh(), spheremorph::Format::Stl);
  ASSERT_EQ(stl.size(), 84u + 50 * 4);
  stl[80] = 5;  // declares 5 facets, holds 4
  const std::string path = write_temp("count_5_of_4.stl", stl);
  const CliRun strict = run_cli("check " + q(path), true);
  EXPECT_EQ(strict.code, 2) << strict.out;
  EXPECT_NE(strict.out.find("TRUNCATED"), std::string::npos) << strict.out;
  const CliRun lenient = run_cli("check --lenient " + q(path), true);
  EXPECT_EQ(lenient.code, 0) << lenient.out;
  EXPECT_NE(lenient.out.find("declares 5 facets at byte 80 but its 284 bytes hold 4; read 4 "
                             "facets (--lenient)"),
            std::string::npos)
      << lenient.out;
  // A global option: after the file too.
  EXPECT_EQ(run_cli("check " + q(path) + " --lenient").code, 0);
}

// Catalogue R1: --max-file-bytes refuses a larger file as TOO_LARGE before reading it.
TEST(Cli, MaxFileBytesRefusesALargerFile) {
  const CliRun r = run_cli("check --max-file-bytes 100 " + q(shared_mesh("bunny.obj")), true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("TOO_LARGE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over the limit of 100"), std::string::npos) << r.out;
}

TEST(Cli, QuietRepairStillSaysWhy) {
  const std::string out = (temp_dir() / "hand_quiet.obj").string();
  CliRun r = run_cli("-q repair " + q(shared_mesh("hand_open.obj")) + " -o " + q(out), true);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("NOT_CLOSED"), std::string::npos) << r.out;
}

TEST(Cli, JsonSurvivesBytesThatAreNotUtf8) {
  // A coordinate token with a byte 0xff: the error quotes it, the JSON stays valid.
  const std::string bad = write_temp("ff.obj", "v 0 0 \xff\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CliRun r = run_cli("check --json " + q(bad));
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["errors"][0]["code"], "BAD_NUMBER");
  EXPECT_EQ(j["errors"][0]["line"], 1);
}

TEST(Cli, UnreadableJsonHasEveryKey) {
  const std::string bad = write_temp("empty.off", "");
  CliRun r = run_cli("check --json " + q(bad));
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"file", "format", "readable", "usable", "usable_after_fixes", "vertices", "faces",
        "components", "patches", "boundary_edges", "boundary_loops", "nonmanifold_edges",
        "nonmanifold_vertices", "genus", "errors", "warnings", "fixes", "as_read", "after_fixes"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_FALSE(j["readable"].get<bool>());
  EXPECT_EQ(j["errors"][0]["code"], "EMPTY");
  EXPECT_EQ(j["errors"][0]["byte"], 0);
}

TEST(Cli, WriteFailureExit3) {
  EXPECT_EQ(
      run_cli("convert " + q(shared_mesh("bunny.obj")) + " /proc/spheremorph-cannot-write.obj")
          .code,
      3);
}

TEST(Cli, AFifoOrADeviceAsInputIsRefusedWithoutBlocking) {
  const std::string fifo = (temp_dir() / "input_pipe.obj").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader blocked in open() would be killed by `timeout` (exit 124).
  const CliRun r = spheremorph::test::run_shell("timeout 20 " + spheremorph::test::cli_path() +
                                                " check " + q(fifo) + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("FIFO"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fifo), std::string::npos) << r.out;
  const CliRun z = run_cli("convert /dev/zero " + q((temp_dir() / "zero.ply").string()), true);
  EXPECT_EQ(z.code, 2) << z.out;
  EXPECT_NE(z.out.find("character device"), std::string::npos) << z.out;
  EXPECT_EQ(z.out.find("empty"), std::string::npos) << z.out;
}

TEST(Cli, RepairWithAnUnwritableReportWritesNothing) {
  const std::string out = (temp_dir() / "unwritten_repair.obj").string();
  const std::string report = (temp_dir() / "no-such-dir" / "r.json").string();
  const CliRun r = run_cli(
      "repair " + q(shared_mesh("capsule.obj")) + " -o " + q(out) + " --report " + q(report), true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // Both writable: both written, the report naming the output.
  const std::string good_report = (temp_dir() / "repair_report.json").string();
  ASSERT_EQ(run_cli("repair " + q(shared_mesh("capsule.obj")) + " -o " + q(out) + " --report " +
                    q(good_report))
                .code,
            0);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_NE(spheremorph::read_file(good_report).find(out), std::string::npos);
}

TEST(Cli, FeaturesWithAnUnwritableJsonWritesNoPly) {
  const std::string out = (temp_dir() / "unwritten_features.ply").string();
  const std::string json = (temp_dir() / "no-such-dir" / "f.json").string();
  const CliRun r = run_cli(
      "features " + q(shared_mesh("spot_small.obj")) + " -o " + q(out) + " --json " + q(json),
      true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ConvertOntoASymlinkWritesThroughIt) {
  const fs::path dir = temp_dir() / "convert_symlink";
  fs::create_directories(dir / "real");
  write_temp("convert_symlink/real/mesh.ply", "old");
  fs::create_symlink("real/mesh.ply", dir / "link.ply");
  ASSERT_EQ(
      run_cli("convert " + q(shared_mesh("bunny.obj")) + " " + q((dir / "link.ply").string())).code,
      0);
  EXPECT_TRUE(fs::is_symlink(dir / "link.ply"));
  EXPECT_EQ(run_cli("check " + q((dir / "real" / "mesh.ply").string())).code, 0);
  // A FIFO where the output goes is refused before reading (rename would replace it).
  const std::string fifo = (dir / "out_pipe.ply").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliRun r = run_cli("convert " + q(shared_mesh("bunny.obj")) + " " + q(fifo), true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("FIFO"), std::string::npos) << r.out;
}

#ifdef SPHEREMORPH_ASSIMP_DIR
// Every OBJ/OFF/PLY/STL file of Debian's assimp test corpus (valid and invalid ones) is read or
// refused with a clear error: the exit code is 0, 1 or 2, never a crash, a hang or a code > 2.
TEST(Cli, AssimpCorpusNeverCrashes) {
  int files = 0, usable = 0, unusable = 0, unreadable = 0;
  for (const auto& e : fs::recursive_directory_iterator(SPHEREMORPH_ASSIMP_DIR)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") continue;
    ++files;
    CliRun r = run_cli("check " + q(e.path().string()), true);
    EXPECT_TRUE(r.code == 0 || r.code == 1 || r.code == 2) << e.path() << " exit " << r.code << "\n"
                                                           << r.out;
    if (r.code == 2) {
      EXPECT_NE(r.out.find("spheremorph: error: "), std::string::npos) << e.path() << "\n" << r.out;
    }
    usable += r.code == 0;
    unusable += r.code == 1;
    unreadable += r.code == 2;
  }
  EXPECT_GE(files, 40);
  EXPECT_EQ(files, usable + unusable + unreadable);
  std::printf("assimp corpus: %d files: %d usable, %d not usable, %d unreadable\n", files, usable,
              unusable, unreadable);
}
#endif

// capsule.obj is not usable as read (zero-area faces, open seam) but the lossless fixes alone make
// it usable: welding closes the seam and turns the slivers into faces that repeat an index, which
// are dropped. check says both; repair with no flags writes the fixed mesh.
TEST(Cli, UsableOnlyAfterTheLosslessFixes) {
  CliRun c = run_cli("check --json " + q(shared_mesh("capsule.obj")));
  EXPECT_EQ(c.code, 1);
  auto j = nlohmann::json::parse(c.out);
  EXPECT_FALSE(j["usable"].get<bool>());
  EXPECT_TRUE(j["usable_after_fixes"].get<bool>());
  EXPECT_FALSE(j["errors"].empty());
  const std::string out = (temp_dir() / "capsule_fixed.ply").string();
  EXPECT_EQ(run_cli("repair " + q(shared_mesh("capsule.obj")) + " -o " + q(out)).code, 0);
  EXPECT_EQ(run_cli("check " + q(out)).code, 0);
}
