// bench_equiareal: issue 10's table: on every usable shared mesh, the sphere map of each objective
// (paper, area, equiareal) from the default initial map, its distortion as
// ../shared/tools/sphere_check.py measures it, its time against a baseline timed in the same run
// (one sparse Cholesky solve of the mesh's cotangent Laplacian, bench/baseline.h) and against
// Choi's times (the anchors of issue 3), and the targets for the equiareal maps:
// certified, median |log2 area ratio| <= 0.2, no face under 1% of its share, a mean angle error
// no worse than the area objective's, at most Choi's time and at most 4 baselines.
//
// The shared meshes, then cat subdivided twice (127k vertices, Choi's 134k anchor; --quick and
// --max-vertices below it leave it out).
//
// Usage: bench_equiareal [--quick] [--max-vertices N] [--model FILE]... [--iterations N]
//                        [--meshes DIR]
//   --quick           only meshes of at most 15,000 vertices
//   --max-vertices N  only meshes of at most N vertices
//   --model FILE      only this shared mesh (e.g. horse.ply, or "cat x2"); repeatable
//   --iterations N    the equiareal objective's iteration cap (default: its default, 300)
//   --meshes DIR      the folder of the shared meshes (default: the configured shared folder)
// One run per map (the maps take seconds, not milliseconds). It is a benchmark, not a test: it
// exits 0 whatever the figures, 2 on a bad command line.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "baseline.h"
#include "common.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/sphere_map.h"

#ifndef SPHEREMORPH_SHARED_DIR
#define SPHEREMORPH_SHARED_DIR "../shared"
#endif

namespace {

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;

constexpr std::int64_t kQuickMaxVertices = 15000;
constexpr double kMedianTarget = 0.2;
constexpr double kBaselinesTarget = 4;

// The usable meshes of ../shared/meshes, in order of size, then cat subdivided twice (127k
// vertices: the stand-in for the 134k head bust of Choi's anchors, as in bench_sphere_map).
using bench::Model;
const Model kMeshes[] = {
    {"spot_small.obj", "spot_small.obj", 0},
    {"fish.obj", "fish.obj", 0},
    {"bunny_small.obj", "bunny_small.obj", 0},
    {"goathead.obj", "goathead.obj", 0},
    {"spot.obj", "spot.obj", 0},
    {"spot_quads.obj", "spot_quads.obj", 0},
    {"wingnut.obj", "wingnut.obj", 0},
    {"bunny.obj", "bunny.obj", 0},
    {"penguin.obj", "penguin.obj", 0},
    {"max_planck.obj", "max_planck.obj", 0},
    {"fandisk.obj", "fandisk.obj", 0},
    {"human_man.obj", "human_man.obj", 0},
    {"human_woman.obj", "human_woman.obj", 0},
    {"cat.obj", "cat.obj", 0},
    {"hand.obj", "hand.obj", 0},
    {"plane.obj", "plane.obj", 0},
    {"armadillo.obj", "armadillo.obj", 0},
    {"horse.ply", "horse.ply", 0},
    {"cat x2", "cat.obj", 2},
};

struct Run {
  bool failed = false;
  std::string note;
  double seconds = 0;
  int iterations = 0;
  bool certified = false;
  DistortionStats d;
};

Run run(const Mesh& mesh, SphereObjective objective, int iterations) {
  SphereMapOptions options;
  options.objective = objective;
  if (objective == SphereObjective::Equiareal && iterations > 0)
    options.optimise.max_iterations = iterations;
  Run r;
  const Clock::time_point t0 = Clock::now();
  try {
    const SphereMap map = map_to_sphere(mesh, options);
    r.seconds = seconds_since(t0);
    r.iterations = map.stats.iterations;
    r.certified = map.certificate.certified;
    r.d = map.distortion;
  } catch (const Error& e) {
    r.seconds = seconds_since(t0);
    r.failed = true;
    r.note = std::string(error_code_name(e.code())) + ": " + e.message();
  }
  return r;
}

void print_row(const std::string& file, std::int64_t vertices, const char* objective, const Run& r,
               double baseline) {
  if (r.failed) {
    std::printf("%-16s %8lld %-10s %8.2f  FAILED %s\n", file.c_str(),
                static_cast<long long>(vertices), objective, r.seconds, r.note.c_str());
    return;
  }
  const DistortionStats& d = r.d;
  std::printf("%-16s %8lld %-10s %8.2f %8.1f %5d %4s %8.3f %8.3f %7.2f%% %7.2f%% %10.2e %7.1f\n",
              file.c_str(), static_cast<long long>(vertices), objective, r.seconds,
              baseline > 0 ? r.seconds / baseline : -1.0, r.iterations, r.certified ? "yes" : "NO",
              d.area_log2_median_abs, d.area_log2_p99_abs, 100 * d.faces_under_1pct,
              100 * d.faces_under_10pct, d.area_ratio_min, d.chord_angle_error_mean_deg);
}

struct Verdict {
  std::string file;
  bool quality = false, angle = false, choi = false, baselines = false;
  bool has_choi = false;
  Run equiareal, area;
  double baseline = 0;
};

const char* mark(bool ok) { return ok ? "PASS" : "FAIL"; }

int usage() {
  std::fprintf(stderr,
               "usage: bench_equiareal [--quick] [--max-vertices N] [--model FILE]... "
               "[--iterations N] [--meshes DIR]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t max_vertices = -1;
  int iterations = 0;
  std::vector<std::string> only;
  std::string meshes = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      max_vertices =
          max_vertices > 0 ? std::min(max_vertices, kQuickMaxVertices) : kQuickMaxVertices;
    } else if (a == "--max-vertices" && i + 1 < argc) {
      max_vertices = std::atoll(argv[++i]);
      if (max_vertices <= 0) return usage();
    } else if (a == "--iterations" && i + 1 < argc) {
      iterations = std::atoi(argv[++i]);
      if (iterations <= 0) return usage();
    } else if (a == "--model" && i + 1 < argc) {
      only.push_back(argv[++i]);
    } else if (a == "--meshes" && i + 1 < argc) {
      meshes = argv[++i];
    } else {
      return usage();
    }
  }
  bench::print_banner("bench_equiareal", "meshes from " + meshes);
  std::printf(
      "Each map: map_to_sphere from the default initial map (%s), one run. baselines: seconds "
      "over one\nSimplicialLDLT factorisation + solve of the cotangent Laplacian of the same "
      "mesh (best of 3).\nDistortion per face (ratio: its share of the sphere over its share of "
      "the surface), as sphere_check.py.\n\n",
      sphere_init_name(SphereMapOptions{}.init));
  std::printf("%-16s %8s %-10s %8s %8s %5s %4s %8s %8s %8s %8s %10s %7s\n", "mesh", "#vertices",
              "objective", "seconds", "baselns", "#iter", "cert", "med|lg2|", "p99|lg2|", "<1%",
              "<10%", "min ratio", "angle");
  std::vector<Verdict> verdicts;
  for (const Model& model : kMeshes) {
    const char* file = model.label;
    if (!only.empty() && std::find(only.begin(), only.end(), file) == only.end()) continue;
    Mesh mesh;
    try {
      mesh = prepare_usable_mesh(read_soup(meshes + "/" + model.file));
    } catch (const Error& e) {
      std::printf("%-16s cannot be loaded: %s\n", file, e.what());
      continue;
    }
    const std::int64_t vertices =
        model.levels == 0 ? mesh.V.rows()
                          : bench::subdivided_vertices(mesh.V.rows(), mesh.F.rows(), model.levels);
    if (max_vertices > 0 && vertices > max_vertices) continue;
    if (model.levels > 0) mesh = subdivide_midpoint(mesh, model.levels);
    const double baseline = bench::baseline_seconds(mesh, 3);
    Verdict v;
    v.file = file;
    v.baseline = baseline;
    for (const SphereObjective objective :
         {SphereObjective::Paper, SphereObjective::Area, SphereObjective::Equiareal}) {
      std::fprintf(stderr, "[%s: %lld vertices] %s...\n", file,
                   static_cast<long long>(mesh.V.rows()), sphere_objective_name(objective));
      const Run r = run(mesh, objective, iterations);
      print_row(file, mesh.V.rows(), sphere_objective_name(objective), r, baseline);
      std::fflush(stdout);
      if (objective == SphereObjective::Area) v.area = r;
      if (objective == SphereObjective::Equiareal) v.equiareal = r;
    }
    const Run& e = v.equiareal;
    v.quality = !e.failed && e.certified && e.d.area_log2_median_abs <= kMedianTarget &&
                e.d.faces_under_1pct == 0;
    v.angle = !e.failed && !v.area.failed &&
              e.d.chord_angle_error_mean_deg <= v.area.d.chord_angle_error_mean_deg;
    const double choi = model.levels == 0 ? bench::choi_seconds(model.file)
                                          : bench::choi_seconds_of_model(model.label);
    v.has_choi = choi > 0;
    v.choi = !e.failed && choi > 0 && e.seconds <= choi;
    v.baselines = !e.failed && baseline > 0 && e.seconds <= kBaselinesTarget * baseline;
    verdicts.push_back(v);
    std::printf("\n");
  }

  std::printf(
      "Targets of issue 10 for the equiareal maps: quality = certified, median |log2| <= %.1f "
      "and no face under 1%%;\nangle = mean angle error <= the area objective's; speed: <= "
      "Choi's time (where known), <= %.0f baselines\n",
      kMedianTarget, kBaselinesTarget);
  std::printf("%-16s %-8s %-8s %-12s %-12s  %s\n", "mesh", "quality", "angle", "<= Choi",
              "<= 4 basel.", "figures");
  int quality = 0, angle = 0, speed = 0;
  for (const Verdict& v : verdicts) {
    const Run& e = v.equiareal;
    quality += v.quality;
    angle += v.angle;
    speed += v.baselines;
    std::printf(
        "%-16s %-8s %-8s %-12s %-12s  median %.3f, <1%% %.2f%%, angle %.1f (area %.1f), "
        "%.2f s = %.0f baselines\n",
        v.file.c_str(), mark(v.quality), mark(v.angle), v.has_choi ? mark(v.choi) : "-",
        mark(v.baselines), e.d.area_log2_median_abs, 100 * e.d.faces_under_1pct,
        e.d.chord_angle_error_mean_deg, v.area.d.chord_angle_error_mean_deg, e.seconds,
        v.baseline > 0 ? e.seconds / v.baseline : -1.0);
  }
  const auto n = static_cast<int>(verdicts.size());
  std::printf("quality on %d of %d meshes, angle on %d of %d, <= 4 baselines on %d of %d\n",
              quality, n, angle, n, speed, n);
  return 0;
}
