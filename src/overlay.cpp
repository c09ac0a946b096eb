// overlay.cpp: (in progress)
#include "spheremorph/overlay.h"

#include <cmath>

#include "spheremorph/errors.h"

namespace spheremorph {

const char* merged_origin_name(MergedOrigin origin) {
  switch (origin) {
    case MergedOrigin::VertexA:
      return "vertex_a";
    case MergedOrigin::VertexB:
      return "vertex_b";
    case MergedOrigin::VertexAB:
      return "vertex_ab";
    case MergedOrigin::Crossing:
      return "crossing";
  }
  return "unknown";
}

OverlaySize predict_overlay_size(std::int64_t vertices_a, std::int64_t vertices_b) {
  OverlaySize s;
  s.crossings = static_cast<std::int64_t>(
      std::llround(6.6 * std::sqrt(static_cast<double>(vertices_a) * vertices_b)));
  s.vertices = vertices_a + vertices_b + s.crossings;
  s.faces = 2 * s.vertices - 4;
  return s;
}

Overlay overlay_sphere_maps(const Mesh&, const Eigen::MatrixX3d&, const Mesh&,
                            const Eigen::MatrixX3d&, const OverlayOptions&) {
  throw Error(ErrorCode::Internal, "overlay: not implemented yet");
}

}  // namespace spheremorph
