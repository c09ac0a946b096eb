// report_json.h: JSON renderings of reports, for `--json` and `--report` outputs.
#pragma once

#include <string>

#include "spheremorph/repair.h"
#include "spheremorph/validate.h"

namespace spheremorph {

/// The full validation report as a JSON object (pretty-printed when indent >= 0).
std::string to_json(const ValidationReport& report, int indent = -1);

}  // namespace spheremorph
