// sphere_map_json.cpp: the sphere-map report as JSON (the map part of `spheremorph map --report`).
//
// Both functions fill one skeleton, so a failed map has exactly the keys of a certified one, with
// null where a figure does not exist: readers of the report need not branch on the shape.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "spheremorph/report/report_json.h"

namespace spheremorph {
namespace {

using json = nlohmann::ordered_json;

/// A double, or null when it is NaN or infinite (JSON has no such numbers).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json count(std::int64_t n) { return n >= 0 ? json(n) : json(nullptr); }

/// Every key, in the documented order, with the counts and options filled in and null elsewhere.
json skeleton(std::int64_t vertices, std::int64_t faces, const SphereMapOptions& options) {
  json j;
  j["vertices"] = count(vertices);
  j["faces"] = count(faces);
  j["constraints"] = vertices >= 0 && faces >= 0 ? json(vertices + 3 * faces) : json(nullptr);
  j["init"] = sphere_init_name(options.init);
  j["objective"] = sphere_objective_name(options.objective);
  j["max_iterations"] = options.optimise.max_iterations;
  for (const char* k : {"iterations", "init_iterations", "converged"}) j[k] = nullptr;
  j["seconds"] =
      json{{"normalise", nullptr}, {"init", nullptr}, {"optimise", nullptr}, {"certify", nullptr}};
  j["certified"] = false;
  for (const char* k : {"flipped_faces", "failing_faces", "off_sphere_vertices", "off_sphere_ids",
                        "area_sum_over_4pi", "min_face_area_ratio", "max_norm_error",
                        "objective_initial", "objective_final", "area_error_max", "distortion",
                        "frame", "init_detail", "folded_at_start", "failure", "failure_code"}) {
    j[k] = nullptr;
  }
  return j;
}

// Invalid UTF-8 (file names in messages) is replaced, never an exception.
std::string dump(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace

std::string sphere_map_json(const SphereMap& map, const SphereMapOptions& options, int indent) {
  const SphereMapStats& s = map.stats;
  const SphereCertificate& c = map.certificate;
  json j = skeleton(s.vertices, s.faces, options);
  j["constraints"] = s.constraints;  // as the library counted them (#V + 3 #F)
  j["iterations"] = s.iterations;
  j["init_iterations"] = s.init_iterations;
  j["converged"] = s.converged;
  j["seconds"] = json{{"normalise", number(s.seconds_normalise)},
                      {"init", number(s.seconds_init)},
                      {"optimise", number(s.seconds_optimise)},
                      {"certify", number(s.seconds_certify)}};
  j["certified"] = c.certified;
  j["flipped_faces"] = c.flipped_faces;
  j["failing_faces"] = c.failing_faces;
  j["off_sphere_vertices"] = c.off_sphere_vertices;
  j["off_sphere_ids"] = c.off_sphere_ids;
  j["area_sum_over_4pi"] = number(c.area_sum_over_4pi);
  j["min_face_area_ratio"] = number(c.min_face_area_ratio);
  j["max_norm_error"] = number(c.max_norm_error);
  j["objective_initial"] = number(s.objective_initial);
  j["objective_final"] = number(s.objective_final);
  j["area_error_max"] =
      options.objective == SphereObjective::Area ? number(s.area_error_max) : json(nullptr);
  const DistortionStats& d = map.distortion;
  j["distortion"] = json{{"area_ratio_min", number(d.area_ratio_min)},
                         {"area_ratio_max", number(d.area_ratio_max)},
                         {"area_log2_mean_abs", number(d.area_log2_mean_abs)},
                         {"angle_error_mean_deg", number(d.angle_error_mean_deg)},
                         {"angle_error_max_deg", number(d.angle_error_max_deg)},
                         {"conformal_mean", number(d.conformal_mean)},
                         {"direction_mean_deg", number(d.direction_mean_deg)}};
  j["frame"] =
      json{{"centre", json::array({number(map.frame.centre(0)), number(map.frame.centre(1)),
                                   number(map.frame.centre(2))})},
           {"scale", number(map.frame.scale)}};
  j["init_detail"] = s.init_detail;
  j["folded_at_start"] = s.folded_at_start;
  if (!c.certified) {
    j["failure"] = c.failure.empty() ? std::string("the map failed its certificate") : c.failure;
    j["failure_code"] = error_code_name(ErrorCode::NotCertified);
  }
  return dump(j, indent);
}

std::string sphere_map_failure_json(std::int64_t vertices, std::int64_t faces,
                                    const SphereMapOptions& options, const Error& e, int indent) {
  json j = skeleton(vertices, faces, options);
  j["failure"] = e.message();
  j["failure_code"] = error_code_name(e.code());
  return dump(j, indent);
}

}  // namespace spheremorph
