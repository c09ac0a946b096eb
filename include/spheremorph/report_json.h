// report_json.h: JSON renderings of reports, for `--json` and `--report` outputs.
#pragma once

#include <string>

#include "spheremorph/repair.h"
#include "spheremorph/validate.h"

namespace spheremorph {

/// The full validation report as a JSON object (pretty-printed when indent >= 0). Bytes that are
/// not valid UTF-8 are replaced, so this never throws.
std::string to_json(const ValidationReport& report, int indent = -1);

/// The `spheremorph check --json` object of a file that was read (the keys README.md documents):
/// counts of the file as read, the verdict (`usable` = PrepareResult::input_usable(),
/// `usable_after_fixes`), the errors, warnings and fixes, and both full reports. With `output`,
/// also an "output" key (null when empty), as `repair --report` writes it.
std::string check_json(const std::string& file, const PolygonSoup& as_read, const PrepareResult& p,
                       int indent = -1, const std::string* output = nullptr);

/// The same object for a file that could not be read: `readable` false, counts null, and one
/// error with its code, message and `line` or `byte` when known.
std::string check_failure_json(const std::string& file, const Error& e, int indent = -1);

}  // namespace spheremorph
