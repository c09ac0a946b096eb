// bench_sphere_map: the paper's Tables 1 and 2 redone: sphere maps of shared meshes at several
// sizes with each initial map (laplace, thermal, tutte, progressive, and the default auto: the
// first of its fallback order that certifies, named in the note), against a baseline timed in
// the same run, the paper's own figures and the Choi anchors of issue 3, and the targets.
//
// The baseline is one sparse Cholesky factorisation and solve (Eigen::SimplicialLDLT, AMD
// ordering) of the cotangent Laplacian of the same mesh, with a small diagonal shift so that it
// is definite: the cost of one linear solve, the unit of most sphere-map methods (Choi's linear
// conformal map is a few of them). The ratio column is seconds / baseline seconds, which carries
// over between machines better than seconds do.
//
// Sizes: the shared meshes from 829 to 48,485 vertices, and levels of detail made with
// subdivide_midpoint (planar 1-to-4 splits, so genus 0 and the shape are kept): cat subdivided
// twice (~127k vertices, for the 134k head bust of the anchors) and armadillo three times
// (~933k vertices, for the million-vertex target).
//
// Usage: bench_sphere_map [--quick] [--max-vertices N] [--init NAME] [--meshes DIR]
//   --quick           only meshes of at most 15,000 vertices
//   --max-vertices N  only meshes of at most N vertices
//   --init NAME       only this initial map (auto, laplace, thermal, tutte or progressive)
//   --model LABEL     only this model, as labelled in the table (e.g. "cat x2"); repeatable
//   --meshes DIR      the folder of the shared meshes (default: the configured shared folder)
// Above 150,000 vertices only the default initial map (auto) runs, which the targets use.
// Times: std::chrono::steady_clock, best of 3 runs below 20,000 vertices, one run above. It is
// a benchmark, not a test: it exits 0 whatever the figures, 2 on a bad command line.
#include "spheremorph/sphere/sphere_map.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "baseline.h"
#include "common.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"

#ifndef SPHEREMORPH_SHARED_DIR
#define SPHEREMORPH_SHARED_DIR "../shared"
#endif

namespace {

using namespace spheremorph;
using bench::baseline_seconds;
using bench::Clock;
using bench::seconds_since;

constexpr std::int64_t kQuickMaxVertices = 15000;
constexpr std::int64_t kBestOf3Below = 20000;
constexpr std::int64_t kPaperInitsUpTo = 150000;  // above: only the default init

using bench::Model;

// In order of size.
const Model kModels[] = {
    {"spot_small", "spot_small.obj", 0},
    {"fish", "fish.obj", 0},
    {"goathead", "goathead.obj", 0},
    {"spot", "spot.obj", 0},
    {"bunny", "bunny.obj", 0},
    {"armadillo", "armadillo.obj", 0},
    {"horse", "horse.ply", 0},
    {"cat x2", "cat.obj", 2},
    {"armadillo x3", "armadillo.obj", 3},
};

struct Row {
  std::string model, method;
  std::int64_t vertices = 0, faces = 0, constraints = 0;
  bool ran = false;      ///< false: skipped
  bool failed = false;   ///< map_to_sphere threw
  std::string note;      ///< the failure, or why skipped
  SphereMapStats stats;  ///< of the best run
  SphereCertificate certificate;
  DistortionStats distortion;  ///< of the best run
  double seconds = 0, baseline = 0;
};

Row run_map(const std::string& label, const Mesh& mesh, SphereInit init, double baseline) {
  Row row;
  row.model = label;
  row.method = sphere_init_name(init);
  row.vertices = mesh.V.rows();
  row.faces = mesh.F.rows();
  row.constraints = row.vertices + 3 * row.faces;
  row.baseline = baseline;
  // The paper's initialisers are its slow baselines (laplace smoothing can run its 20,000
  // iterations and fail) and tutte's crowded start needs hundreds of sweeps; above the limit
  // only the default (the targets' init) runs.
  if (init != SphereMapOptions{}.init && row.vertices > kPaperInitsUpTo) {
    row.note = "skipped: only the default runs above " + std::to_string(kPaperInitsUpTo) +
               " vertices (the others take minutes there)";
    return row;
  }
  row.ran = true;
  SphereMapOptions options;
  options.init = init;
  // The paper's tables and issue 3's targets are the paper objective's (the default since issue
  // 10, equiareal, has its own table: bench_equiareal).
  options.objective = SphereObjective::Paper;
  const int runs = row.vertices < kBestOf3Below ? 3 : 1;
  row.seconds = 1e300;
  for (int r = 0; r < runs; ++r) {
    const Clock::time_point t0 = Clock::now();
    try {
      SphereMap map = map_to_sphere(mesh, options);
      const double s = seconds_since(t0);
      if (s < row.seconds) {
        row.seconds = s;
        row.stats = map.stats;
        row.certificate = map.certificate;
        row.distortion = map.distortion;
      }
    } catch (const Error& e) {
      // A failure is deterministic: once is enough.
      row.seconds = seconds_since(t0);
      row.failed = true;
      row.note = std::string(error_code_name(e.code())) + ": " + e.message();
      return row;
    }
  }
  if (init == SphereInit::Auto) {  // which initialiser served, after which failures
    row.note = std::string("init ") + sphere_init_name(row.stats.init_used);
    for (const SphereInitFailure& f : row.stats.init_failures) {
      row.note += std::string(" after ") + sphere_init_name(f.init) + " " + error_code_name(f.code);
    }
  }
  return row;
}

void print_header() {
  std::printf("%-13s %-8s %8s %8s %9s %7s %6s %9s %8s %8s %8s %5s %7s %9s %9s  %s\n", "model",
              "method", "#vertices", "#faces", "#constr", "init_it", "#iter", "seconds", "init_s",
              "opt_s", "ratio", "cert", "flipped", "min_area", "objective", "note");
}

void print_row(const Row& r) {
  if (!r.ran) {
    std::printf("%-13s %-8s %8lld %8lld %9lld %7s %6s %9s %8s %8s %8s %5s %7s %9s %9s  %s\n",
                r.model.c_str(), r.method.c_str(), static_cast<long long>(r.vertices),
                static_cast<long long>(r.faces), static_cast<long long>(r.constraints), "-", "-",
                "-", "-", "-", "-", "-", "-", "-", "-", r.note.c_str());
    return;
  }
  char ratio[32] = "-";
  if (r.baseline > 0) std::snprintf(ratio, sizeof ratio, "%.1f", r.seconds / r.baseline);
  if (r.failed) {
    std::printf("%-13s %-8s %8lld %8lld %9lld %7s %6s %9.3f %8s %8s %8s %5s %7s %9s %9s  %s\n",
                r.model.c_str(), r.method.c_str(), static_cast<long long>(r.vertices),
                static_cast<long long>(r.faces), static_cast<long long>(r.constraints), "-", "-",
                r.seconds, "-", "-", ratio, "no", "-", "-", "-", r.note.c_str());
    return;
  }
  std::printf(
      "%-13s %-8s %8lld %8lld %9lld %7d %6d %9.3f %8.3f %8.3f %8s %5s %7lld %9.2e %9.6f  %s\n",
      r.model.c_str(), r.method.c_str(), static_cast<long long>(r.vertices),
      static_cast<long long>(r.faces), static_cast<long long>(r.constraints),
      r.stats.init_iterations, r.stats.iterations, r.seconds, r.stats.seconds_init,
      r.stats.seconds_optimise, ratio, r.certificate.certified ? "yes" : "NO",
      static_cast<long long>(r.certificate.flipped_faces), r.certificate.min_face_area_ratio,
      r.stats.objective_final, (r.note + (r.stats.converged ? "" : " (iteration cap)")).c_str());
}

/// The distortion of every map that was made, with the figures of ../shared/tools/sphere_check.py
/// (per face: median and 99th percentile of |log2 area ratio|, the shares of faces under 1% and
/// 10% of their share, the smallest ratio, the chord-triangle angle error).
void print_distortion(const std::vector<Row>& rows) {
  std::printf(
      "\nDistortion of each map (ratio: a face's share of the sphere over its share of the "
      "surface)\n%-13s %-12s %9s %8s %8s %8s %8s %10s %9s\n",
      "model", "method", "#vertices", "med|lg2|", "p99|lg2|", "<1%", "<10%", "min ratio",
      "angle deg");
  for (const Row& r : rows) {
    if (!r.ran || r.failed) continue;
    const DistortionStats& d = r.distortion;
    std::printf("%-13s %-12s %9lld %8.3f %8.3f %7.2f%% %7.2f%% %10.2e %9.1f\n", r.model.c_str(),
                r.method.c_str(), static_cast<long long>(r.vertices), d.area_log2_median_abs,
                d.area_log2_p99_abs, 100 * d.faces_under_1pct, 100 * d.faces_under_10pct,
                d.area_ratio_min, d.chord_angle_error_mean_deg);
  }
}

void print_paper_tables() {
  struct PaperRow {
    const char* model;
    const char* method;
    int vertices, faces, constraints, iterations;
    double seconds;
  };
  const PaperRow table1[] = {
      {"Monkey", "Laplace", 429, 854, 2991, 36, 10.9},
      {"Monkey", "Thermal", 429, 854, 2991, 78, 22.6},
      {"Bunny(Lod1)", "Laplace", 440, 876, 3068, 94, 24.3},
      {"Bunny(Lod1)", "Thermal", 440, 876, 3068, 165, 52.0},
      {"Frog(Lod1)", "Laplace", 1964, 3924, 13736, 70, 422.2},
      {"Frog(Lod1)", "Thermal", 1964, 3924, 13736, 152, 895.8},
  };
  const PaperRow table2[] = {
      {"Monkey(Lod1)", "Laplace", 429, 854, 2991, 36, 10.9},
      {"Monkey(Lod1)", "Thermal", 429, 854, 2991, 78, 22.6},
      {"Monkey(Lod2)", "Laplace", 703, 1402, 4909, 26, 21.3},
      {"Monkey(Lod2)", "Thermal", 703, 1402, 4909, 70, 54.8},
      {"Monkey(Lod3)", "Laplace", 1404, 2804, 9816, 49, 151.3},
      {"Monkey(Lod3)", "Thermal", 1404, 2804, 9816, 91, 271.3},
      {"Monkey(Lod4)", "Laplace", 2807, 5610, 19637, 79, 934.0},
      {"Monkey(Lod4)", "Thermal", 2807, 5610, 19637, 136, 1578.6},
  };
  const auto print = [](const char* title, const PaperRow* rows, std::size_t n) {
    std::printf("\n%s\n%-13s %-8s %9s %8s %9s %6s %9s\n", title, "model", "method", "#vertices",
                "#faces", "#constr", "#iter", "seconds");
    for (std::size_t i = 0; i < n; ++i) {
      const PaperRow& r = rows[i];
      std::printf("%-13s %-8s %9d %8d %9d %6d %9.1f\n", r.model, r.method, r.vertices, r.faces,
                  r.constraints, r.iterations, r.seconds);
    }
  };
  std::printf(
      "\nThe paper (Athanasiadis et al., SAC 2010; Pentium Q6600 2.4 GHz; time = initial map + "
      "optimisation):");
  print("Table 1: different models", table1, std::size(table1));
  print("Table 2: one model at different levels of detail", table2, std::size(table2));
}

/// The row of the default initialiser for a model, if it ran and succeeded.
const Row* default_row(const std::vector<Row>& rows, const std::string& model) {
  const std::string method = sphere_init_name(SphereMapOptions{}.init);
  for (const Row& r : rows) {
    if (r.model == model && r.method == method && r.ran) return &r;
  }
  return nullptr;
}

void print_anchors(const std::vector<Row>& rows) {
  std::printf(
      "\nChoi's linear spherical conformal map (Octave, 2 cores; issue 3) against ours (init "
      "%s):\n",
      sphere_init_name(SphereMapOptions{}.init));
  std::printf("%-19s %9s %-13s %9s %9s %9s %7s  %s\n", "anchor", "Choi s", "ours", "#vertices",
              "ours s", "ours/Choi", "flipped", "note");
  for (const bench::ChoiAnchor& a : bench::kChoiAnchors) {
    const Row* r = default_row(rows, a.model);
    if (!r) {
      std::printf("%-19s %9.3f %-13s %9s %9s %9s %7s  %s\n", a.what, a.seconds, a.model, "-",
                  "not run", "-", "-", a.note);
    } else if (r->failed) {
      std::printf("%-19s %9.3f %-13s %9lld %9s %9s %7s  %s (%s)\n", a.what, a.seconds, a.model,
                  static_cast<long long>(r->vertices), "failed", "-", "-", a.note, r->note.c_str());
    } else {
      std::printf("%-19s %9.3f %-13s %9lld %9.3f %9.3f %7lld  %s\n", a.what, a.seconds, a.model,
                  static_cast<long long>(r->vertices), r->seconds, r->seconds / a.seconds,
                  static_cast<long long>(r->certificate.flipped_faces), a.note);
    }
  }
  const Row* spot = default_row(rows, "spot");
  if (spot && !spot->failed) {
    std::printf(
        "The paper: 2807 v (Monkey Lod4, Laplace) in 934 s; ours: spot %lld v in %.3f s, "
        "%.0f x faster (different machines)\n",
        static_cast<long long>(spot->vertices), spot->seconds, 934.0 / spot->seconds);
  }
}

void print_targets(const std::vector<Row>& rows) {
  std::printf("\nTargets of issue 3 (init %s):\n", sphere_init_name(SphereMapOptions{}.init));
  struct Target {
    const char* what;
    const char* model;
    double limit;
    bool zero_flips;
  };
  const Target targets[] = {
      {"<= 0.09 s at ~2.8k vertices (spot 2930)", "spot", 0.09, false},
      {"<= half of Choi at 48k (horse, 0.65 s), zero flips", "horse", 1.30 / 2, true},
      {"<= half of Choi at 134k (cat x2, 2.275 s), zero flips", "cat x2", 4.55 / 2, true},
      {"1M vertices (armadillo x3) <= 60 s", "armadillo x3", 60, false},
  };
  for (const Target& t : targets) {
    const Row* r = default_row(rows, t.model);
    const char* verdict = "NOT RUN";
    char detail[128] = "";
    if (r && r->failed) {
      verdict = "FAIL";
      std::snprintf(detail, sizeof detail, "(%s)", r->note.c_str());
    } else if (r) {
      const bool ok = r->certificate.certified && r->seconds <= t.limit &&
                      (!t.zero_flips || r->certificate.flipped_faces == 0);
      verdict = ok ? "PASS" : "FAIL";
      std::snprintf(detail, sizeof detail, "(%.3f s, %lld flipped, %s)", r->seconds,
                    static_cast<long long>(r->certificate.flipped_faces),
                    r->certificate.certified ? "certified" : "NOT certified");
    }
    std::printf("  %-56s %-7s %s\n", t.what, verdict, detail);
  }
  // Every mesh of the bench certified with the default settings.
  int ran = 0, certified = 0;
  std::string failing;
  const std::string method = sphere_init_name(SphereMapOptions{}.init);
  for (const Row& r : rows) {
    if (r.method != method || !r.ran) continue;
    ++ran;
    if (!r.failed && r.certificate.certified) {
      ++certified;
    } else {
      failing += " " + r.model;
    }
  }
  std::printf("  %-56s %-7s (%d of %d certified%s%s)\n", "every mesh above certified (default)",
              ran > 0 && certified == ran ? "PASS" : (ran == 0 ? "NOT RUN" : "FAIL"), certified,
              ran, failing.empty() ? "" : "; failed:", failing.c_str());
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_sphere_map [--quick] [--max-vertices N] [--init "
               "auto|laplace|thermal|tutte|progressive]"
               " [--model LABEL]... [--meshes DIR]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t max_vertices = -1;
  bool quick = false;
  std::optional<SphereInit> only_init;
  std::vector<std::string> only_models;
  std::string meshes = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--max-vertices" && i + 1 < argc) {
      max_vertices = std::atoll(argv[++i]);
      if (max_vertices <= 0) return usage();
    } else if (a == "--init" && i + 1 < argc) {
      only_init = parse_sphere_init(argv[++i]);
      if (!only_init) return usage();
    } else if (a == "--model" && i + 1 < argc) {
      only_models.push_back(argv[++i]);
    } else if (a == "--meshes" && i + 1 < argc) {
      meshes = argv[++i];
    } else {
      return usage();
    }
  }
  if (quick) {
    max_vertices = max_vertices > 0 ? std::min(max_vertices, kQuickMaxVertices) : kQuickMaxVertices;
  }
  bench::print_banner("bench_sphere_map", "meshes from " + meshes);
  std::printf(
      "seconds: map_to_sphere with the paper objective (normalise + init + optimise + certify), "
      "best of 3 below %lld vertices;\nratio: seconds / baseline, baseline = one SimplicialLDLT "
      "factorisation + solve "
      "of "
      "the cotangent Laplacian (shifted by 1e-8 x mean diagonal) of the same mesh.\n\n",
      static_cast<long long>(kBestOf3Below));
  print_header();
  std::fflush(stdout);

  const SphereInit inits[] = {SphereInit::Laplace, SphereInit::Thermal, SphereInit::Tutte,
                              SphereInit::Progressive, SphereInit::Auto};
  std::vector<Row> rows;
  for (const Model& m : kModels) {
    if (!only_models.empty() &&
        std::find(only_models.begin(), only_models.end(), m.label) == only_models.end()) {
      continue;
    }
    Mesh mesh;
    try {
      const Mesh base = prepare_usable_mesh(read_soup(meshes + "/" + m.file));
      const std::int64_t v = bench::subdivided_vertices(base.V.rows(), base.F.rows(), m.levels);
      if (max_vertices > 0 && v > max_vertices) {
        std::printf("%-13s skipped: %lld vertices > %lld\n", m.label, static_cast<long long>(v),
                    static_cast<long long>(max_vertices));
        continue;
      }
      mesh = subdivide_midpoint(base, m.levels);
    } catch (const Error& e) {
      std::printf("%-13s cannot be loaded: %s\n", m.label, e.what());
      continue;
    }
    const int runs = mesh.V.rows() < kBestOf3Below ? 3 : 1;
    std::fprintf(stderr, "[%s: %lld vertices] baseline...\n", m.label,
                 static_cast<long long>(mesh.V.rows()));
    const double baseline = baseline_seconds(mesh, runs);
    std::printf("%-13s baseline (LDLT of the cotangent Laplacian): %.4f s\n", m.label, baseline);
    for (SphereInit init : inits) {
      if (only_init && init != *only_init) continue;
      std::fprintf(stderr, "[%s: %lld vertices] %s...\n", m.label,
                   static_cast<long long>(mesh.V.rows()), sphere_init_name(init));
      rows.push_back(run_map(m.label, mesh, init, baseline));
      print_row(rows.back());
      std::fflush(stdout);
    }
  }

  print_distortion(rows);
  print_paper_tables();
  print_anchors(rows);
  print_targets(rows);
  return 0;
}
