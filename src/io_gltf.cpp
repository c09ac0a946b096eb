// placeholder: being written
#include "detail/readers.h"

namespace spheremorph::detail {
PolygonSoup parse_gltf(std::string_view, bool, const std::string& name, const ReadOptions&,
                       const std::string&) {
  throw Error(ErrorCode::Internal, "gltf reader not written yet", Location{name});
}
std::string encode_glb(const Mesh&) { throw Error(ErrorCode::Internal, "glb writer not written yet"); }
}  // namespace spheremorph::detail
