// io.h: reading polygon soups from files and writing meshes to files.
//
// Readers are strict and safe on hostile input: they never read past the buffer, check every count
// against the bytes that remain before allocating, parse numbers with range checks and without
// locale, and throw `Error` with the file and the line or byte offset of the first problem.
// Writers write to a temporary file beside the target and rename it, so a failure never leaves a
// partial file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/names.h"
#include "spheremorph/core/soup.h"

namespace spheremorph {

enum class Format { Unknown, Obj, Off, Ply, Stl, Gltf, Glb };

inline constexpr auto kFormatNames = make_name_table<Format>({
    {Format::Obj, "obj"},
    {Format::Off, "off"},
    {Format::Ply, "ply"},
    {Format::Stl, "stl"},
    {Format::Gltf, "gltf"},
    {Format::Glb, "glb"},
    {Format::Unknown, "unknown"},
});

/// "obj", "off", "ply", "stl", "gltf", "glb", or "unknown". Never throws.
inline const char* format_name(Format format) { return kFormatNames.name(format); }

/// The format named by a path's extension (case-insensitive), or Unknown. Never throws.
Format format_from_extension(std::string_view path);

/// The format recognised from the first bytes of a file (magic numbers, headers, the binary-STL
/// size rule 84 + 50·n), or Unknown when the content does not decide it. Never throws.
Format sniff_format(std::string_view bytes);

/// Limits on what a reader accepts; anything over a limit is TOO_LARGE, reported before the
/// memory for it is allocated.
struct ReadOptions {
  std::uint64_t max_file_bytes = std::uint64_t{1} << 34;  ///< 16 GiB
  std::int64_t max_vertices = std::int64_t{1} << 28;  ///< vertices per file (STL: after welding)
  std::int64_t max_faces = std::int64_t{1} << 28;     ///< faces (polygons) per file
  std::int64_t max_corners = std::int64_t{1} << 30;   ///< face corners per file, all faces together
  /// Corners of one polygon. Validating and triangulating a non-convex polygon costs time
  /// quadratic in its size, so one huge polygon could stall a run; real meshes stay far below.
  std::int64_t max_face_corners = 10000;
  /// A binary STL whose facet count at byte 80 disagrees with its size (84 + 50·n) is an error
  /// (TRUNCATED when the data is short, BAD_HEADER when it is long). With `lenient`, such a file
  /// is read as far as both agree: min(the count, the whole facets in the file) facets, with one
  /// warning naming both counts; bytes after those facets are ignored. When that minimum is 0
  /// the error stays, since nothing could be read.
  bool lenient = false;
};

/// Reads a file: the format comes from the content, else from the extension. Every error names
/// the file and, where it applies, the line or byte offset.
/// \throw Error(Io) when the file is not a regular file (a folder, FIFO, device or socket) or
///        cannot be opened or read, or a .gltf's external
///        buffer is missing or lies outside the file's folder.
/// \throw Error(UnknownFormat) when neither the content nor the extension names a format.
/// \throw Error(Empty) for an empty file, or one without vertices or faces.
/// \throw Error(TooLarge) for a file or a count over a limit of `options`, or larger than the file.
/// \throw Error(Truncated), Error(BadHeader), Error(BadNumber), Error(BadIndex),
///        Error(IndexOverflow) or Error(FewIndices) for malformed content (errors.h says which).
PolygonSoup read_soup(const std::string& path, const ReadOptions& options = {});

/// Parses bytes in memory. `name` is used in messages only; `base_dir` resolves external buffers
/// of a .gltf (empty: none allowed). Format::Unknown sniffs the content.
/// \throw Error(UnknownFormat) when `format` is Unknown and sniffing does not decide it.
/// \throw Error(Io) for a .gltf external buffer that is missing, not allowed or outside
///        `base_dir`.
/// \throw Error(Empty), Error(TooLarge), Error(Truncated), Error(BadHeader), Error(BadNumber),
///        Error(BadIndex), Error(IndexOverflow) or Error(FewIndices) as read_soup does.
PolygonSoup parse_soup(std::string_view bytes, Format format, const std::string& name,
                       const ReadOptions& options = {}, const std::string& base_dir = "");

/// Encodes a mesh: OBJ (text), OFF (text), PLY (binary little-endian), STL (binary), GLB.
/// OBJ, OFF and PLY write non-finite coordinates as they are.
/// \throw Error(InvalidArgument) for Format::Unknown or Format::Gltf, a face index that is not a
///        row of V, more faces than a binary STL can count, or a GLB over 4 GiB.
/// \throw Error(NonFinite) (STL, GLB) for a coordinate that is not a finite float32.
/// \throw Error(Empty) (GLB) for a mesh without vertices or faces.
/// \throw Error(Internal) (GLB) when tinygltf cannot serialise the model.
std::string encode_mesh(const Mesh& mesh, Format format);

/// Per-vertex values that a PLY file carries after each vertex's position, in this order: every
/// float property, every int property, then the colour (red, green, blue as uchar) if given.
struct PlyVertexProperties {
  std::vector<std::pair<std::string, Eigen::VectorXf>> floats;  ///< "property float NAME", #V each
  std::vector<std::pair<std::string, Eigen::VectorXi>> ints;    ///< "property int NAME", #V each
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3> colours;       ///< #V × 3, or no rows
};

/// The binary little-endian PLY of `mesh` with the extra per-vertex properties.
/// \throw Error(InvalidArgument) for a face index that is not a row of V, a property whose
///        length is not #V, or a property name that is empty or holds white space.
std::string encode_ply(const Mesh& mesh, const PlyVertexProperties& properties);

/// Writes a mesh atomically; the format comes from the extension unless given.
/// \throw Error(UnknownFormat) when `format` is Unknown and the extension names no writable
///        format, or for Format::Gltf.
/// \throw Error(InvalidArgument), Error(NonFinite), Error(Empty) or Error(Internal) as
///        encode_mesh, located at `path`.
/// \throw Error(Io) when writing fails.
void write_mesh(const std::string& path, const Mesh& mesh, Format format = Format::Unknown);

class StagedOutputs;  // output_files.h

/// encode_mesh of `mesh` staged for `path` in `out` (written when out.commit() runs).
/// \throw Error(InvalidArgument), Error(NonFinite), Error(Empty) or Error(Internal) as
///        encode_mesh, located at `path`; Error(Io) when the temporary file cannot be written.
void stage_mesh(StagedOutputs& out, const std::string& path, const Mesh& mesh, Format format);

/// An upper bound on the bytes of encode_mesh(mesh, Format::Obj) for a mesh of these counts
/// (every number at its longest text). Never throws.
std::uint64_t obj_bytes_bound(std::int64_t vertices, std::int64_t faces);

/// Writes bytes to `path` through a temporary file in the same folder and a rename. A path that
/// is a symbolic link is written through: its target is replaced, the link kept
/// (output_files.h).
/// \throw Error(Io) naming the path; the temporary file is removed on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);
/// The same for a file given in consecutive pieces (GlbBytes::pieces), written one after another.
void write_file_atomically(const std::string& path, const std::vector<std::string_view>& pieces);

/// Reads a whole file. What is not a regular file (a folder, a FIFO, a device, a socket) is
/// refused without opening it for a blocking read.
/// \throw Error(Io) when `path` is not a regular file or cannot be opened, sized or read.
/// \throw Error(TooLarge) when the file has more than `max_bytes` bytes.
std::string read_file(const std::string& path, std::uint64_t max_bytes = std::uint64_t{1} << 34);

}  // namespace spheremorph
