// placeholder: being written
#include "detail/readers.h"

namespace spheremorph::detail {
PolygonSoup parse_off(std::string_view, const std::string& name, const ReadOptions&) {
  throw Error(ErrorCode::Internal, "off reader not written yet", Location{name});
}
}  // namespace spheremorph::detail
