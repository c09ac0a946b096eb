// sphere_map_json.cpp: the sphere-map report as JSON (the map part of `spheremorph map --report`).
//
// Both functions fill one skeleton, so a failed map has exactly the keys of a certified one, with
// null where a figure does not exist: readers of the report need not branch on the shape.
#include "spheremorph/report/sphere_map_json.h"

#include <string>
#include <vector>

namespace spheremorph {
namespace {

using json = Json;

/// Every key, in the documented order, with the counts and options filled in and null elsewhere.
json skeleton(std::int64_t vertices, std::int64_t faces, const SphereMapOptions& options) {
  json j;
  j["vertices"] = json_count(vertices);
  j["faces"] = json_count(faces);
  j["constraints"] = vertices >= 0 && faces >= 0 ? json(vertices + 3 * faces) : json(nullptr);
  j["init"] = sphere_init_name(options.init);
  j["init_used"] = nullptr;
  j["objective"] = sphere_objective_name(options.objective);
  j["max_iterations"] = options.optimise.max_iterations;
  for (const char* k : {"iterations", "init_iterations", "converged"}) j[k] = nullptr;
  j["seconds"] =
      json{{"normalise", nullptr}, {"init", nullptr}, {"optimise", nullptr}, {"certify", nullptr}};
  j["certified"] = false;
  for (const char* k :
       {"flipped_faces", "failing_faces", "off_sphere_vertices", "off_sphere_ids",
        "area_sum_over_4pi", "min_face_area_ratio", "max_norm_error", "objective_initial",
        "objective_final", "area_error_max", "global_steps", "distortion", "frame", "init_detail",
        "folded_at_start", "init_failures", "failure", "failure_code"}) {
    j[k] = nullptr;
  }
  return j;
}

/// The attempts of `auto` that failed before one served: [{init, failure_code, failure, seconds}].
json init_failures_json(const std::vector<SphereInitFailure>& failures) {
  json a = json::array();
  for (const SphereInitFailure& f : failures) {
    a.push_back(json{{"init", sphere_init_name(f.init)},
                     {"failure_code", error_code_name(f.code)},
                     {"failure", f.message},
                     {"seconds", json_number(f.seconds)}});
  }
  return a;
}

}  // namespace

Json sphere_map_json(const SphereMap& map, const SphereMapOptions& options) {
  const SphereMapStats& s = map.stats;
  const SphereCertificate& c = map.certificate;
  json j = skeleton(s.vertices, s.faces, options);
  j["constraints"] = s.constraints;  // as the library counted them (#V + 3 #F)
  j["init_used"] =
      s.init_used == SphereInit::Auto ? json(nullptr) : json(sphere_init_name(s.init_used));
  j["iterations"] = s.iterations;
  j["init_iterations"] = s.init_iterations;
  j["converged"] = s.converged;
  j["seconds"] = json{{"normalise", json_number(s.seconds_normalise)},
                      {"init", json_number(s.seconds_init)},
                      {"optimise", json_number(s.seconds_optimise)},
                      {"certify", json_number(s.seconds_certify)}};
  j["certified"] = c.certified;
  j["flipped_faces"] = c.flipped_faces;
  j["failing_faces"] = c.failing_faces;
  j["off_sphere_vertices"] = c.off_sphere_vertices;
  j["off_sphere_ids"] = c.off_sphere_ids;
  j["area_sum_over_4pi"] = json_number(c.area_sum_over_4pi);
  j["min_face_area_ratio"] = json_number(c.min_face_area_ratio);
  j["max_norm_error"] = json_number(c.max_norm_error);
  j["objective_initial"] = json_number(s.objective_initial);
  j["objective_final"] = json_number(s.objective_final);
  j["area_error_max"] =
      options.objective == SphereObjective::Area ? json_number(s.area_error_max) : json(nullptr);
  j["global_steps"] =
      options.objective == SphereObjective::Equiareal ? json(s.global_steps) : json(nullptr);
  const DistortionStats& d = map.distortion;
  j["distortion"] = json{{"area_ratio_min", json_number(d.area_ratio_min)},
                         {"area_ratio_max", json_number(d.area_ratio_max)},
                         {"area_log2_mean_abs", json_number(d.area_log2_mean_abs)},
                         {"angle_error_mean_deg", json_number(d.angle_error_mean_deg)},
                         {"angle_error_max_deg", json_number(d.angle_error_max_deg)},
                         {"conformal_mean", json_number(d.conformal_mean)},
                         {"direction_mean_deg", json_number(d.direction_mean_deg)},
                         {"area_log2_median_abs", json_number(d.area_log2_median_abs)},
                         {"area_log2_p99_abs", json_number(d.area_log2_p99_abs)},
                         {"faces_under_1pct", json_number(d.faces_under_1pct)},
                         {"faces_under_10pct", json_number(d.faces_under_10pct)},
                         {"chord_angle_error_mean_deg", json_number(d.chord_angle_error_mean_deg)}};
  j["frame"] = json{
      {"centre", json::array({json_number(map.frame.centre(0)), json_number(map.frame.centre(1)),
                              json_number(map.frame.centre(2))})},
      {"scale", json_number(map.frame.scale)}};
  j["init_detail"] = s.init_detail;
  j["folded_at_start"] = s.folded_at_start;
  j["init_failures"] = init_failures_json(s.init_failures);
  if (!c.certified) {
    j["failure"] = c.failure.empty() ? std::string("the map failed its certificate") : c.failure;
    j["failure_code"] = error_code_name(ErrorCode::NotCertified);
  }
  return j;
}

Json sphere_map_failure_json(std::int64_t vertices, std::int64_t faces,
                             const SphereMapOptions& options, const Error& e) {
  json j = skeleton(vertices, faces, options);
  j["failure"] = e.message();
  j["failure_code"] = error_code_name(e.code());
  return j;
}

}  // namespace spheremorph
