// What the user can do about the problems that no fix repairs by itself: the text that
// validate() and prepare() append to those problems' messages (docs/repair.md lists them).
#pragma once

namespace spheremorph::detail {

inline constexpr const char* kBadPolygonHint =
    "; the repair --split-degenerate-polygons splits such a polygon into triangles of non-zero "
    "area on its own corners (they may fold) or drops it, and --fill-holes closes what it drops "
    "(both in 'repair --auto')";

inline constexpr const char* kDuplicateFaceHint =
    "; the repair --remove-duplicate-faces drops both faces of a back-to-back pair and the extra "
    "copies of a face (also in 'repair --auto')";

inline constexpr const char* kZeroVolumeHint =
    ": the surface is flat or a folded or two-sided sheet (each part of it covered from both "
    "sides, as when a single-sided shell or an open sheet is closed by --fill-holes). It cannot "
    "be morphed as a solid: give the sheet a thickness (solidify it) in a modeller, or, if it has "
    "back-to-back faces, try --remove-duplicate-faces";

}  // namespace spheremorph::detail
