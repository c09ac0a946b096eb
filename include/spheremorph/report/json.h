// json.h: what every JSON rendering of the library shares. Reports are values (nlohmann's
// ordered_json, so keys keep the documented order); they become text once, at the edge, with
// json_text.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spheremorph/prepare/repair.h"

namespace spheremorph {

/// A JSON value whose object keys keep their insertion order (the documented key order).
using Json = nlohmann::ordered_json;

/// x, or null when it is NaN or infinite (JSON has no such numbers). Never throws.
Json json_number(double x);

/// n, or null when it is negative (a count that is not known). Never throws.
Json json_count(std::int64_t n);

/// The lossless fixes as `[{step, count, message}, ...]`. Never throws.
Json fixes_json(const std::vector<FixNote>& fixes);

/// The text of a report: compact when indent < 0, else pretty-printed with `indent` spaces.
/// Bytes that are not valid UTF-8 (file names, tokens from a file) are replaced, so this never
/// throws.
std::string json_text(const Json& j, int indent = -1);

}  // namespace spheremorph
