// placeholder: being written
#include "detail/readers.h"

namespace spheremorph::detail {
PolygonSoup parse_ply(std::string_view, const std::string& name, const ReadOptions&) {
  throw Error(ErrorCode::Internal, "ply reader not written yet", Location{name});
}
}  // namespace spheremorph::detail
