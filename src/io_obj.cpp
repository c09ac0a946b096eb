// placeholder: being written
#include "detail/readers.h"

namespace spheremorph::detail {
PolygonSoup parse_obj(std::string_view, const std::string& name, const ReadOptions&) {
  throw Error(ErrorCode::Internal, "obj reader not written yet", Location{name});
}
}  // namespace spheremorph::detail
