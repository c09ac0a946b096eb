// bench_overlay: the overlay of two sphere maps (paper §4) on pairs of shared meshes and on
// subdivided large pairs: merged size, crossings against the prediction 6.6·sqrt(nA·nB), seconds
// of the overlay and of its invariant check, against a baseline timed in the same run, and the
// issue's targets.
//
// Maps: the paper-sized pairs are mapped with map_to_sphere (default options, the equiareal
// objective; not timed), and again with the paper objective, whose overlay is counted for its
// slivers only (issue 10: the default maps' merged meshes have fewer). The
// large pairs are midpoint subdivisions of shared meshes (subdivide_midpoint) with their maps
// subdivided alongside: the base mesh's certified map, each level's edge midpoints normalised
// onto the sphere (the children of a spherical triangle tile it), certified again before use.
// That is a bijective map of the subdivided mesh as distorted as the base map, and it costs
// seconds where mapping a million vertices from scratch costs a minute.
//
// Baseline: allocating and writing every array of a merged mesh of the same size (faces,
// positions on A, on B and on the sphere, origins, sources, faces and coordinates in A and B,
// cells): the cost of producing the output once, which no overlay can beat. The ratio column is
// overlay seconds / baseline seconds, which carries over between machines better than seconds.
//
// Usage: bench_overlay [--quick] [--meshes DIR]
//   --quick      without the 1M + 1M pair (about a minute less on 2 cores)
//   --meshes DIR the folder of the shared meshes (default: the configured shared folder)
// Times: std::chrono::steady_clock, best of 3 below 50,000 vertices in all, one run above. It is
// a benchmark, not a test: it exits 0 whatever the figures, 2 on a bad command line.
#include "spheremorph/overlay/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/overlay/merged_check.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_map.h"

#ifndef SPHEREMORPH_SHARED_DIR
#define SPHEREMORPH_SHARED_DIR "../shared"
#endif

namespace {

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;

constexpr std::int64_t kBestOf3Below = 50000;  // vertices of both meshes together

enum class Size { Paper, Hundred, Million };

struct Side {
  const char* file;
  int levels;  ///< subdivide_midpoint levels
};

struct Pair {
  Size size;
  Side a, b;
};

// The paper's sizes (at most 5.6k faces each), then about 100k and about 1M vertices each.
const Pair kPairs[] = {
    {Size::Paper, {"spot_small.obj", 0}, {"fish.obj", 0}},
    {Size::Paper, {"spot_small.obj", 0}, {"bunny_small.obj", 0}},
    {Size::Paper, {"fish.obj", 0}, {"goathead.obj", 0}},
    {Size::Paper, {"bunny_small.obj", 0}, {"goathead.obj", 0}},
    {Size::Hundred, {"fandisk.obj", 2}, {"human_man.obj", 2}},  // 103,570 + 110,210
    {Size::Million, {"armadillo.obj", 3}, {"fish.obj", 5}},     // 933k + 967k
};

/// A mesh and a certified sphere map of it.
struct Mapped {
  std::string label;
  Mesh mesh;
  Eigen::MatrixX3d S;
  Eigen::MatrixX3d S_paper;  ///< the paper objective's map, for the sliver comparison
};

/// One level of midpoint subdivision of a sphere map: the map's own mesh subdivided the same
/// way as the input mesh (same faces, same vertex order), its points put back on the sphere.
Eigen::MatrixX3d subdivide_map(const Mesh& base, const Eigen::MatrixX3d& S, int levels) {
  Mesh sphere{S, base.F};
  Mesh fine = subdivide_midpoint(sphere, levels);
  for (Eigen::Index v = 0; v < fine.V.rows(); ++v) fine.V.row(v).normalize();
  return fine.V;
}

/// Reads, maps (not timed; the default objective and the paper's) and subdivides one side of a
/// pair; throws Error on failure.
Mapped load(const std::string& dir, const Side& side) {
  Mapped m;
  m.label = side.file;
  if (const auto dot = m.label.rfind('.'); dot != std::string::npos) m.label.resize(dot);
  if (side.levels > 0) m.label += " x" + std::to_string(side.levels);
  const Mesh base = prepare_usable_mesh(read_soup(dir + "/" + side.file));
  SphereMapOptions paper;
  paper.objective = SphereObjective::Paper;
  const SphereMap map = map_to_sphere(base), map_paper = map_to_sphere(base, paper);
  if (side.levels == 0) {
    m.mesh = base;
    m.S = map.S;
    m.S_paper = map_paper.S;
    return m;
  }
  m.mesh = subdivide_midpoint(base, side.levels);
  m.S = subdivide_map(base, map.S, side.levels);
  m.S_paper = subdivide_map(base, map_paper.S, side.levels);
  for (const Eigen::MatrixX3d* S : {&m.S, &m.S_paper}) {
    const SphereCertificate cert = certify_sphere_map(m.mesh.F, *S);
    if (!cert.certified) {
      throw Error(ErrorCode::NotCertified,
                  "the subdivided map of " + m.label + ": " + cert.failure);
    }
  }
  return m;
}

/// Bytes held by a merged mesh's arrays.
std::int64_t merged_bytes(const MergedMesh& M) {
  const auto b = [](const auto& x) { return static_cast<std::int64_t>(x.size()) * 8; };
  return static_cast<std::int64_t>(M.F.size()) * 4 + b(M.PA) + b(M.PB) + b(M.S) + b(M.bary_a) +
         b(M.bary_b) + static_cast<std::int64_t>(M.origin.size()) +
         static_cast<std::int64_t>(M.source.size()) * 4 +
         4 * static_cast<std::int64_t>(M.face_a.size() + M.face_b.size() + M.cell_face_a.size() +
                                       M.cell_face_b.size());
}

/// The baseline: allocate a merged mesh of V vertices and F faces and write every entry once.
/// Returns a checksum so the writes cannot be optimised away.
double write_output(std::int64_t V, std::int64_t F) {
  MergedMesh M;
  M.F.resize(F, 3);
  for (Eigen::Index f = 0; f < F; ++f) {
    const int i = static_cast<int>(f % V);
    M.F.row(f) << i, static_cast<int>((i + 1) % V), static_cast<int>((i + 2) % V);
  }
  for (Eigen::MatrixX3d* P : {&M.PA, &M.PB, &M.S, &M.bary_a, &M.bary_b}) {
    P->resize(V, 3);
    for (Eigen::Index v = 0; v < V; ++v) P->row(v) << 1.0 * v, 0.5, -0.25;
  }
  M.origin.assign(static_cast<std::size_t>(V), MergedOrigin::Crossing);
  M.source.resize(V, 4);
  for (Eigen::Index v = 0; v < V; ++v) M.source.row(v) << static_cast<int>(v), 1, 2, 3;
  M.face_a.assign(static_cast<std::size_t>(V), 1);
  M.face_b.assign(static_cast<std::size_t>(V), 2);
  M.cell_face_a.assign(static_cast<std::size_t>(F), 3);
  M.cell_face_b.assign(static_cast<std::size_t>(F), 4);
  return M.PA(V - 1, 0) + M.F(F - 1, 2) + M.source(V / 2, 0) + M.cell_face_b.back();
}

struct Row {
  std::string pair;
  Size size = Size::Paper;
  std::int64_t na = 0, nb = 0;
  bool ran = false;
  std::string note;  ///< why it did not run, or the error
  OverlayStats stats;
  std::int64_t vertices = 0, faces = 0, bytes = 0;
  double seconds = 0, check_seconds = 0, baseline = 0;
  MergedInvariants invariants;
  double sliver_share = 0, sliver_share_paper = -1;  ///< -1: the paper maps' overlay failed
};

double sliver_share(const OverlayStats& s) {
  return s.actual.faces > 0
             ? static_cast<double>(s.sliver_faces) / static_cast<double>(s.actual.faces)
             : 0.0;
}

Row run_pair(const Mapped& A, const Mapped& B, Size size) {
  Row row;
  row.pair = A.label + " + " + B.label;
  row.size = size;
  row.na = A.S.rows();
  row.nb = B.S.rows();
  const int runs = row.na + row.nb < kBestOf3Below ? 3 : 1;
  row.seconds = 1e300;
  for (int r = 0; r < runs; ++r) {
    const Clock::time_point t0 = Clock::now();
    try {
      Overlay o = overlay_sphere_maps(A.mesh, A.S, B.mesh, B.S);
      const double s = seconds_since(t0);
      if (s < row.seconds) {
        row.stats = o.stats;
        row.vertices = o.merged.vertex_count();
        row.faces = o.merged.face_count();
        row.bytes = merged_bytes(o.merged);
      }
      row.seconds = std::min(row.seconds, s);
      if (r + 1 == runs) {
        // The check once, on the last result (its time does not depend on the run).
        const Clock::time_point c0 = Clock::now();
        row.invariants = check_merged_mesh(o.merged, A.mesh, B.mesh);
        row.check_seconds = seconds_since(c0);
      }
    } catch (const Error& e) {
      row.note = std::string(error_code_name(e.code())) + ": " + e.message();
      return row;
    }
  }
  row.ran = true;
  row.baseline = 1e300;
  double checksum = 0;
  for (int r = 0; r < runs; ++r) {
    const Clock::time_point t0 = Clock::now();
    checksum += write_output(row.vertices, row.faces);
    row.baseline = std::min(row.baseline, seconds_since(t0));
  }
  if (checksum == 0.125) std::printf(" ");  // keeps the baseline's writes observable
  row.sliver_share = sliver_share(row.stats);
  try {
    row.sliver_share_paper =
        sliver_share(overlay_sphere_maps(A.mesh, A.S_paper, B.mesh, B.S_paper).stats);
  } catch (const Error&) {
    row.sliver_share_paper = -1;
  }
  return row;
}

void print_header() {
  std::printf("%-30s %8s %8s %9s %9s %6s %9s %9s %8s %7s %8s %6s %8s %5s %7s %7s\n", "pair", "nA",
              "nB", "K", "expected", "K/exp", "merged V", "merged F", "overlay", "check",
              "baseline", "ratio", "MB", "inv", "sliver%", "paper%");
}

void print_row(const Row& r) {
  if (!r.ran) {
    std::printf("%-30s %8lld %8lld  failed: %s\n", r.pair.c_str(), static_cast<long long>(r.na),
                static_cast<long long>(r.nb), r.note.c_str());
    return;
  }
  const double predicted = static_cast<double>(r.stats.predicted.crossings);
  std::printf(
      "%-30s %8lld %8lld %9lld %9lld %6.2f %9lld %9lld %8.4f %7.3f %8.4f %6.1f %8.1f %5s %7.3f "
      "%7.3f\n",
      r.pair.c_str(), static_cast<long long>(r.na), static_cast<long long>(r.nb),
      static_cast<long long>(r.stats.actual.crossings),
      static_cast<long long>(r.stats.predicted.crossings),
      predicted > 0 ? static_cast<double>(r.stats.actual.crossings) / predicted : 0.0,
      static_cast<long long>(r.vertices), static_cast<long long>(r.faces), r.seconds,
      r.check_seconds, r.baseline, r.seconds / r.baseline, static_cast<double>(r.bytes) / (1 << 20),
      r.invariants.ok ? "ok" : "FAIL", 100.0 * r.sliver_share, 100.0 * r.sliver_share_paper);
  if (!r.invariants.ok) std::printf("    invariants: %s\n", r.invariants.failure.c_str());
  std::printf(
      "    walk A %.4f s, walk B %.4f s, cells %.4f s, attributes %.4f s; %lld cells (max %d "
      "corners), %lld coincident, %lld B-on-A-edge, %lld A-on-B-edge, %lld overlapping\n",
      r.stats.seconds_walk_a, r.stats.seconds_walk_b, r.stats.seconds_cells,
      r.stats.seconds_attributes, static_cast<long long>(r.stats.cells), r.stats.max_cell_corners,
      static_cast<long long>(r.stats.coincident_vertices),
      static_cast<long long>(r.stats.b_on_a_edges), static_cast<long long>(r.stats.a_on_b_edges),
      static_cast<long long>(r.stats.overlapping_pieces));
}

void print_targets(const std::vector<Row>& rows, bool quick) {
  struct Target {
    const char* what;
    Size size;
    double limit;
  };
  const Target targets[] = {
      {"paper sizes (<= 5.6k faces each) well under 0.05 s", Size::Paper, 0.05},
      {"100k + 100k vertices <= 2 s", Size::Hundred, 2},
      {"1M + 1M vertices <= 30 s", Size::Million, 30},
  };
  std::printf("\nTargets of issue 4 (overlay seconds; every merged mesh must pass its check):\n");
  for (const Target& t : targets) {
    int ran = 0, passed = 0;
    double worst = 0;
    std::string failing;
    for (const Row& r : rows) {
      if (r.size != t.size) continue;
      ++ran;
      const bool ok = r.ran && r.invariants.ok && r.seconds <= t.limit;
      passed += ok;
      if (r.ran) worst = std::max(worst, r.seconds);
      if (!ok) failing += " [" + r.pair + "]";
    }
    const char* verdict = ran == 0 ? "NOT RUN" : passed == ran ? "PASS" : "FAIL";
    if (ran == 0 && t.size == Size::Million && quick) verdict = "NOT RUN (--quick)";
    std::printf("  %-52s %-7s (%d of %d pairs; slowest %.4f s)%s\n", t.what, verdict, passed, ran,
                worst, failing.c_str());
  }
  int ran = 0, fewer = 0;
  std::string more;
  for (const Row& r : rows) {
    if (!r.ran) continue;
    ++ran;
    if (r.sliver_share_paper >= 0 && r.sliver_share < r.sliver_share_paper) {
      ++fewer;
    } else {
      more += " [" + r.pair + "]";
    }
  }
  std::printf(
      "Target of issue 10: the default maps' merged meshes have fewer slivers than the "
      "paper objective's:\n  %-52s %-7s (%d of %d pairs)%s\n",
      "sliver% < paper%",
      ran == 0       ? "NOT RUN"
      : fewer == ran ? "PASS"
                     : "FAIL",
      fewer, ran, more.c_str());
}

int usage() {
  std::fprintf(stderr, "usage: bench_overlay [--quick] [--meshes DIR]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string meshes = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--meshes" && i + 1 < argc) {
      meshes = argv[++i];
    } else {
      return usage();
    }
  }
  bench::print_banner("bench_overlay", "meshes from " + meshes);
  std::printf(
      "overlay: overlay_sphere_maps seconds, best of 3 below %lld vertices in all; check: "
      "check_merged_mesh seconds;\nK: crossings, 6.6sqrt: the prediction 6.6 sqrt(nA nB); "
      "baseline: allocating and writing a merged mesh of the same size;\nratio: overlay / "
      "baseline; MB: the merged mesh's arrays; sliver%: merged faces whose smallest angle on "
      "the sphere is under 1 degree;\npaper%: the same with both maps made by the paper "
      "objective (untimed; -100: its overlay failed).\nLarge pairs: subdivided meshes with "
      "their subdivided maps.\n\n",
      static_cast<long long>(kBestOf3Below));
  print_header();
  std::fflush(stdout);

  std::vector<Row> rows;
  for (const Pair& p : kPairs) {
    if (quick && p.size == Size::Million) continue;
    Mapped A, B;
    try {
      std::fprintf(stderr, "[%s + %s] mapping...\n", p.a.file, p.b.file);
      A = load(meshes, p.a);
      B = load(meshes, p.b);
    } catch (const Error& e) {
      std::printf("%s + %s: cannot be loaded or mapped: %s\n", p.a.file, p.b.file, e.what());
      continue;
    }
    std::fprintf(stderr, "[%s + %s] overlay...\n", A.label.c_str(), B.label.c_str());
    rows.push_back(run_pair(A, B, p.size));
    print_row(rows.back());
    std::fflush(stdout);
  }
  print_targets(rows, quick);
  return 0;
}
