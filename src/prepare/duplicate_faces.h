// The opt-in repair of prepare() for duplicate faces (RepairOptions::remove_duplicate_faces,
// `--remove-duplicate-faces`).
#pragma once

#include <cstdint>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

struct DuplicateCounts {
  std::int64_t copies = 0;                  ///< extra copies in one order dropped
  std::int64_t back_to_back = 0;            ///< faces dropped as back-to-back pairs (two per pair)
  std::vector<std::int64_t> first_dropped;  ///< original ids of the first 10 faces dropped
};

/// Drops duplicate faces: faces on the same vertex set as another (validate()'s DUPLICATE_FACE).
/// Among the faces on one vertex set, those whose cycle runs one way and those that run the
/// other way (back to back: a sheet covered from both sides) are paired off and both of each
/// pair dropped; of what is left, all running one way, the first is kept and the other copies
/// are dropped. (A polygon on the same vertices in another order counts as running the first
/// face's way.) The soup's face_original must be explicit and no face may repeat an index.
DuplicateCounts remove_duplicate_faces(PolygonSoup& s);

}  // namespace spheremorph::detail
