// The outputs of a command: their paths checked before any work, and the JSON report
// (--report), shared by map, morph, repair, convert, features and render.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "exit_codes.h"
#include "log.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/report/json.h"
#include "timeout.h"

namespace spheremorph::cli {

/// A measured time, or null for a stage not reached (negative).
inline Json number_or_null(double x) { return x >= 0 ? Json(x) : Json(nullptr); }

/// Checks, before any work, every output file in `files` ("" entries are options not given)
/// and the output folder `folder` ("" for none): see check_output_file and
/// check_output_folder. Two outputs that name one file are refused too. Returns kOk, or after
/// logging: kWriteFailed for a path that cannot be written, kUsage for two outputs on one file.
inline int check_outputs(const std::vector<std::string>& files, const std::string& folder,
                         const Log& log) {
  std::vector<std::pair<std::filesystem::path, std::string>> seen;
  // The checks create and remove probe files: a --timeout must not end the run in between.
  const TimeoutHold hold;
  try {
    for (const std::string& f : files) {
      if (f.empty()) continue;
      check_output_file(f);
      std::error_code ec;
      const std::filesystem::path key =
          std::filesystem::absolute(write_target(f), ec).lexically_normal();
      for (const auto& [other_key, other] : seen) {
        if (other_key == key) {
          log.error(f + " and " + other + " name the same file: give each output its own");
          return kUsage;
        }
      }
      seen.emplace_back(key, f);
    }
    if (!folder.empty()) check_output_folder(folder);
  } catch (const Error& e) {
    log.error(e.what() + std::string(" (checked before any work; nothing was written)"));
    return kWriteFailed;
  }
  return kOk;
}

/// The report's text (invalid UTF-8 in names is replaced, never an exception).
inline std::string report_text(const Json& report) { return json_text(report, 2) + "\n"; }

/// Writes the report atomically when one was asked for (`path` not empty); false (after
/// logging) when writing failed. For a report written alone: a failed run's; a successful
/// run stages its report with its other outputs.
inline bool write_report(const std::string& path, const Json& report, const Log& log) {
  if (path.empty()) return true;
  commit_outputs();  // writing begins: a --timeout no longer ends the run
  try {
    write_file_atomically(path, report_text(report));
    return true;
  } catch (const Error& e) {
    log.error(e.what());
    return false;
  }
}

/// write_result (commands.h) with the report `report` at `report_path` (none when "") staged
/// beside it: both are renamed into place together, or neither is written.
int write_result_and_report(const std::string& path, const PrepareResult& prepared, Format format,
                            const Log& log, const std::string& report_path, const Json& report);

}  // namespace spheremorph::cli
