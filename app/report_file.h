// Writing a command's JSON report (--report), shared by map and morph.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "log.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph::cli {

/// A measured time, or null for a stage not reached (negative).
inline nlohmann::ordered_json number_or_null(double x) {
  return x >= 0 ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

/// Writes the report atomically when one was asked for (`path` not empty); false (after
/// logging) when writing failed. Invalid UTF-8 in names is replaced, never an exception.
inline bool write_report(const std::string& path, const nlohmann::ordered_json& report,
                         const Log& log) {
  if (path.empty()) return true;
  try {
    write_file_atomically(
        path, report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
    return true;
  } catch (const Error& e) {
    log.error(e.what());
    return false;
  }
}

}  // namespace spheremorph::cli
