// detect_features.cpp: the feature stage on one mesh, step by step (features.h, steps.h).
#include <cmath>
#include <string>

#include "core/stopwatch.h"
#include "features/steps.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/features/features.h"

namespace spheremorph {
namespace {

void check_options(const FeatureOptions& o) {
  auto require = [](bool ok, const char* name, const std::string& range) {
    if (!ok) {
      throw Error(ErrorCode::InvalidArgument,
                  std::string("feature option ") + name + " must be " + range);
    }
  };
  require(o.concavity_threshold > 0 && o.concavity_threshold < 1, "concavity_threshold",
          "in (0, 1)");
  require(o.crease_angle_deg > 0 && o.crease_angle_deg <= 180, "crease_angle_deg", "in (0, 180]");
  require(o.min_region_share >= 0 && o.min_region_share < 1, "min_region_share", "in [0, 1)");
  require(o.reduce_length >= 0 && std::isfinite(o.reduce_length), "reduce_length",
          "finite and >= 0");
  require(o.extremum_radius > 0 && o.extremum_radius < 1, "extremum_radius", "in (0, 1)");
  require(o.max_points_per_region >= 0, "max_points_per_region", ">= 0");
}

}  // namespace

Features detect_features(const Mesh& mesh, const FeatureOptions& options,
                         const ProgressFn& progress) {
  check_options(options);
  Features out;
  report_progress(progress, "concavity", 0);
  out.concavity = concavity_intensity(mesh);
  report_progress(progress, "concavity", 1);

  report_progress(progress, "regions", 0);
  auto t0 = detail::Clock::now();
  const detail::Surface s = detail::surface_of(mesh);
  out.area = s.area;
  std::vector<bool> concave;
  const Eigen::VectorXi face_region =
      detail::face_regions(mesh, s, out.concavity.intensity, options, concave);
  out.seconds_regions = detail::seconds_since(t0);
  report_progress(progress, "regions", 1, std::to_string(concave.size()) + " regions");

  report_progress(progress, "graph", 0);
  t0 = detail::Clock::now();
  detail::region_graph(mesh, s, face_region, concave, out.concavity.intensity, options, out);
  out.seconds_graph = detail::seconds_since(t0);
  report_progress(progress, "graph", 1);

  report_progress(progress, "points", 0);
  t0 = detail::Clock::now();
  detail::feature_points(mesh, s, options, out);
  out.seconds_points = detail::seconds_since(t0);
  report_progress(progress, "points", 1, std::to_string(out.points.size()) + " points");
  return out;
}

}  // namespace spheremorph
