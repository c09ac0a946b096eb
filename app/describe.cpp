#include "describe.h"

#include <cstdio>

namespace spheremorph::cli {

namespace {

std::string count_of(std::int64_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string polygons_of(std::int64_t n, std::int64_t corners) {
  if (corners == 3) return count_of(n, "triangle", "triangles");
  if (corners == 4) return count_of(n, "quad", "quads");
  const std::string gon = std::to_string(corners) + "-gon";
  return count_of(n, gon, gon + "s");
}

}  // namespace

std::string describe_counts(const ValidationReport& r) {
  std::string s =
      count_of(r.vertices, "vertex", "vertices") + ", " + count_of(r.faces, "face", "faces");
  if (!r.faces_by_size.empty()) {
    std::string sizes;
    for (const auto& [corners, n] : r.faces_by_size) {
      if (!sizes.empty()) sizes += ", ";
      sizes += polygons_of(n, corners);
    }
    s += " (" + sizes + ")";
  }
  s += ", " + count_of(r.components, "component", "components");
  s += r.closed() ? ", closed" : ", open";
  s += r.manifold() ? ", manifold" : ", non-manifold";
  if (r.genus) s += ", genus " + std::to_string(*r.genus);
  if (r.orientation == Orientation::Outward) s += ", outward";
  if (r.orientation == Orientation::Inward) s += ", inward";
  return s;
}

void print_details(const std::vector<std::string>& reader_warnings, const PrepareResult& p,
                   Subject subject, bool quiet, bool verbose) {
  if (!quiet) {
    for (const auto& w : reader_warnings) std::fprintf(stderr, "  note: %s\n", w.c_str());
    if (verbose) {
      std::fprintf(stderr, "  as read: %s\n", describe_counts(p.before).c_str());
      for (const auto& d : p.before.problems) {
        std::fprintf(stderr, "  as read: %s: %s\n", error_code_name(d.code), d.message.c_str());
      }
    }
    for (const auto& f : p.fixes) std::fprintf(stderr, "  fixed: %s\n", f.message.c_str());
    for (const auto& w : p.after.warnings) std::fprintf(stderr, "  warning: %s\n", w.c_str());
  }
  // For a file, its own problems (or, if the fixes leave others, those); for a result, what is
  // left.
  const bool file_view = subject == Subject::File && !p.before.usable();
  for (const auto& d : file_view&& p.after.usable() ? p.before.problems : p.after.problems) {
    std::fprintf(stderr, "  %s: %s\n", error_code_name(d.code), d.message.c_str());
  }
  if (file_view && p.after.usable()) {
    std::fprintf(stderr,
                 "  the lossless fixes make it usable: 'spheremorph repair IN -o OUT' writes the "
                 "fixed mesh\n");
  }
}

}  // namespace spheremorph::cli
