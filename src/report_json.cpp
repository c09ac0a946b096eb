// report_json.cpp: the validation report as JSON (nlohmann::json, linked privately).
#include "spheremorph/report_json.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace spheremorph {
namespace {

using json = nlohmann::ordered_json;

/// A double, or null when it is NaN or infinite (JSON has no such numbers).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json point(const std::array<double, 3>& p) {
  return json::array({number(p[0]), number(p[1]), number(p[2])});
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

const char* orientation_name(Orientation o) {
  switch (o) {
    case Orientation::Outward:
      return "outward";
    case Orientation::Inward:
      return "inward";
    case Orientation::Undefined:
      break;
  }
  return nullptr;
}

}  // namespace

std::string to_json(const ValidationReport& report, int indent) {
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

  j["surface_area"] = number(report.surface_area);
  j["signed_volume"] = number(report.signed_volume);
  j["bbox_min"] = point(report.bbox_min);
  j["bbox_max"] = point(report.bbox_max);
  const char* orientation = orientation_name(report.orientation);
  j["orientation"] = orientation ? json(orientation) : json(nullptr);

  j["usable"] = report.usable();
  json problems = json::array();
  for (const Diagnostic& d : report.problems) {
    problems.push_back(json{{"code", error_code_name(d.code)}, {"message", d.message}});
  }
  j["problems"] = problems;
  j["warnings"] = report.warnings;
  // Messages carry file names, which need not be UTF-8: replace bad bytes instead of throwing.
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace spheremorph
