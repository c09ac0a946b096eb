// bench_interpolation: linear against arap interpolation (issue 13), side by side in one run.
//
// 1. Bent pairs: a shared mesh A against B, the same mesh (same vertices, so the pair is its own
//    merged mesh and the correspondence is exact) centred, bent about its middle principal axis by
//    an angle growing linearly along the major axis from −bend/2 to +bend/2 (as
//    ../shared/tools/deform_pair.py bends), stretched by 15% along the minor axis, turned by a
//    fixed rotation of the row's angle, scaled by 1.7 and moved. The middle frame's
//    length-weighted mean |edge length − interpolated length| / interpolated length and its
//    enclosed volume over the geometric mean of the ends' (morph/frame_figures.h); beside it the
//    deviation from lengths interpolated geometrically (what a geometric scale gives). Targets:
//    arap's edge deviation at most half of linear's, arap's volume ratio in [0.8, 1.25]; the
//    edge target judged both ways (against linearly interpolated lengths, which a geometric
//    scale by 1.7 alone misses by 1 − √1.7 / ((1 + 1.7)/2) = 3.4% however rigid the rest, and
//    against geometrically interpolated ones, which the "scale geometrically" implies).
// 2. Paper-like pairs through the whole pipeline (morph_meshes, --features auto, B aligned onto A
//    as `morph --aligned` exports it): face pairs that intersect (morph/self_intersections.h) at
//    t = 0.25, 0.5, 0.75 for both, and at the ends. Target: arap has no frame with intersections
//    that linear does not also have (arap's count <= linear's at each t, or 0). Beside it the
//    arap set-up's seconds and a frame's, on the merged mesh (solved on A's and B's meshes).
// 3. Time: the set-up (local frames, factorisation) and one frame, on bent pairs of 110k and 933k
//    vertices (human_man subdivided twice, armadillo three times). Targets: factorisation <= 2 s
//    and a frame <= 0.1 s at 100k vertices (measured at 110k), a frame <= 1 s at 1M (933k).
//
// usage: bench_interpolation [--quick]   (--quick: table 1 on the smaller meshes, no 933k row)
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "common.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/frame_figures.h"
#include "spheremorph/morph/interpolate_arap.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/morph/self_intersections.h"
#include "spheremorph/prepare/repair.h"

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;

namespace {

constexpr double kDegree = std::numbers::pi / 180;

Mesh shared_mesh(const std::string& dir, const std::string& name) {
  return prepare_usable_mesh(read_soup(dir + "/" + name));
}

/// B of table 1 (header comment).
Eigen::MatrixX3d bent_partner(const Mesh& m, double bend_degrees, double turn_degrees) {
  const Eigen::RowVector3d c = m.V.colwise().mean();
  const Eigen::MatrixX3d X = m.V.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(X.transpose() * X);
  const Eigen::Vector3d major = axes.eigenvectors().col(2), middle = axes.eigenvectors().col(1),
                        minor = axes.eigenvectors().col(0);
  const Eigen::VectorXd along = X * major;
  const double reach = along.cwiseAbs().maxCoeff();
  Eigen::MatrixX3d Y(X.rows(), 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::AngleAxisd turn(0.5 * bend_degrees * kDegree * along(i) / reach, middle);
    Y.row(i) = (turn * X.row(i).transpose()).transpose();
  }
  Y += 0.15 * (Y * minor) * minor.transpose();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(turn_degrees * kDegree, Eigen::Vector3d(0.3, 1.0, -0.2).normalized())
          .toRotationMatrix();
  const double size = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  Eigen::MatrixX3d B = 1.7 * Y * R.transpose();
  B.rowwise() += c + size * Eigen::RowVector3d(0.8, -0.3, 0.5);
  return B;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--quick") {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: bench_interpolation [--quick]\n");
      return 4;
    }
  }
  const std::string dir = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  bench::print_banner("bench_interpolation", "linear and arap interpolation, one run each");

  // ---- 1. bent pairs ----
  struct Pair {
    const char* file;
    double bend, turn;
  };
  std::vector<Pair> pairs = {{"spot.obj", 30, 40},
                             {"hand.obj", 60, 120},
                             {"max_planck.obj", 30, 200},
                             {"armadillo.obj", 50, 90},
                             {"human_man.obj", 70, 160}};
  if (!quick) pairs.push_back({"horse.ply", 70, 250});
  std::printf("\n1. bent pairs, middle frame (t = 0.5)\n");
  std::printf(
      "| mesh | bend | turn | edge dev linear | edge dev arap | arap / linear | geometric: linear "
      "| arap | arap / linear | volume linear | volume arap | targets (linear lengths) | targets "
      "(geometric lengths) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool all1 = true, all1_geometric = true;
  for (const Pair& p : pairs) {
    const Mesh A = shared_mesh(dir, p.file);
    const Eigen::MatrixX3d B = bent_partner(A, p.bend, p.turn);
    const ArapInterpolator arap(A.F, A.V, B);
    const FrameFigures l =
        frame_figures(A.F, A.V, B, LinearInterpolator(A.V, B).positions(0.5), 0.5);
    const FrameFigures a = frame_figures(A.F, A.V, B, arap.positions(0.5), 0.5);
    const bool volume = a.volume_ratio >= 0.8 && a.volume_ratio <= 1.25;
    const bool ok = a.edge_deviation <= 0.5 * l.edge_deviation && volume;
    const bool ok_geometric =
        a.edge_deviation_geometric <= 0.5 * l.edge_deviation_geometric && volume;
    all1 = all1 && ok;
    all1_geometric = all1_geometric && ok_geometric;
    std::printf(
        "| %s | %.0f° | %.0f° | %.4f | %.4f | %.3f | %.4f | %.4f | %.3f | %.3f | %.3f | %s | %s "
        "|\n",
        p.file, p.bend, p.turn, l.edge_deviation, a.edge_deviation,
        a.edge_deviation / l.edge_deviation, l.edge_deviation_geometric, a.edge_deviation_geometric,
        a.edge_deviation_geometric / l.edge_deviation_geometric, l.volume_ratio, a.volume_ratio,
        verdict(ok), verdict(ok_geometric));
  }
  std::printf(
      "target (arap edge deviation <= half of linear's, volume in [0.8, 1.25]): against linearly "
      "interpolated lengths %s, against geometrically interpolated lengths %s\n",
      verdict(all1), verdict(all1_geometric));

  // ---- 2. paper-like pairs, self-intersections ----
  struct Morph {
    const char* a;
    const char* b;
  };
  const std::vector<Morph> morphs = {
      {"spot.obj", "bunny.obj"}, {"fish.obj", "spot.obj"}, {"max_planck.obj", "goathead.obj"}};
  std::printf("\n2. paper-like pairs (features auto, B aligned onto A): intersecting face pairs\n");
  std::printf(
      "| pair | merged vertices | t = 0 | t = 1 | linear 0.25 / 0.5 / 0.75 | arap 0.25 / 0.5 / "
      "0.75 | arap volume / linear volume at 0.5 | arap set-up s | arap frame s | target "
      "|\n|---|---|---|---|---|---|---|---|---|---|\n");
  bool all2 = true;
  for (const Morph& p : morphs) {
    MorphOptions options;
    options.features = FeatureMode::Auto;
    options.map.objective = SphereObjective::Equiareal;
    MorphResult r = morph_meshes(shared_mesh(dir, p.a), shared_mesh(dir, p.b), options);
    MergedMesh& m = r.overlay.merged;
    m.PB = r.features.refined_b_to_a.apply(m.PB);
    const Clock::time_point t_setup = Clock::now();
    const ArapInterpolator arap(m);
    const double seconds_setup = seconds_since(t_setup);
    const Clock::time_point t_frame = Clock::now();
    (void)arap.positions(0.5);
    const double seconds_frame = seconds_since(t_frame);
    const LinearInterpolator linear(m);
    const auto count = [&](const Eigen::MatrixX3d& P) { return self_intersections(m.F, P).pairs; };
    std::string lin, ar;
    bool ok = true;
    for (const double t : {0.25, 0.5, 0.75}) {
      const std::int64_t cl = count(linear.positions(t)), ca = count(arap.positions(t));
      ok = ok && (ca == 0 || ca <= cl);
      lin += (lin.empty() ? "" : " / ") + std::to_string(cl);
      ar += (ar.empty() ? "" : " / ") + std::to_string(ca);
    }
    all2 = all2 && ok;
    const double va = enclosed_volume(m.F, arap.positions(0.5)),
                 vl = enclosed_volume(m.F, linear.positions(0.5));
    std::printf("| %s → %s | %lld | %lld | %lld | %s | %s | %.3f | %.3f | %.3f | %s |\n", p.a, p.b,
                static_cast<long long>(m.vertex_count()), static_cast<long long>(count(m.PA)),
                static_cast<long long>(count(m.PB)), lin.c_str(), ar.c_str(), va / vl,
                seconds_setup, seconds_frame, verdict(ok));
  }
  std::printf("target (no arap frame with intersections that linear does not also have): %s\n",
              verdict(all2));

  // ---- 3. time ----
  struct Timed {
    const char* file;
    int levels;
    double target_frame;
  };
  std::vector<Timed> timed = {{"human_man.obj", 2, 0.1}};
  if (!quick) timed.push_back({"armadillo.obj", 3, 1.0});
  std::printf("\n3. time (a bent pair of the subdivided mesh)\n");
  std::printf(
      "| mesh | vertices | set-up s | factorisation s | a frame s | targets |\n"
      "|---|---|---|---|---|---|\n");
  for (const Timed& x : timed) {
    const Mesh A = subdivide_midpoint(shared_mesh(dir, x.file), x.levels);
    const Eigen::MatrixX3d B = bent_partner(A, 60, 100);
    const ArapInterpolator arap(A.F, A.V, B);
    const Clock::time_point t0 = Clock::now();
    const Eigen::MatrixX3d P = arap.positions(0.5);
    const double frame = seconds_since(t0);
    const bool ok = frame <= x.target_frame && (x.levels == 3 || arap.stats().seconds_factor <= 2);
    std::printf("| %s x%d | %lld | %.3f | %.3f | %.3f | %s (frame <= %.1f s%s) |\n", x.file,
                x.levels, static_cast<long long>(A.V.rows()), arap.stats().seconds_setup,
                arap.stats().seconds_factor, frame, verdict(ok), x.target_frame,
                x.levels == 3 ? "" : ", factorisation <= 2 s");
    if (!P.allFinite()) std::printf("  (the frame is not finite)\n");
  }
  return 0;
}
