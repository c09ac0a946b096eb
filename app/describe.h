// Human renderings of what the library found, shared by the subcommands (JSON: report_json.h).
#pragma once

#include <string>
#include <vector>

#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

namespace spheremorph::cli {

/// One line: "3301 vertices, 6598 faces (6598 triangles), 1 component, closed, manifold, genus 0".
std::string describe_counts(const ValidationReport& r);

/// What print_details is describing: a file (check: its own problems) or a result (repair,
/// convert: the problems left after the fixes and repairs).
enum class Subject { File, Result };

/// Prints the reader's notes, the fixes and the warnings (unless `quiet`) and the problems (always)
/// of a prepared mesh as indented lines on stderr; with `verbose` also the file's own problems.
void print_details(const std::vector<std::string>& reader_warnings, const PrepareResult& p,
                   Subject subject, bool quiet, bool verbose);

}  // namespace spheremorph::cli
