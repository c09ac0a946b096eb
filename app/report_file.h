// Writing a command's JSON report (--report), shared by map and morph.
#pragma once

#include <string>

#include "log.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/report/json.h"
#include "timeout.h"

namespace spheremorph::cli {

/// A measured time, or null for a stage not reached (negative).
inline Json number_or_null(double x) { return x >= 0 ? Json(x) : Json(nullptr); }

/// Writes the report atomically when one was asked for (`path` not empty); false (after
/// logging) when writing failed. Invalid UTF-8 in names is replaced, never an exception.
inline bool write_report(const std::string& path, const Json& report, const Log& log) {
  if (path.empty()) return true;
  commit_outputs();  // writing begins: a --timeout no longer ends the run
  try {
    write_file_atomically(path, json_text(report, 2) + "\n");
    return true;
  } catch (const Error& e) {
    log.error(e.what());
    return false;
  }
}

}  // namespace spheremorph::cli
