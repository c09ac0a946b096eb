// bench_prepare: the inputs that once made validation, repair or triangulation quadratic, timed
// against a plain input of the same size in the same run.
//
// Each row is a pathological case that an earlier version took seconds or minutes on, and its
// baseline an ordinary linear pass of about the same size (validating a UV sphere's soup, a
// convex polygon, the same polygon). The ratio is what is checked: a linear or n log n pass stays
// within a small factor of its baseline whatever the machine, a quadratic one is hundreds of times
// over. Every time is the best of 3 runs. Prints a table and a verdict per row; it is a benchmark,
// not a test (the unit tests check what these inputs give, not how fast).
//
// Usage: bench_prepare
#include "prepare/prepare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common.h"
#include "prepare/triangulate.h"
#include "shapes.h"
#include "spheremorph/core/soup.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

namespace {

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;
using test::apex_copies;
using test::one_polygon;
using test::Points;
using test::uv_sphere;

/// Within this many baselines a row passes: far above the noise of a linear pass, far below what
/// a quadratic one takes at these sizes (the earlier versions whose times are recorded: about
/// 100x to 3,500x, docs/repair.md).
constexpr double kRatioTarget = 10;

/// The best of 3 runs of `work`, in seconds.
double best_of_3(const std::function<void()>& work) {
  double best = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 3; ++run) {
    const auto t0 = Clock::now();
    work();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

/// A convex polygon of n corners in the plane z = 0 (the baseline).
Points convex(int n) {
  Points p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    p.push_back({std::cos(a), std::sin(a), 0});
  }
  return p;
}

void triangulate(const Points& p) {
  std::vector<std::int32_t> corners(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) corners[i] = static_cast<std::int32_t>(i);
  std::vector<std::array<std::int32_t, 3>> out;
  detail::PolygonScratch scratch;
  detail::triangulate_polygon(p, corners.data(), static_cast<std::int32_t>(p.size()), out, scratch);
}

struct Row {
  std::string what, baseline;
  double seconds = 0, baseline_seconds = 0;
};

}  // namespace

int main() {
  bench::print_banner("bench_prepare", "best of 3 runs per cell");
  std::vector<Row> rows;

  // Welding within a distance (repair --weld EPS) of a 45k-vertex soup, every scale of EPS,
  // against validating the same soup.
  const PolygonSoup sphere = uv_sphere(300);
  const double validate_sphere = best_of_3([&] { validate(sphere); });
  for (const double eps : {1e-310, 1e-12, 1e-3, 0.05, 10.0}) {
    std::vector<FixNote> fixes;
    char label[64];
    std::snprintf(label, sizeof label, "weld %g, %lld vertices", eps,
                  static_cast<long long>(sphere.vertex_count()));
    rows.push_back({label, "validate the same soup",
                    best_of_3([&] { detail::apply_fixes(sphere, {.weld_epsilon = eps}, fixes); }),
                    validate_sphere});
  }

  // 100k copies of one position, against validating a UV sphere of about as many vertices.
  const PolygonSoup copies = apex_copies(100000);
  const PolygonSoup sphere_200k = uv_sphere(632);
  rows.push_back({"validate 100k copies of a position", "validate a 200k-vertex sphere",
                  best_of_3([&] { validate(copies); }), best_of_3([&] { validate(sphere_200k); })});

  // One polygon of 10,000 corners (the readers' default cap), against a convex one.
  const int n = 10000;
  const Points round = convex(n);
  const PolygonSoup round_soup = one_polygon(round);
  const double validate_round = best_of_3([&] { validate(round_soup); });
  const std::pair<const char*, Points> polygons[] = {
      {"slit", test::slit_circle(n)}, {"star", test::star(n)}, {"comb", test::comb(n)}};
  // Ear clipping, against validating the same polygon (a convex polygon is no baseline: its
  // first ear is always good). The slit has a fan and is never ear-clipped.
  for (const auto& [name, points] : polygons) {
    const PolygonSoup s = one_polygon(points);
    const double validate_s = best_of_3([&] { validate(s); });
    rows.push_back({std::string("validate (fan test) a 10k-corner ") + name, "the same, convex",
                    validate_s, validate_round});
    if (std::string(name) == "slit") continue;
    rows.push_back({std::string("triangulate a 10k-corner ") + name,
                    std::string("validate the same ") + name,
                    best_of_3([&] { triangulate(points); }), validate_s});
  }

  std::printf("\n%-40s %10s  %-30s %10s %8s  %s\n", "case", "seconds", "baseline", "seconds",
              "ratio", "verdict");
  int met = 0;
  for (const Row& r : rows) {
    const double ratio = r.seconds / r.baseline_seconds;
    const bool ok = ratio <= kRatioTarget;
    met += ok;
    std::printf(
        "%-40s %10.4f  %-30s %10.4f %8.2f  %s\n", r.what.c_str(), r.seconds, r.baseline.c_str(),
        r.baseline_seconds, ratio,
        ok ? "ok"
           : ("FAIL (ratio <= " + std::to_string(static_cast<int>(kRatioTarget)) + ")").c_str());
  }
  std::printf("\n%d of %zu within %.0f baselines\n", met, rows.size(), kRatioTarget);
  return met == static_cast<int>(rows.size()) ? 0 : 1;
}
