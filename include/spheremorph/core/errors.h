// errors.h: the one error vocabulary of spheremorph.
//
// Every failure the library reports is an `Error` (an exception) carrying a stable `ErrorCode`, a
// message that says what is wrong, and a `Location` that says where (file, line or byte offset).
// Validation problems that are not exceptions (a mesh that reads fine but is not usable) are
// `Diagnostic`s with the same codes. The names returned by `error_code_name` ("NOT_CLOSED", ...)
// and the numbers of the enum are part of the public contract: they appear in JSON reports and
// in docs/errors.md, and never change meaning.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "spheremorph/core/names.h"

namespace spheremorph {

/// Stable error codes. Never renumber; append new codes at the end.
enum class ErrorCode : int {
  Io = 1,                  ///< IO: a file cannot be opened, read, written or renamed
  UnknownFormat = 2,       ///< UNKNOWN_FORMAT: neither the content nor the extension names a format
  Empty = 3,               ///< EMPTY: empty file, or no vertices / no faces
  Truncated = 4,           ///< TRUNCATED: the data ends before a record does
  TooLarge = 5,            ///< TOO_LARGE: a count larger than the file, or over a configured limit
  BadNumber = 6,           ///< BAD_NUMBER: a malformed or out-of-range number
  BadHeader = 7,           ///< BAD_HEADER: a malformed, missing or unsupported header item
  NonFinite = 8,           ///< NONFINITE: a NaN or infinite coordinate
  BadIndex = 9,            ///< BAD_INDEX: index 0 (OBJ), out of range, or before the first vertex
  IndexOverflow = 10,      ///< INDEX_OVERFLOW: an index too large for any integer type we use
  FewIndices = 11,         ///< FEW_INDICES: a polygon with fewer than 3 distinct indices
  BadPolygon = 12,         ///< BAD_POLYGON: a polygon that cannot be triangulated validly
  TooFew = 13,             ///< TOO_FEW: fewer than 4 vertices or 4 faces
  NotClosed = 14,          ///< NOT_CLOSED: boundary edges (holes)
  NonManifoldEdge = 15,    ///< NONMANIFOLD_EDGE: an edge with more than two faces
  NonManifoldVertex = 16,  ///< NONMANIFOLD_VERTEX: a vertex with more than one fan of faces
  Components = 17,         ///< COMPONENTS: more than one connected component
  Genus = 18,              ///< GENUS: genus other than 0
  NonOrientable = 19,      ///< NON_ORIENTABLE: the surface cannot be oriented
  InconsistentOrientation = 20,  ///< INCONSISTENT_ORIENTATION: neighbouring faces disagree
  DuplicateFace = 21,            ///< DUPLICATE_FACE: two faces on the same vertex set
  ZeroArea = 22,                 ///< ZERO_AREA: a face whose corners are exactly collinear
  ZeroVolume = 23,       ///< ZERO_VOLUME: a closed surface enclosing no volume (a flat sheet)
  RepairFailed = 24,     ///< REPAIR_FAILED: an opt-in repair could not make the mesh usable
  InvalidArgument = 25,  ///< INVALID_ARGUMENT: a bad option or parameter
  Internal = 26,         ///< INTERNAL: a broken internal invariant (a bug: please report it)
  MapFailed = 27,        ///< MAP_FAILED: an initial sphere map collapsed, stalled or left folds
  NotCertified = 28,     ///< NOT_CERTIFIED: a sphere map failed its certificate (names the faces)
  OverlayFailed = 29,    ///< OVERLAY_FAILED: a merged mesh failed an invariant check (names it)
  RenderFailed = 30,     ///< RENDER_FAILED: no off-screen OpenGL ES 3 context (EGL) could be made
  Timeout = 31,          ///< TIMEOUT: the run took longer than --timeout (names the stage)
  OutOfRange = 32,       ///< OUT_OF_RANGE: coordinates a float32 output (.glb, .stl) cannot hold
};

/// The stable upper-case names of the codes, e.g. "NOT_CLOSED".
inline constexpr auto kErrorCodeNames = make_name_table<ErrorCode>({
    {ErrorCode::Io, "IO"},
    {ErrorCode::UnknownFormat, "UNKNOWN_FORMAT"},
    {ErrorCode::Empty, "EMPTY"},
    {ErrorCode::Truncated, "TRUNCATED"},
    {ErrorCode::TooLarge, "TOO_LARGE"},
    {ErrorCode::BadNumber, "BAD_NUMBER"},
    {ErrorCode::BadHeader, "BAD_HEADER"},
    {ErrorCode::NonFinite, "NONFINITE"},
    {ErrorCode::BadIndex, "BAD_INDEX"},
    {ErrorCode::IndexOverflow, "INDEX_OVERFLOW"},
    {ErrorCode::FewIndices, "FEW_INDICES"},
    {ErrorCode::BadPolygon, "BAD_POLYGON"},
    {ErrorCode::TooFew, "TOO_FEW"},
    {ErrorCode::NotClosed, "NOT_CLOSED"},
    {ErrorCode::NonManifoldEdge, "NONMANIFOLD_EDGE"},
    {ErrorCode::NonManifoldVertex, "NONMANIFOLD_VERTEX"},
    {ErrorCode::Components, "COMPONENTS"},
    {ErrorCode::Genus, "GENUS"},
    {ErrorCode::NonOrientable, "NON_ORIENTABLE"},
    {ErrorCode::InconsistentOrientation, "INCONSISTENT_ORIENTATION"},
    {ErrorCode::DuplicateFace, "DUPLICATE_FACE"},
    {ErrorCode::ZeroArea, "ZERO_AREA"},
    {ErrorCode::ZeroVolume, "ZERO_VOLUME"},
    {ErrorCode::RepairFailed, "REPAIR_FAILED"},
    {ErrorCode::InvalidArgument, "INVALID_ARGUMENT"},
    {ErrorCode::Internal, "INTERNAL"},
    {ErrorCode::MapFailed, "MAP_FAILED"},
    {ErrorCode::NotCertified, "NOT_CERTIFIED"},
    {ErrorCode::OverlayFailed, "OVERLAY_FAILED"},
    {ErrorCode::RenderFailed, "RENDER_FAILED"},
    {ErrorCode::Timeout, "TIMEOUT"},
    {ErrorCode::OutOfRange, "OUT_OF_RANGE"},
});

/// The stable upper-case name of a code, e.g. "NOT_CLOSED" ("UNKNOWN" for a value the enum does
/// not name). Never throws.
inline const char* error_code_name(ErrorCode code) { return kErrorCodeNames.name(code, "UNKNOWN"); }

/// The stages of the pipeline, in the order a morph runs them. An error thrown by a function that
/// runs several stages (morph_meshes) says which one failed; a caller that runs the first and
/// last stages itself (the CLI reads, validates and exports) uses the same names.
enum class Stage { None, Read, Validate, MapA, MapB, Overlay, Check, Export, Features };

/// "read", "validate", "map A", "map B", "overlay", "check", "export" (and "" for None): the
/// names reports use (`failed_stage`) and progress callbacks receive.
inline constexpr auto kStageNames = make_name_table<Stage>({
    {Stage::None, ""},
    {Stage::Read, "read"},
    {Stage::Validate, "validate"},
    {Stage::MapA, "map A"},
    {Stage::MapB, "map B"},
    {Stage::Overlay, "overlay"},
    {Stage::Check, "check"},
    {Stage::Export, "export"},
    {Stage::Features, "features"},
});
/// The name of `stage` in kStageNames. Never throws.
inline const char* stage_name(Stage stage) { return kStageNames.name(stage); }

/// Where something is. Fields that are unknown stay at their defaults.
struct Location {
  std::string file;        ///< file name as given by the user ("" when parsing bytes)
  std::int64_t line = -1;  ///< 1-based line in a text file, or -1
  std::int64_t byte = -1;  ///< 0-based byte offset in the file, or -1
};

/// "file:12", "file (byte 4096)", "file", or "" — the prefix used in messages. Never throws.
std::string format_location(const Location& where);

/// A problem found in a mesh that was read successfully (validation), or a warning.
struct Diagnostic {
  ErrorCode code;
  std::string
      message;  ///< what and where, e.g. "3 boundary edges in 1 loop; first edges: (1,2) ..."
};

/// The exception every library function throws on failure.
class Error : public std::runtime_error {
 public:
  /// what() is "<location>: <CODE>: <message>" (no location prefix when `where` is empty).
  /// Never throws.
  Error(ErrorCode code, const std::string& message, Location where = {});
  /// The code. Never throws.
  ErrorCode code() const { return code_; }
  /// Where the problem is (defaults when unknown). Never throws.
  const Location& where() const { return where_; }
  /// The message without the location and code prefix. Never throws.
  const std::string& message() const { return message_; }
  /// The pipeline stage that failed, when the thrower ran several (Stage::None otherwise).
  /// Never throws.
  Stage stage() const { return stage_; }
  /// The same error, marked as coming from `stage` (what() does not change). Never throws.
  Error in_stage(Stage stage) const {
    Error e = *this;
    e.stage_ = stage;
    return e;
  }

 private:
  ErrorCode code_;
  Location where_;
  std::string message_;
  Stage stage_ = Stage::None;
};

/// Formats up to `limit` ids as "a, b, c, ... (N in all)"; the tail appears only when `total`
/// exceeds the ids shown. Never throws.
std::string format_ids(const std::vector<std::int64_t>& ids, std::int64_t total,
                       std::size_t limit = 20);

}  // namespace spheremorph
