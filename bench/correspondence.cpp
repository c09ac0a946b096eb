// bench_correspondence: issue 11's targets of the feature stage (paper §5): how well the morph of
// morph_meshes brings corresponding points together with the features off, with the paper's
// method and with the dense refinement (auto), and how long the feature stage takes. Every morph
// maps both meshes with the equiareal objective, so the three modes differ only in the feature
// stage.
//
// 1. Ground truth 1: human_man.obj -> human_woman.obj (the SMPL template: vertex i is vertex i).
//    The error of vertex i of A: where it lands at t = 1 (the PB row of the merged vertex that is
//    A's vertex i) against vertex i of B, over sqrt(area(B)); mean, median, 90th percentile (as
//    ../shared/tools/gt_error.py). Target: auto mean <= 3%.
// 2. Ground truth 2: shared meshes against partners made here (tests/bent_partner.h; the idea of
//    ../shared/tools/deform_pair.py): centred and scaled by the bounding diagonal, bent about the
//    middle principal axis (as deform_pair.py) by an angle growing
//    linearly along the major axis up to the row's bend angle, stretched by 15% along the minor
//    axis, two soft gaussian bulges, a random rotation, scale 1.7 and translation, then one level
//    of midpoint subdivision (the connectivity differs; the first n vertices keep their
//    identity). Each mesh has a fixed seed for std::mt19937_64, turned into numbers without the
//    library's distributions, so every run and every standard library makes the same partner.
//    The error over the first n vertices, as in 1. Target: auto mean <= 2% on every pair.
// 3. Similar pairs without ground truth (paper, auto): the sparse pairs of the feature stage, the
//    angle left between sparse-paired points on the sphere after the last remap (mean, max; with
//    auto that remap also pulls the refinement's proximity pairs, left out here), and the travel
//    miss: where vertex a of A lands at t = 1 against B's vertex b, over sqrt(area(B)), mean over
//    the sparse pairs (a, b), with the features on and, for the same pairs, off. No target.
// 4. Time: detect_features on each mesh of the human pair (6,890 vertices each) against 1 s; the
//    feature stage of the auto morph of that pair (MorphResult::seconds.features: detection of
//    both, matching, remap, refinement) against 1 s; the whole auto morph (the morph_meshes call)
//    against 3 s; concavity_intensity of armadillo.obj subdivided three times (933k vertices)
//    against 0.5 s. The auto morph of table 1 is reused when table 1 ran.
//
// Usage: bench_correspondence [--quick] [--table N]... [--meshes DIR] [--partners DIR]
//   --quick        two pairs in table 2, one in table 3, no million-vertex concavity (a few
//                  minutes on 2 cores instead of 10+)
//   --table N      only table N (1 to 4); repeatable
//   --meshes DIR   the folder of the shared meshes (default: the configured shared folder)
//   --partners DIR also write table 2's partners there (partner_FILE.obj), for gt_error.py --n
// One run per figure (a morph takes seconds to tens of seconds). It is a benchmark, not a test: it
// exits 0 whatever the figures, 2 on a bad command line.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bent_partner.h"
#include "common.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/features/features.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/overlay/merged_mesh.h"
#include "spheremorph/prepare/repair.h"

#ifndef SPHEREMORPH_SHARED_DIR
#define SPHEREMORPH_SHARED_DIR "../shared"
#endif

namespace {

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;

constexpr double kGroundTruth1Target = 0.03;  // mean error over sqrt(area(B)), auto
constexpr double kGroundTruth2Target = 0.02;
constexpr double kFeatureSecondsTarget = 1;
constexpr double kMorphSecondsTarget = 3;
constexpr double kConcavitySecondsTarget = 0.5;
constexpr double kDegrees = 180 / std::numbers::pi;

constexpr FeatureMode kModes[] = {FeatureMode::Off, FeatureMode::Paper, FeatureMode::Auto};

/// A partner of table 2: the mesh, its seed and its bend angle.
struct Deformation {
  const char* file;
  std::uint64_t seed;
  double bend_deg;
};

// In order of size; --quick takes the first two.
const Deformation kDeformations[] = {
    {"bunny_small.obj", 11, 50}, {"spot.obj", 12, 40}, {"penguin.obj", 13, 70},
    {"max_planck.obj", 14, 30},  {"hand.obj", 15, 60},
};

struct SimilarPair {
  const char* a;
  const char* b;
};

// --quick takes the first.
const SimilarPair kSimilarPairs[] = {
    {"spot.obj", "penguin.obj"},
    {"max_planck.obj", "goathead.obj"},
    {"spot.obj", "cat.obj"},
};

/// The command line.
struct Settings {
  bool quick = false;
  std::vector<int> tables;  ///< empty: all
  std::string meshes = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  std::string partners;  ///< where table 2 writes its partners ("": nowhere)
};

/// One row of the summary: a target and what was measured against it.
struct Verdict {
  std::string what;
  std::string figure;
  bool pass = false;
};

const char* mark(bool ok) { return ok ? "PASS" : "FAIL"; }

std::string format(const char* fmt, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, x);
  return buffer;
}

std::string describe(const Error& e) {
  std::string s = error_code_name(e.code());
  if (e.stage() != Stage::None) s += std::string(" (") + stage_name(e.stage()) + ")";
  return s + ": " + e.message();
}

Mesh load(const std::string& meshes, const std::string& file) {
  return prepare_usable_mesh(read_soup(meshes + "/" + file));
}

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d p0 = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d p1 = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d p2 = mesh.V.row(mesh.F(f, 2));
    area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return area;
}

// ---- where A's vertices land, and the errors ----

/// Row i: where vertex i of A lands at t = 1 (the PB row of the merged vertex of origin VertexA or
/// VertexAB whose source(v, 0) is i); NaN where no merged vertex is A's vertex i (never expected).
Eigen::MatrixX3d landing_of_a(const MergedMesh& merged, Eigen::Index vertices_a) {
  Eigen::MatrixX3d landing =
      Eigen::MatrixX3d::Constant(vertices_a, 3, std::numeric_limits<double>::quiet_NaN());
  for (std::int64_t v = 0; v < merged.vertex_count(); ++v) {
    const MergedOrigin origin = merged.origin[static_cast<std::size_t>(v)];
    if (origin != MergedOrigin::VertexA && origin != MergedOrigin::VertexAB) continue;
    const std::int32_t a = merged.source(v, 0);
    if (a >= 0 && a < vertices_a) landing.row(a) = merged.PB.row(v);
  }
  return landing;
}

/// Linear interpolation between the closest ranks (numpy's default percentile). \pre sorted,
/// not empty.
double quantile(const std::vector<double>& sorted, double q) {
  const double rank = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (rank - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

struct ErrorStats {
  double mean = 0, median = 0, p90 = 0;
  std::int64_t missing = 0;  ///< vertices of A without a merged vertex (left out)
};

/// The ground-truth error of vertices 0..n-1: |landing(i) - B(i)| / sqrt(area(B)).
ErrorStats ground_truth_error(const Eigen::MatrixX3d& landing, const Mesh& B, Eigen::Index n) {
  const double scale = std::sqrt(surface_area(B));
  std::vector<double> errors;
  errors.reserve(static_cast<std::size_t>(n));
  ErrorStats s;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::isnan(landing(i, 0))) {
      ++s.missing;
      continue;
    }
    errors.push_back((landing.row(i) - B.V.row(i)).norm() / scale);
  }
  if (errors.empty()) return s;
  double sum = 0;
  for (const double e : errors) sum += e;
  s.mean = sum / static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  s.median = quantile(errors, 0.5);
  s.p90 = quantile(errors, 0.9);
  return s;
}

/// The mean over the pairs (a, b) of |landing(a) - B(b)| / sqrt(area(B)); NaN without pairs.
double travel_miss(const Eigen::MatrixX3d& landing, const Mesh& B,
                   const std::vector<VertexPair>& pairs) {
  if (pairs.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double scale = std::sqrt(surface_area(B));
  double sum = 0;
  for (const VertexPair& p : pairs) sum += (landing.row(p.a) - B.V.row(p.b)).norm() / scale;
  return sum / static_cast<double>(pairs.size());
}

// ---- the morphs ----

struct Morph {
  bool failed = false;
  std::string note;
  double seconds = 0;  ///< the whole morph_meshes call
  MorphSeconds stages;
  FeatureMapResult features;
  Eigen::MatrixX3d landing;  ///< landing_of_a of the merged mesh
};

Morph run_morph(const Mesh& A, const Mesh& B, FeatureMode mode) {
  MorphOptions options;
  options.features = mode;
  options.map.objective = SphereObjective::Equiareal;
  Morph m;
  const Clock::time_point t0 = Clock::now();
  try {
    MorphResult r = morph_meshes(A, B, options);
    m.seconds = seconds_since(t0);
    m.stages = r.seconds;
    m.features = std::move(r.features);
    m.landing = landing_of_a(r.overlay.merged, A.V.rows());
  } catch (const Error& e) {
    m.seconds = seconds_since(t0);
    m.failed = true;
    m.note = describe(e);
  }
  return m;
}

void log_morph(const std::string& a, const std::string& b, FeatureMode mode) {
  std::fprintf(stderr, "[%s -> %s] %s...\n", a.c_str(), b.c_str(), feature_mode_name(mode));
}

// ---- the ground-truth partners of table 2 ----

/// The partner of table 2 (tests/bent_partner.h); its first #V vertices are the mesh's, moved.
Mesh deformed_partner(const Mesh& mesh, const Deformation& d) {
  return test::bent_partner(mesh, d.seed, d.bend_deg, true);
}

// ---- the tables ----

void print_error_header() {
  std::printf("%-30s %-6s %8s %8s %8s %6s %9s %9s  %s\n", "pair", "mode", "mean", "median", "p90",
              "pairs", "feat. s", "morph s", "target");
}

/// One row of table 1 or 2; adds the verdict of the auto row.
void print_error_row(const std::string& label, FeatureMode mode, const Morph& m, Eigen::Index n,
                     const Mesh& B, double target, std::vector<Verdict>& verdicts) {
  const bool has_target = mode == FeatureMode::Auto;
  if (m.failed) {
    std::printf("%-30s %-6s FAILED after %.1f s: %s\n", label.c_str(), feature_mode_name(mode),
                m.seconds, m.note.c_str());
    if (has_target)
      verdicts.push_back(
          {label + " auto mean <= " + format("%.0f%%", 100 * target), "failed: " + m.note, false});
    return;
  }
  const ErrorStats s = ground_truth_error(m.landing, B, n);
  const bool pass = s.mean <= target;
  const std::string verdict =
      has_target ? std::string(mark(pass)) + " (mean <= " + format("%.0f%%", 100 * target) + ")"
                 : "-";
  std::printf("%-30s %-6s %7.2f%% %7.2f%% %7.2f%% %6zu %9.2f %9.2f  %s", label.c_str(),
              feature_mode_name(mode), 100 * s.mean, 100 * s.median, 100 * s.p90,
              m.features.pairs.size(), m.stages.features, m.seconds, verdict.c_str());
  if (s.missing > 0)
    std::printf("  (%lld vertices of A not found)", static_cast<long long>(s.missing));
  std::printf("\n");
  if (has_target)
    verdicts.push_back({label + " auto mean <= " + format("%.0f%%", 100 * target),
                        format("%.2f%%", 100 * s.mean), pass});
}

/// Table 1; returns the auto morph (for table 4).
std::optional<Morph> table_ground_truth_1(const Settings& settings,
                                          std::vector<Verdict>& verdicts) {
  std::printf(
      "\n== 1. Ground truth 1: human_man.obj -> human_woman.obj (vertex i <-> i), equiareal maps "
      "==\nerror: |where A's vertex i lands at t = 1 - B's vertex i| / sqrt(area(B)); feat. s: "
      "the feature stage, morph s: the whole morph_meshes call\n");
  Mesh A, B;
  try {
    A = load(settings.meshes, "human_man.obj");
    B = load(settings.meshes, "human_woman.obj");
  } catch (const Error& e) {
    std::printf("cannot load the human pair: %s\n", e.what());
    verdicts.push_back(
        {"human_man -> human_woman auto mean <= " + format("%.0f%%", 100 * kGroundTruth1Target),
         "not loaded", false});
    return std::nullopt;
  }
  print_error_header();
  std::optional<Morph> automatic;
  for (const FeatureMode mode : kModes) {
    log_morph("human_man.obj", "human_woman.obj", mode);
    Morph m = run_morph(A, B, mode);
    print_error_row("human_man -> human_woman", mode, m, A.V.rows(), B, kGroundTruth1Target,
                    verdicts);
    std::fflush(stdout);
    if (mode == FeatureMode::Auto) automatic = std::move(m);
  }
  return automatic;
}

void table_ground_truth_2(const Settings& settings, std::vector<Verdict>& verdicts) {
  std::printf(
      "\n== 2. Ground truth 2: each mesh -> its bent, stretched, bulged, moved and subdivided "
      "partner ==\nerror over the mesh's n vertices (the partner's first n), as in table 1\n");
  print_error_header();
  int done = 0;
  for (const Deformation& d : kDeformations) {
    if (settings.quick && done == 2) break;
    ++done;
    const std::string label = std::string(d.file) + " bend " + format("%.0f", d.bend_deg);
    Mesh A, B;
    try {
      A = load(settings.meshes, d.file);
      B = deformed_partner(A, d);
      if (!settings.partners.empty())
        write_mesh(settings.partners + "/partner_" + d.file, B, Format::Obj);
    } catch (const Error& e) {
      std::printf("%-30s cannot be made: %s\n", label.c_str(), describe(e).c_str());
      verdicts.push_back({label + " auto mean <= " + format("%.0f%%", 100 * kGroundTruth2Target),
                          "not made", false});
      continue;
    }
    std::fprintf(stderr, "[%s: %lld vertices, partner %lld]\n", d.file,
                 static_cast<long long>(A.V.rows()), static_cast<long long>(B.V.rows()));
    for (const FeatureMode mode : kModes) {
      log_morph(d.file, "partner", mode);
      const Morph m = run_morph(A, B, mode);
      print_error_row(label, mode, m, A.V.rows(), B, kGroundTruth2Target, verdicts);
      std::fflush(stdout);
    }
  }
}

void table_similar(const Settings& settings) {
  std::printf(
      "\n== 3. Similar pairs without ground truth ==\npairs: the sparse pairs (features.pairs); "
      "angle: between paired points on the sphere after the remap (degrees);\ntravel miss: |where "
      "a lands at t = 1 - B's b| / sqrt(area(B)), mean over the paper's sparse pairs (a, b), with "
      "the mode, and off\n");
  std::printf("%-30s %-6s %6s %9s %9s %9s %9s %9s\n", "pair", "mode", "pairs", "angle mn",
              "angle mx", "miss", "miss off", "morph s");
  int done = 0;
  for (const SimilarPair& p : kSimilarPairs) {
    if (settings.quick && done == 1) break;
    ++done;
    const std::string label = std::string(p.a) + " -> " + p.b;
    Mesh A, B;
    try {
      A = load(settings.meshes, p.a);
      B = load(settings.meshes, p.b);
    } catch (const Error& e) {
      std::printf("%-30s cannot be loaded: %s\n", label.c_str(), e.what());
      continue;
    }
    log_morph(p.a, p.b, FeatureMode::Off);
    const Morph off = run_morph(A, B, FeatureMode::Off);
    if (off.failed)
      std::printf("%-30s %-6s FAILED after %.1f s: %s\n", label.c_str(), "off", off.seconds,
                  off.note.c_str());
    // The travel miss of every mode is taken over the paper's sparse pairs: auto leaves them out
    // when it poses B through the sphere maps.
    std::vector<VertexPair> paper_pairs;
    for (const FeatureMode mode : {FeatureMode::Paper, FeatureMode::Auto}) {
      log_morph(p.a, p.b, mode);
      const Morph m = run_morph(A, B, mode);
      if (mode == FeatureMode::Paper && !m.failed) paper_pairs = m.features.pairs;
      if (m.failed) {
        std::printf("%-30s %-6s FAILED after %.1f s: %s\n", label.c_str(), feature_mode_name(mode),
                    m.seconds, m.note.c_str());
        continue;
      }
      // The last remap's pairs start with the sparse pairs; with auto, the proximity pairs of
      // the refinement follow them.
      const std::vector<double>& angles = m.features.remap.angle_final;
      const std::size_t sparse = std::min(angles.size(), m.features.pairs.size());
      double mean = 0, max = 0;
      for (std::size_t k = 0; k < sparse; ++k) {
        mean += angles[k];
        max = std::max(max, angles[k]);
      }
      if (sparse > 0) mean /= static_cast<double>(sparse);
      const double miss_off = off.failed ? std::numeric_limits<double>::quiet_NaN()
                                         : travel_miss(off.landing, B, paper_pairs);
      std::printf("%-30s %-6s %6zu %9.2f %9.2f %8.2f%% %8.2f%% %9.2f%s\n", label.c_str(),
                  feature_mode_name(mode), m.features.pairs.size(), kDegrees * mean, kDegrees * max,
                  100 * travel_miss(m.landing, B, paper_pairs), 100 * miss_off, m.seconds,
                  m.features.posed ? "  (posed: no sparse pairs; miss over paper's)" : "");
      std::fflush(stdout);
    }
  }
}

void print_time_row(const std::string& what, double seconds, double target, const std::string& note,
                    std::vector<Verdict>& verdicts) {
  const bool pass = seconds <= target;
  std::printf("%-44s %9.3f %8.1f  %s  %s\n", what.c_str(), seconds, target, mark(pass),
              note.c_str());
  verdicts.push_back({what + " <= " + format("%g s", target), format("%.3f s", seconds), pass});
}

void print_time_failure(const std::string& what, double target, const std::string& note,
                        std::vector<Verdict>& verdicts) {
  std::printf("%-44s FAILED: %s\n", what.c_str(), note.c_str());
  verdicts.push_back({what + " <= " + format("%g s", target), "failed: " + note, false});
}

void time_detection(const std::string& file, const Mesh& mesh, std::vector<Verdict>& verdicts) {
  const std::string what = "detect_features " + file;
  try {
    const Clock::time_point t0 = Clock::now();
    const Features f = detect_features(mesh);
    const double seconds = seconds_since(t0);
    char note[200];
    std::snprintf(note, sizeof note,
                  "%lld vertices: hull %.3f, distance %.3f, regions %.3f, graph %.3f, points "
                  "%.3f; %zu regions, %zu points",
                  static_cast<long long>(mesh.V.rows()), f.concavity.seconds_hull,
                  f.concavity.seconds_distance, f.seconds_regions, f.seconds_graph,
                  f.seconds_points, f.regions.size(), f.points.size());
    print_time_row(what, seconds, kFeatureSecondsTarget, note, verdicts);
  } catch (const Error& e) {
    print_time_failure(what, kFeatureSecondsTarget, describe(e), verdicts);
  }
}

void table_time(const Settings& settings, std::optional<Morph> automatic,
                std::vector<Verdict>& verdicts) {
  std::printf(
      "\n== 4. Time (one run each; the 10k-vertex case is the human pair, 6,890 + 6,890 "
      "vertices) ==\n");
  std::printf("%-44s %9s %8s  %s\n", "what", "seconds", "target", "verdict, breakdown (s)");
  Mesh A, B;
  try {
    A = load(settings.meshes, "human_man.obj");
    B = load(settings.meshes, "human_woman.obj");
  } catch (const Error& e) {
    std::printf("cannot load the human pair: %s\n", e.what());
    A = Mesh{};
  }
  if (A.V.rows() > 0) {
    time_detection("human_man.obj", A, verdicts);
    time_detection("human_woman.obj", B, verdicts);
    if (!automatic) {
      log_morph("human_man.obj", "human_woman.obj", FeatureMode::Auto);
      automatic = run_morph(A, B, FeatureMode::Auto);
    }
    const Morph& m = *automatic;
    if (m.failed) {
      print_time_failure("feature stage, auto, human pair", kFeatureSecondsTarget, m.note,
                         verdicts);
      print_time_failure("whole morph, auto, human pair", kMorphSecondsTarget, m.note, verdicts);
    } else {
      const FeatureMapResult& f = m.features;
      char note[200];
      std::snprintf(note, sizeof note,
                    "features %.3f, match %.3f, remap %.3f, refine %.3f (%d proximity pairs)",
                    f.seconds_features, f.seconds_match, f.seconds_remap, f.seconds_refine,
                    f.refine_pairs);
      print_time_row("feature stage, auto, human pair", m.stages.features, kFeatureSecondsTarget,
                     note, verdicts);
      std::snprintf(
          note, sizeof note, "map A %.3f, map B %.3f, features %.3f, overlay %.3f, check %.3f",
          m.stages.map_a, m.stages.map_b, m.stages.features, m.stages.overlay, m.stages.check);
      print_time_row("whole morph, auto, human pair", m.seconds, kMorphSecondsTarget, note,
                     verdicts);
    }
  }
  if (settings.quick) {
    std::printf("%-44s skipped (--quick)\n", "concavity_intensity armadillo x3");
    return;
  }
  const std::string what = "concavity_intensity armadillo x3";
  try {
    std::fprintf(stderr, "[armadillo.obj subdivided 3 times] concavity...\n");
    const Mesh big = subdivide_midpoint(load(settings.meshes, "armadillo.obj"), 3);
    const Clock::time_point t0 = Clock::now();
    const Concavity c = concavity_intensity(big);
    const double seconds = seconds_since(t0);
    char note[200];
    std::snprintf(note, sizeof note,
                  "%lld vertices: hull %.3f, distance %.3f; %lld hull vertices, %lld facets",
                  static_cast<long long>(big.V.rows()), c.seconds_hull, c.seconds_distance,
                  static_cast<long long>(c.hull_vertices), static_cast<long long>(c.hull_facets));
    print_time_row(what, seconds, kConcavitySecondsTarget, note, verdicts);
  } catch (const Error& e) {
    print_time_failure(what, kConcavitySecondsTarget, describe(e), verdicts);
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_correspondence [--quick] [--table N]... [--meshes DIR] "
               "[--partners DIR]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      settings.quick = true;
    } else if (a == "--table" && i + 1 < argc) {
      const int t = std::atoi(argv[++i]);
      if (t < 1 || t > 4) return usage();
      settings.tables.push_back(t);
    } else if (a == "--meshes" && i + 1 < argc) {
      settings.meshes = argv[++i];
    } else if (a == "--partners" && i + 1 < argc) {
      settings.partners = argv[++i];
    } else {
      return usage();
    }
  }
  const auto wanted = [&settings](int t) {
    const std::vector<int>& only = settings.tables;
    return only.empty() || std::find(only.begin(), only.end(), t) != only.end();
  };
  bench::print_banner("bench_correspondence", "meshes from " + settings.meshes);
  std::printf(
      "Every morph: morph_meshes with the equiareal objective for both maps and features off, "
      "paper or auto;\ndistances over sqrt(area(B)).%s\n",
      settings.quick ? " --quick: two pairs in table 2, one in table 3, no 1M concavity." : "");
  std::vector<Verdict> verdicts;
  std::optional<Morph> automatic;
  if (wanted(1)) automatic = table_ground_truth_1(settings, verdicts);
  if (wanted(2)) table_ground_truth_2(settings, verdicts);
  if (wanted(3)) table_similar(settings);
  if (wanted(4)) table_time(settings, std::move(automatic), verdicts);

  std::printf("\n== Summary: the targets of issue 11 ==\n");
  int passed = 0;
  for (const Verdict& v : verdicts) {
    passed += v.pass;
    std::printf("%-4s  %-52s %s\n", mark(v.pass), v.what.c_str(), v.figure.c_str());
  }
  std::printf("%d of %zu targets met\n", passed, verdicts.size());
  return 0;
}
