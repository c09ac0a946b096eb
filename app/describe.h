// Human and JSON renderings of what the library found, shared by the subcommands.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spheremorph/repair.h"
#include "spheremorph/validate.h"

namespace spheremorph::cli {

/// One line: "3301 vertices, 6598 faces (6598 triangles), 1 component, closed, manifold, genus 0".
std::string describe_counts(const ValidationReport& r);

/// The verdict of `check` on a file: usable as read and after the lossless fixes. (A file that only
/// the fixes make usable — e.g. faces that repeat an index once duplicates are welded — is reported
/// as not usable, with `usable_after_fixes` true: it agrees with meshcheck.py and the file's own
/// state, and `repair` with no flags writes the fixed mesh.)
bool file_usable(const PrepareResult& p);

/// What print_details is describing: a file (check: its own problems) or a result (repair,
/// convert: the problems left after the fixes and repairs).
enum class Subject { File, Result };

/// Prints the reader's notes, the fixes, warnings and problems of a prepared mesh as indented
/// lines on stderr; with `verbose` also the problems of the file as read.
void print_details(const std::vector<std::string>& reader_warnings, const PrepareResult& p,
                   Subject subject, bool verbose);

/// The `check --json` object of one readable file (keys documented in README "check --json").
nlohmann::ordered_json check_json(const std::string& file, const std::string& format,
                                  const std::vector<std::string>& reader_warnings,
                                  const PrepareResult& p);

/// The `check --json` object of a file that could not be read or prepared.
nlohmann::ordered_json failure_json(const std::string& file, const Error& e, bool readable);

}  // namespace spheremorph::cli
