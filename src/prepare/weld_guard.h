// The lossless "weld" fix of prepare(): merging the vertices at exactly equal positions, but only
// where the merge keeps every edge and vertex manifold, so that a fix never turns a usable mesh
// into an unusable one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::detail {

/// What weld_exact did.
struct GuardedWeld {
  std::int64_t merged = 0;      ///< vertices merged away
  std::int64_t kept_apart = 0;  ///< positions whose vertices all stay apart
  std::int64_t per_sheet = 0;   ///< positions welded into one vertex per sheet of faces
  std::int64_t pinch = 0;       ///< of those, positions where one vertex would be pinched
  std::int64_t edge = 0;  ///< ... where it would be on an edge of more than two faces (or both)
  std::vector<std::string>
      examples;  ///< the first few: "vertices 3 (line 5), 9 (line 11) kept apart"
  /// Vertices that a plain weld of every equal position would have merged away, but this one did
  /// not.
  std::int64_t left = 0;
};

/// The lossless "weld" fix: merges referenced vertices at exactly equal positions (exact_classes)
/// into the smallest of them, keeping every other vertex and the order, except where merging
/// would create a non-manifold vertex or edge that was not there (judged on the faces that stay
/// after the fix for faces that repeat an index, as apply_fixes runs it next). Such a position
/// is welded into one vertex per sheet of faces that meets there (the fans of the merged vertex)
/// when that is manifold, else its vertices stay apart; positions with a vertex that is
/// non-manifold already are welded as before. Repeated until no merge creates a non-manifold
/// element (each round demotes a position, so at most twice the number of positions rounds;
/// one or two on real meshes). `soup` must have explicit vertex_original and face_original.
GuardedWeld weld_exact(PolygonSoup& soup);

}  // namespace spheremorph::detail
