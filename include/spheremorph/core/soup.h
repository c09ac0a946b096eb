// soup.h: a polygon soup, exactly as a reader found it in a file.
//
// Readers produce a `PolygonSoup` first, before anything is changed, so that validation can
// report every problem against the file's own numbering and lines. Faces are polygons of any
// size (>= 1 corner), stored as one flat index array with offsets. Indices are always in range
// [0, positions.size()) — readers reject out-of-range indices with a located error — but may
// repeat within a face, and coordinates may be NaN or infinite (validation reports those).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace spheremorph {

/// How `vertex_source` / `face_source` locate elements in the file.
enum class SourceKind {
  None,        ///< unknown (built in memory)
  Line,        ///< 1-based line numbers (OBJ, OFF, ascii PLY, ascii STL)
  ByteOffset,  ///< 0-based byte offsets (binary PLY, binary STL, GLB)
};

struct PolygonSoup {
  std::string name;    ///< file name for messages ("" if none)
  std::string format;  ///< the format it was parsed as ("obj", "ply", ...; set by parse_soup)
  std::vector<std::array<double, 3>> positions;  ///< #V positions
  std::vector<std::int32_t> indices;             ///< all face corners, concatenated
  std::vector<std::int64_t> offsets{0};          ///< face f = indices[offsets[f], offsets[f+1])

  SourceKind source_kind = SourceKind::None;
  std::vector<std::int64_t> vertex_source;  ///< per vertex: line or byte offset (empty if unknown)
  std::vector<std::int64_t> face_source;    ///< per face: line or byte offset (empty if unknown)

  /// Ids of these elements in the file as read, when they differ (after fixes, welding, ...):
  /// vertex_original[v] is the input vertex id of v; empty means identity.
  std::vector<std::int64_t> vertex_original;
  std::vector<std::int64_t> face_original;

  /// Things the reader ignored or changed losslessly (at most one line per kind), for the log.
  std::vector<std::string> warnings;

  /// #V. Never throws.
  std::int64_t vertex_count() const { return static_cast<std::int64_t>(positions.size()); }
  /// #F. Never throws.
  std::int64_t face_count() const { return static_cast<std::int64_t>(offsets.size()) - 1; }
  /// The number of corners of face f. \pre 0 <= f < face_count(). Never throws.
  std::int64_t face_size(std::int64_t f) const { return offsets[f + 1] - offsets[f]; }
  /// The first of face f's face_size(f) corners. \pre 0 <= f < face_count(). Never throws.
  const std::int32_t* face_begin(std::int64_t f) const { return indices.data() + offsets[f]; }

  /// Appends a face of `n` corners.
  /// \pre `corners` holds n indices in [0, vertex_count()) (not checked). Never throws.
  void add_face(const std::int32_t* corners, std::int64_t n) {
    indices.insert(indices.end(), corners, corners + n);
    offsets.push_back(static_cast<std::int64_t>(indices.size()));
  }

  /// The original id of vertex v / face f (identity when no mapping is stored).
  /// \pre 0 <= v < vertex_count(), 0 <= f < face_count(). Never throws.
  std::int64_t original_vertex(std::int64_t v) const {
    return vertex_original.empty() ? v : vertex_original[v];
  }
  std::int64_t original_face(std::int64_t f) const {
    return face_original.empty() ? f : face_original[f];
  }
};

/// " (line 12)", " (byte 4096)" or "" for an element, used in messages ("" also for an id
/// without a source). Never throws.
std::string source_suffix(const PolygonSoup& soup, bool vertex, std::int64_t id);

}  // namespace spheremorph
