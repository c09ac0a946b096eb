// bench_morph: the whole `spheremorph morph` command, as a user runs it, on pairs from the
// paper's sizes up to a million vertices each (issue 14, item 6: the scale check).
//
// Each row runs the command once (a process of its own, all threads, the default sphere map and
// interpolation) with --report, and reads from the report: the merged faces, the seconds of each
// stage, and the process's peak resident memory (the report's `memory.total`). Targets:
//   - the whole command's peak memory <= 1 KiB per merged face (every row; the program and its
//     libraries, about 6 MB, count too, which weighs on the smallest pair);
//   - on the 1M + 1M pair (armadillo subdivided 3 times, 933k vertices, and fish 5 times, 967k):
//     each sphere map <= 120 s (issue 10), the overlay <= 30 s (as bench_overlay's 1M + 1M row),
//     the feature stage (`--features auto`, the default) <= 1 s per 10k vertices of the larger
//     mesh (issue 11's 1 s for a 10k-vertex mesh, scaled: 96.6 s here), and the concavity
//     intensity (hull + distances, `spheremorph features`) <= 0.5 s at 1M vertices (issue 11),
//     measured on the armadillo's side.
// The large meshes are written once as binary PLY under the system temp folder.
// The history of the 1M + 1M row is in docs/limits.md: with --features auto it did not finish in
// 25 minutes on 2026-12-23, and took 1148 s on 2026-12-24, 244 s on 2026-12-25.
//
// usage: bench_morph [--quick] [--features auto|paper|off]
//   --quick      without the 1M + 1M pair (minutes less)
//   --features   the feature stage of every row (default: off for the memory rows, auto for the
//                1M + 1M pair, the command's default)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"

using namespace spheremorph;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kShared = SPHEREMORPH_SHARED_DIR "/meshes/";
const std::string kCli = SPHEREMORPH_CLI;

struct Side {
  const char* file;
  int levels;  ///< subdivide_midpoint levels (0: the shared mesh as it is)
};
struct Pair {
  Side a, b;
  bool million;  ///< the scale-check row, with the targets of the 1M + 1M pair
};

const Pair kPairs[] = {
    {{"bunny.obj", 0}, {"penguin.obj", 0}, false},
    {{"armadillo.obj", 0}, {"cat.obj", 0}, false},
    {{"horse.ply", 0}, {"armadillo.obj", 0}, false},
    {{"armadillo.obj", 3}, {"fish.obj", 5}, true},
};

/// The path of a side: the shared file, or its subdivision written once under the temp folder.
std::string side_path(const Side& s) {
  if (s.levels == 0) return kShared + s.file;
  const fs::path dir = fs::temp_directory_path() / "spheremorph-bench-morph";
  fs::create_directories(dir);
  const fs::path out =
      dir / (fs::path(s.file).stem().string() + "_x" + std::to_string(s.levels) + ".ply");
  if (!fs::exists(out)) {
    const Mesh m = subdivide_midpoint(prepare_usable_mesh(read_soup(kShared + s.file)), s.levels);
    write_mesh(out.string(), m, Format::Ply);
  }
  return out.string();
}

std::string label(const Side& s) {
  std::string l = fs::path(s.file).stem().string();
  if (s.levels > 0) l += " x" + std::to_string(s.levels);
  return l;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Runs the tool; its exit code.
int run(const std::string& args) {
  const int status = std::system((kCli + " " + args + " >/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

double seconds_of(const json& j, const char* key) {
  const json& s = j.at("seconds").at(key);
  return s.is_number() ? s.get<double>() : -1;
}

std::string cell(double seconds) {
  if (seconds < 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", seconds);
  return buf;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string features;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--features" && i + 1 < argc) {
      features = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_morph [--quick] [--features auto|paper|off]\n");
      return 4;
    }
  }
  bench::print_banner("bench_morph", "the whole morph command, one process a row");
  const fs::path dir = fs::temp_directory_path() / "spheremorph-bench-morph";
  fs::create_directories(dir);

  std::printf(
      "\n| A + B | vertices | features | merged faces | map A | map B | features s | overlay | "
      "check | export | total s | peak MiB | bytes / merged face | <= 1 KiB |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  json million_report;
  for (const Pair& p : kPairs) {
    if (p.million && quick) {
      std::printf("| %s + %s | | | | | | | | | | | | | NOT RUN (--quick) |\n", label(p.a).c_str(),
                  label(p.b).c_str());
      continue;
    }
    const std::string mode = !features.empty() ? features : p.million ? "auto" : "off";
    const std::string a = side_path(p.a), b = side_path(p.b);
    const fs::path report = dir / "report.json";
    const int code =
        run("morph " + quoted(a) + " " + quoted(b) + " -o " + quoted((dir / "out.glb").string()) +
            " --features " + mode + " --report " + quoted(report.string()) + " --quiet");
    if (code != 0) {
      std::printf("| %s + %s | | %s | morph exited %d | | | | | | | | | | FAIL |\n",
                  label(p.a).c_str(), label(p.b).c_str(), mode.c_str(), code);
      ++failures;
      continue;
    }
    const json j = json::parse(std::ifstream(report));
    const double faces = j.at("merged").at("faces").get<double>();
    const double peak = j.at("memory").at("total").get<double>();  // the peak of the whole run
    const double per_face = peak / faces;
    const bool ok = per_face <= 1024;
    failures += ok ? 0 : 1;
    std::printf(
        "| %s + %s | %lld + %lld | %s | %.0f | %s | %s | %s | %s | %s | %s | %s | %.1f | %.0f | %s "
        "|\n",
        label(p.a).c_str(), label(p.b).c_str(), j.at("vertices_a").get<long long>(),
        j.at("vertices_b").get<long long>(), mode.c_str(), faces,
        cell(seconds_of(j, "map_a")).c_str(), cell(seconds_of(j, "map_b")).c_str(),
        cell(seconds_of(j, "features")).c_str(), cell(seconds_of(j, "overlay")).c_str(),
        cell(seconds_of(j, "check")).c_str(), cell(seconds_of(j, "export")).c_str(),
        cell(seconds_of(j, "total")).c_str(), peak / (1 << 20), per_face, verdict(ok));
    std::fflush(stdout);
    if (p.million) million_report = j;
  }

  if (!million_report.is_null()) {
    // The concavity intensity of the armadillo's side on its own (`features --json`).
    const Pair& p = kPairs[3];
    const fs::path fjson = dir / "features.json";
    const int code = run("features " + quoted(side_path(p.a)) + " -o " +
                         quoted((dir / "features.ply").string()) + " --json " +
                         quoted(fjson.string()) + " --quiet");
    double concavity = -1;
    if (code == 0) {
      const json f = json::parse(std::ifstream(fjson));
      concavity =
          f.at("seconds").at("hull").get<double>() + f.at("seconds").at("concavity").get<double>();
    }
    const double map_a = seconds_of(million_report, "map_a");
    const double map_b = seconds_of(million_report, "map_b");
    const double overlay = seconds_of(million_report, "overlay");
    const double stage = seconds_of(million_report, "features");
    const double larger = std::max(million_report.at("vertices_a").get<double>(),
                                   million_report.at("vertices_b").get<double>());
    const double stage_target = larger / 1e4;  // issue 11: 1 s for a 10k-vertex mesh
    const std::string stage_mode = million_report.at("features").get<std::string>();
    const bool maps_ok = map_a >= 0 && map_a <= 120 && map_b >= 0 && map_b <= 120;
    const bool overlay_ok = overlay >= 0 && overlay <= 30;
    const bool stage_ok = stage >= 0 && stage <= stage_target && stage_mode == "auto";
    const bool concavity_ok = concavity >= 0 && concavity <= 0.5;
    failures +=
        (maps_ok ? 0 : 1) + (overlay_ok ? 0 : 1) + (stage_ok ? 0 : 1) + (concavity_ok ? 0 : 1);
    std::printf(
        "\n1M + 1M (%s + %s):\n\n| target | measured | verdict |\n|---|---|---|\n"
        "| each sphere map <= 120 s (issue 10) | %s s, %s s | %s |\n"
        "| overlay <= 30 s | %s s | %s |\n"
        "| feature stage (--features auto) <= 1 s per 10k vertices of the larger mesh (issue 11): "
        "%.1f s | %s s (--features %s) | %s |\n"
        "| concavity intensity at 1M <= 0.5 s (issue 11; hull + distances, %s) | %s s | %s |\n",
        label(p.a).c_str(), label(p.b).c_str(), cell(map_a).c_str(), cell(map_b).c_str(),
        verdict(maps_ok), cell(overlay).c_str(), verdict(overlay_ok), stage_target,
        cell(stage).c_str(), stage_mode.c_str(), verdict(stage_ok), label(p.a).c_str(),
        cell(concavity).c_str(), verdict(concavity_ok));
  }
  std::printf("\n%s\n", failures == 0 ? "all targets met" : "some targets missed (FAIL above)");
  return 0;
}
