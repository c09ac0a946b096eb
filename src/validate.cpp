// placeholder: being written
#include "spheremorph/validate.h"

namespace spheremorph {
ValidationReport validate(const PolygonSoup&) { throw Error(ErrorCode::Internal, "not written yet"); }
}  // namespace spheremorph
