// check_json.h: the validation report and the `spheremorph check --json` / `repair --report`
// object as JSON values (the keys README.md documents).
#pragma once

#include <string>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/soup.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"
#include "spheremorph/report/json.h"

namespace spheremorph {

/// The full validation report: counts, sizes, topology, patches, geometry, orientation, the
/// verdict, problems and warnings. Never throws.
Json validation_json(const ValidationReport& report);

/// The `spheremorph check --json` object of a file that was read: counts of the file as read,
/// the verdict (`usable` = PrepareResult::input_usable(), `usable_after_fixes`), the errors,
/// warnings and fixes, and both full reports. With `output`, also an "output" key (null when
/// empty), as `repair --report` writes it.
/// \pre `p` is prepare(as_read, ...).
/// Never throws.
Json check_json(const std::string& file, const PolygonSoup& as_read, const PrepareResult& p,
                const std::string* output = nullptr);

/// The same object for a file that could not be read: `readable` false, counts null, and one
/// error with its code, message and `line` or `byte` when known. Never throws.
Json check_failure_json(const std::string& file, const Error& e);

}  // namespace spheremorph
