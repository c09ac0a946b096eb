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

/// "obj", "off", "ply", "stl", "gltf", "glb", or "unknown".
inline const char* format_name(Format format) { return kFormatNames.name(format); }

/// The format named by a path's extension (case-insensitive), or Unknown.
Format format_from_extension(std::string_view path);

/// The format recognised from the first bytes of a file (magic numbers, headers, the binary-STL
/// size rule 84 + 50·n), or Unknown when the content does not decide it.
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
};

/// Reads a file: the format comes from the content, else from the extension.
/// \throw Error(Io, UnknownFormat, Empty, Truncated, TooLarge, BadNumber, BadHeader, BadIndex, ...)
PolygonSoup read_soup(const std::string& path, const ReadOptions& options = {});

/// Parses bytes in memory. `name` is used in messages only; `base_dir` resolves external buffers
/// of a .gltf (empty: none allowed). Format::Unknown sniffs the content.
PolygonSoup parse_soup(std::string_view bytes, Format format, const std::string& name,
                       const ReadOptions& options = {}, const std::string& base_dir = "");

/// Encodes a mesh: OBJ (text), OFF (text), PLY (binary little-endian), STL (binary), GLB.
/// \throw Error(InvalidArgument) for Format::Unknown or Format::Gltf.
std::string encode_mesh(const Mesh& mesh, Format format);

/// Writes a mesh atomically; the format comes from the extension unless given.
/// \throw Error(UnknownFormat) for an unknown extension, Error(Io) when writing fails.
void write_mesh(const std::string& path, const Mesh& mesh, Format format = Format::Unknown);

/// Writes bytes to `path` through a temporary file in the same folder and a rename.
/// \throw Error(Io) naming the path; the temporary file is removed on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// Reads a whole file. \throw Error(Io) or Error(TooLarge).
std::string read_file(const std::string& path, std::uint64_t max_bytes = std::uint64_t{1} << 34);

}  // namespace spheremorph
