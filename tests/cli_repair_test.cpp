// `spheremorph repair` with the repairs of docs/repair.md: --auto says what it did and what it
// could not do (also with --quiet), writes only a usable mesh, and refuses genus 1 with the
// reason; the new flags get a bow-tie quad mesh and duplicate faces through.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "helpers.h"

namespace spheremorph {
namespace {

namespace fs = std::filesystem;
using test::q;
using test::run_cli;
using test::shared_mesh;
using test::temp_dir;
using test::write_temp;

// The unit cube of quads, with a doubled bottom face (an extra copy), a top face as a bow tie of
// crossing edges (vertex 7 moved past vertex 6), and a separate tetrahedron far away.
std::string several_defects() {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 1.2 1 1\n"
         "v 10 0 0\nv 11 0 0\nv 10 1 0\nv 10 0 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 1 4 3 2\n"
         "f 9 11 10\nf 9 10 12\nf 9 12 11\nf 10 11 12\n";
}

TEST(CliRepair, AutoRepairsSeveralDefectsAndSaysWhat) {
  const std::string in = write_temp("several.obj", several_defects());
  const std::string out = (temp_dir() / "several_fixed.obj").string();
  EXPECT_EQ(run_cli("check " + q(in)).code, 1);
  const test::CliRun r = run_cli("repair " + q(in) + " -o " + q(out) + " --auto", true);
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* what : {"auto: changed the mesh by:", "remove_duplicate_faces",
                           "split_degenerate_polygons", "largest_component"}) {
    EXPECT_NE(r.out.find(what), std::string::npos) << what << "\n" << r.out;
  }
  EXPECT_EQ(run_cli("check " + q(out)).code, 0);
  // Without --auto the same file is refused, with the flags named.
  const std::string none = (temp_dir() / "several_none.obj").string();
  const test::CliRun plain = run_cli("repair " + q(in) + " -o " + q(none), true);
  EXPECT_EQ(plain.code, 1);
  EXPECT_FALSE(fs::exists(none));
}

TEST(CliRepair, AutoIsNeverSilent) {
  const std::string in = write_temp("several_quiet.obj", several_defects());
  const std::string out = (temp_dir() / "several_quiet_fixed.obj").string();
  const test::CliRun r = run_cli("--quiet repair " + q(in) + " -o " + q(out) + " --auto", true);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("fixed: dropped 1 duplicate face"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("auto: changed the mesh by:"), std::string::npos) << r.out;
}

TEST(CliRepair, AutoRefusesGenusOneWithTheReason) {
  const std::string out = (temp_dir() / "bob_fixed.obj").string();
  const test::CliRun r =
      run_cli("repair " + q(shared_mesh("bob.ply")) + " -o " + q(out) + " --auto", true);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("auto: could not make it usable: GENUS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no repair changes the genus"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliRepair, AutoRefusesAOneSidedSurfaceWithTheReason) {
  const std::string out = (temp_dir() / "moebius_fixed.obj").string();
  const test::CliRun r =
      run_cli("repair " + q(shared_mesh("moebius.obj")) + " -o " + q(out) + " --auto", true);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("NON_ORIENTABLE (a one-sided surface"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliRepair, TheNewFlagsAreAccepted) {
  const std::string in = write_temp("dup.obj", several_defects());
  const std::string out = (temp_dir() / "dup_fixed.obj").string();
  const test::CliRun r = run_cli("repair " + q(in) + " -o " + q(out) +
                                     " --remove-duplicate-faces --split-degenerate-polygons "
                                     "--largest-component",
                                 true);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(run_cli("check " + q(out)).code, 0);
}

}  // namespace
}  // namespace spheremorph
