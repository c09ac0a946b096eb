// placeholder: being written
#include "spheremorph/repair.h"

namespace spheremorph {
PrepareResult prepare(const PolygonSoup&, const RepairOptions&) { throw Error(ErrorCode::Internal, "not written yet"); }
Mesh prepare_usable_mesh(const PolygonSoup&, const RepairOptions&, std::vector<FixNote>*) {
  throw Error(ErrorCode::Internal, "not written yet");
}
}  // namespace spheremorph
