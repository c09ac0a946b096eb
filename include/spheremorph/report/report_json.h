// report_json.h: JSON renderings of reports, for `--json` and `--report` outputs.
#pragma once

#include <cstdint>
#include <string>

#include "spheremorph/core/errors.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/sphere_map.h"
#include "spheremorph/prepare/validate.h"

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

/// The sphere-map part of the `spheremorph map --report` object (the keys docs/sphere_map.md
/// documents): counts (`vertices`, `faces`, `constraints` = #V + 3 #F), `init`, `objective`,
/// iterations, `converged`, `seconds` {normalise, init, optimise, certify}, the certificate
/// (`certified`, `flipped_faces`, `area_sum_over_4pi`, `min_face_area_ratio`, `max_norm_error`,
/// ...), objectives, `area_error_max` (null unless the objective is area), `distortion`,
/// `frame` {centre, scale}, `init_detail` and `failure` (null, or the certificate's failure).
/// Non-finite numbers are written as null. Never throws.
std::string sphere_map_json(const SphereMap& map, const SphereMapOptions& options, int indent = -1);

/// The same keys for a map that could not be made (map_to_sphere threw `e`, or the mesh was not
/// usable): the counts given (a negative count is written as null), `init` and `objective` from
/// the options, `certified` false, `failure` the message and `failure_code` its code name, and
/// null for every figure of the map.
std::string sphere_map_failure_json(std::int64_t vertices, std::int64_t faces,
                                    const SphereMapOptions& options, const Error& e,
                                    int indent = -1);

}  // namespace spheremorph
