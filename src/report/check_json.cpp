// check_json.cpp: the validation report and the check / repair object as JSON values.
#include "spheremorph/report/check_json.h"

#include <string>

namespace spheremorph {
namespace {

using json = Json;

json point(const std::array<double, 3>& p) {
  return json::array({json_number(p[0]), json_number(p[1]), json_number(p[2])});
}

json sample(const IdSample& s) { return json{{"count", s.count}, {"first", s.first}}; }

json edge_pairs(const std::vector<std::array<std::int64_t, 2>>& edges) {
  json out = json::array();
  for (const auto& e : edges) out.push_back(json::array({e[0], e[1]}));
  return out;
}

json genus(const std::optional<std::int64_t>& g) { return g ? json(*g) : json(nullptr); }

json patch(const PatchInfo& p) {
  return json{{"faces", p.faces},
              {"vertices", p.vertices},
              {"edges", p.edges},
              {"boundary_edges", p.boundary_edges},
              {"boundary_loops", p.boundary_loops},
              {"nonmanifold_edges", p.nonmanifold_edges},
              {"euler_characteristic", p.euler_characteristic},
              {"orientable", p.orientable},
              {"genus", genus(p.genus)}};
}

json report_object(const ValidationReport& report) {
  json j;
  j["vertices"] = report.vertices;
  j["faces"] = report.faces;
  j["edges"] = report.edges;
  json sizes = json::object();
  for (const auto& [n, count] : report.faces_by_size) sizes[std::to_string(n)] = count;
  j["faces_by_size"] = sizes;

  j["nonfinite_vertices"] = sample(report.nonfinite_vertices);
  j["unreferenced_vertices"] = sample(report.unreferenced_vertices);
  j["duplicate_positions"] = sample(report.duplicate_positions);
  j["faces_fewer_than_3"] = sample(report.faces_fewer_than_3);
  j["faces_repeating_index"] = sample(report.faces_repeating_index);
  j["zero_area_faces"] = sample(report.zero_area_faces);
  j["duplicate_faces"] = sample(report.duplicate_faces);
  j["polygons_without_fan"] = sample(report.polygons_without_fan);

  j["boundary_edges"] = report.boundary_edges;
  j["boundary_loops"] = report.boundary_loop_lengths.size();
  j["boundary_loop_lengths"] = report.boundary_loop_lengths;
  j["boundary_edges_first"] = edge_pairs(report.boundary_edge_sample);
  j["nonmanifold_edges"] = report.nonmanifold_edges;
  j["nonmanifold_edges_first"] = edge_pairs(report.nonmanifold_edge_sample);
  j["nonmanifold_vertices"] = report.nonmanifold_vertices.count;
  j["nonmanifold_vertices_first"] = report.nonmanifold_vertices.first;
  j["misoriented_edges"] = report.misoriented_edges;
  j["misoriented_edges_first"] = edge_pairs(report.misoriented_edge_sample);
  j["components"] = report.components;
  j["component_faces"] = report.component_faces;
  json patches = json::array();
  for (const PatchInfo& p : report.patches) patches.push_back(patch(p));
  j["patches"] = patches;
  j["euler_characteristic"] = report.euler_characteristic;
  j["genus"] = genus(report.genus);
  j["orientable"] = report.orientable;
  j["consistently_oriented"] = report.consistently_oriented;
  j["closed"] = report.closed();
  j["manifold"] = report.manifold();

  j["surface_area"] = json_number(report.surface_area);
  j["signed_volume"] = json_number(report.signed_volume);
  j["bbox_min"] = point(report.bbox_min);
  j["bbox_max"] = point(report.bbox_max);
  const char* orientation = kOrientationNames.name(report.orientation, nullptr);
  j["orientation"] = orientation ? json(orientation) : json(nullptr);

  j["usable"] = report.usable();
  json problems = json::array();
  for (const Diagnostic& d : report.problems) {
    problems.push_back(json{{"code", error_code_name(d.code)}, {"message", d.message}});
  }
  j["problems"] = problems;
  j["warnings"] = report.warnings;
  return j;
}

json diagnostics(const std::vector<Diagnostic>& ds) {
  json a = json::array();
  for (const auto& d : ds) a.push_back({{"code", error_code_name(d.code)}, {"message", d.message}});
  return a;
}

}  // namespace

Json validation_json(const ValidationReport& report) { return report_object(report); }

Json check_json(const std::string& file, const PolygonSoup& as_read, const PrepareResult& p,
                const std::string* output) {
  const ValidationReport& r = p.before;  // the file as read: comparable with meshcheck.py
  json j;
  j["file"] = file;
  j["format"] = as_read.format;
  j["readable"] = true;
  j["usable"] = p.input_usable();
  j["usable_after_fixes"] = p.usable();
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["components"] = r.components;
  j["patches"] = r.patches.size();
  j["boundary_edges"] = r.boundary_edges;
  j["boundary_loops"] = r.boundary_loop_lengths.size();
  j["nonmanifold_edges"] = r.nonmanifold_edges;
  j["nonmanifold_vertices"] = r.nonmanifold_vertices.count;
  j["genus"] = genus(r.genus);
  // The file's own problems; when it is usable as read, those the fixes leave (if any).
  j["errors"] = diagnostics(p.before.usable() ? p.after.problems : p.before.problems);
  json warnings = as_read.warnings;
  for (const auto& w : p.after.warnings) warnings.push_back(w);
  j["warnings"] = warnings;
  j["fixes"] = fixes_json(p.fixes);
  if (output) j["output"] = output->empty() ? json(nullptr) : json(*output);
  j["as_read"] = report_object(p.before);
  j["after_fixes"] = report_object(p.after);
  return j;
}

Json check_failure_json(const std::string& file, const Error& e) {
  json j;
  j["file"] = file;
  j["format"] = nullptr;
  j["readable"] = false;
  j["usable"] = false;
  j["usable_after_fixes"] = false;
  for (const char* k : {"vertices", "faces", "components", "patches", "boundary_edges",
                        "boundary_loops", "nonmanifold_edges", "nonmanifold_vertices", "genus"}) {
    j[k] = nullptr;
  }
  json err = {{"code", error_code_name(e.code())}, {"message", e.message()}};
  if (e.where().line >= 0) err["line"] = e.where().line;
  if (e.where().byte >= 0) err["byte"] = e.where().byte;
  j["errors"] = json::array({err});
  j["warnings"] = json::array();
  j["fixes"] = json::array();
  j["as_read"] = nullptr;
  j["after_fixes"] = nullptr;
  return j;
}

}  // namespace spheremorph
