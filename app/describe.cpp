#include "describe.h"

#include <cstdio>

#include "spheremorph/report_json.h"

namespace spheremorph::cli {

namespace {
std::string plural(std::int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
}  // namespace

std::string describe_counts(const ValidationReport& r) {
  std::string s =
      plural(r.vertices, "vertex", "vertices") + ", " + plural(r.faces, "face", "faces");
  if (!r.faces_by_size.empty()) {
    std::string sizes;
    for (const auto& [n, c] : r.faces_by_size) {
      if (!sizes.empty()) sizes += ", ";
      sizes += std::to_string(c) + (n == 3   ? " triangles"
                                    : n == 4 ? " quads"
                                             : " " + std::to_string(n) + "-gons");
    }
    s += " (" + sizes + ")";
  }
  s += ", " + plural(r.components, "component", "components");
  s += r.closed() ? ", closed" : ", open";
  s += r.manifold() ? ", manifold" : ", non-manifold";
  if (r.genus) s += ", genus " + std::to_string(*r.genus);
  if (r.orientation == Orientation::Outward) s += ", outward";
  if (r.orientation == Orientation::Inward) s += ", inward";
  return s;
}

bool file_usable(const PrepareResult& p) { return p.before.usable() && p.after.usable(); }

void print_details(const std::vector<std::string>& reader_warnings, const PrepareResult& p,
                   Subject subject, bool verbose) {
  for (const auto& w : reader_warnings) std::fprintf(stderr, "  note: %s\n", w.c_str());
  if (verbose) {
    std::fprintf(stderr, "  as read: %s\n", describe_counts(p.before).c_str());
    for (const auto& d : p.before.problems) {
      std::fprintf(stderr, "  as read: %s: %s\n", error_code_name(d.code), d.message.c_str());
    }
  }
  for (const auto& f : p.fixes) std::fprintf(stderr, "  fixed: %s\n", f.message.c_str());
  for (const auto& w : p.after.warnings) std::fprintf(stderr, "  warning: %s\n", w.c_str());
  // For a file, its own problems (or, if the fixes leave others, those); for a result, what is
  // left.
  const bool file_view = subject == Subject::File && !p.before.usable();
  for (const auto& d : file_view&& p.after.usable() ? p.before.problems : p.after.problems) {
    std::fprintf(stderr, "  %s: %s\n", error_code_name(d.code), d.message.c_str());
  }
  if (file_view && p.after.usable()) {
    std::fprintf(stderr,
                 "  the lossless fixes above make it usable: 'spheremorph repair IN -o OUT' writes "
                 "the fixed mesh\n");
  }
}

namespace {
nlohmann::ordered_json diagnostics_json(const std::vector<Diagnostic>& ds) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& d : ds) a.push_back({{"code", error_code_name(d.code)}, {"message", d.message}});
  return a;
}
}  // namespace

nlohmann::ordered_json check_json(const std::string& file, const std::string& format,
                                  const std::vector<std::string>& reader_warnings,
                                  const PrepareResult& p) {
  const ValidationReport& r = p.before;  // the file as read: comparable with meshcheck.py
  nlohmann::ordered_json j;
  j["file"] = file;
  j["format"] = format;
  j["readable"] = true;
  j["usable"] = file_usable(p);
  j["usable_after_fixes"] = p.usable();
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["components"] = r.components;
  j["patches"] = r.patches.size();
  j["boundary_edges"] = r.boundary_edges;
  j["boundary_loops"] = r.boundary_loop_lengths.size();
  j["nonmanifold_edges"] = r.nonmanifold_edges;
  j["nonmanifold_vertices"] = r.nonmanifold_vertices.count;
  j["genus"] = r.genus ? nlohmann::ordered_json(*r.genus) : nlohmann::ordered_json(nullptr);
  j["errors"] = diagnostics_json(p.before.usable() ? p.after.problems : p.before.problems);
  nlohmann::ordered_json warnings = reader_warnings;
  for (const auto& w : p.after.warnings) warnings.push_back(w);
  j["warnings"] = warnings;
  nlohmann::ordered_json fixes = nlohmann::ordered_json::array();
  for (const auto& f : p.fixes)
    fixes.push_back({{"step", f.step}, {"count", f.count}, {"message", f.message}});
  j["fixes"] = fixes;
  j["as_read"] = nlohmann::ordered_json::parse(to_json(p.before));
  j["after_fixes"] = nlohmann::ordered_json::parse(to_json(p.after));
  return j;
}

nlohmann::ordered_json failure_json(const std::string& file, const Error& e, bool readable) {
  nlohmann::ordered_json j;
  j["file"] = file;
  j["readable"] = readable;
  j["usable"] = false;
  for (const char* k : {"vertices", "faces", "components", "boundary_loops", "nonmanifold_edges",
                        "nonmanifold_vertices", "genus"}) {
    j[k] = nullptr;
  }
  nlohmann::ordered_json err = {{"code", error_code_name(e.code())}, {"message", e.message()}};
  if (e.where().line >= 0) err["line"] = e.where().line;
  if (e.where().byte >= 0) err["byte"] = e.where().byte;
  j["errors"] = nlohmann::ordered_json::array({err});
  j["warnings"] = nlohmann::ordered_json::array();
  j["fixes"] = nlohmann::ordered_json::array();
  return j;
}

}  // namespace spheremorph::cli
