// json.cpp: the helpers every JSON rendering shares (json.h).
#include "spheremorph/report/json.h"

#include <cmath>

namespace spheremorph {

Json json_number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json json_count(std::int64_t n) { return n >= 0 ? Json(n) : Json(nullptr); }

Json fixes_json(const std::vector<FixNote>& fixes) {
  Json out = Json::array();
  for (const FixNote& f : fixes) {
    out.push_back({{"step", f.step}, {"count", f.count}, {"message", f.message}});
  }
  return out;
}

std::string json_text(const Json& j, int indent) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace spheremorph
