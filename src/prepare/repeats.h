// The lossless fix of prepare() for faces that repeat an index: shared by apply_fixes and the
// guarded weld (weld_guard.cpp), which runs it on a trial weld to see the faces that would stay.
#pragma once

#include <cstdint>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

struct RepeatCounts {
  std::int64_t collapsed = 0;  ///< faces that lost consecutive repeats and were kept
  std::int64_t dropped = 0;    ///< faces with < 3 distinct corners or a non-consecutive repeat
};

/// Removes cyclically consecutive repeated corners; drops a face left with fewer than 3 corners
/// or with a repeat that is not consecutive (and any face that had fewer than 3 corners). The
/// soup's face_original must be explicit. `carry`, when given, holds one value per corner and is
/// compacted with the corners (the value of a kept corner stays with it).
RepeatCounts fix_repeats(PolygonSoup& s, std::vector<std::int32_t>* carry = nullptr);

}  // namespace spheremorph::detail
