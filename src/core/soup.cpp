#include "spheremorph/core/soup.h"

namespace spheremorph {

std::string source_suffix(const PolygonSoup& soup, bool vertex, std::int64_t id) {
  const auto& src = vertex ? soup.vertex_source : soup.face_source;
  // Elements that repairs created (filled holes) have no source: -1.
  if (id < 0 || id >= static_cast<std::int64_t>(src.size()) || src[id] < 0) return "";
  switch (soup.source_kind) {
    case SourceKind::Line:
      return " (line " + std::to_string(src[id]) + ")";
    case SourceKind::ByteOffset:
      return " (byte " + std::to_string(src[id]) + ")";
    case SourceKind::None:
      break;
  }
  return "";
}

}  // namespace spheremorph
