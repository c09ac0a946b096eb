// landmarks.h: the --landmarks file of morph: one pair per line, "iA iB" (0-based vertex ids of
// the files A and B as written), '#' starts a comment, blank lines are ignored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "log.h"
#include "spheremorph/features/remap.h"
#include "spheremorph/prepare/repair.h"

namespace spheremorph::cli {

/// One line of the file: the two ids as written and the line number.
struct LandmarkLine {
  std::int64_t a = 0, b = 0;
  std::int64_t line = 0;
};

/// Reads and parses the file; false (after logging "FILE:LINE: what") when it cannot be read, a
/// line is not two non-negative integers, or an id repeats on either side.
bool read_landmarks(const std::string& path, const Log& log, std::vector<LandmarkLine>& out);

/// The landmarks in the prepared meshes' vertex ids (the lossless fixes may renumber vertices);
/// false (after logging "FILE:LINE: what") for an id that is not a vertex of its file or was
/// merged away by a fix.
bool landmark_pairs(const std::string& path, const std::vector<LandmarkLine>& lines,
                    const PolygonSoup& prepared_a, const PolygonSoup& prepared_b,
                    std::int64_t file_vertices_a, std::int64_t file_vertices_b, const Log& log,
                    std::vector<VertexPair>& out);

}  // namespace spheremorph::cli
