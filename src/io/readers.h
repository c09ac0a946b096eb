// Per-format parsers behind parse_soup (io.cpp dispatches). Each throws Error with `name` as file.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph::detail {

PolygonSoup parse_obj(std::string_view bytes, const std::string& name, const ReadOptions& options);
PolygonSoup parse_off(std::string_view bytes, const std::string& name, const ReadOptions& options);
PolygonSoup parse_ply(std::string_view bytes, const std::string& name, const ReadOptions& options);
PolygonSoup parse_stl(std::string_view bytes, const std::string& name, const ReadOptions& options);
/// glTF 2.0 (.gltf JSON when `binary` is false, .glb when true) through tinygltf.
PolygonSoup parse_gltf(std::string_view bytes, bool binary, const std::string& name,
                       const ReadOptions& options, const std::string& base_dir);

/// Encoders behind encode_mesh.
std::string encode_obj(const Mesh& mesh);
std::string encode_off(const Mesh& mesh);
std::string encode_ply(const Mesh& mesh);
std::string encode_stl(const Mesh& mesh);
std::string encode_glb(const Mesh& mesh);

/// Checks that every face corner indexes a vertex of the mesh, before an encoder reads positions.
/// \throw Error(InvalidArgument) naming the first bad face and corner.
void check_faces(const Mesh& mesh, const char* format);

/// The float32 positions of a mesh (#V·3), for the formats that store float32.
/// \throw Error(NonFinite) naming the vertex when a coordinate is NaN, infinite, or outside the
/// float32 range (it would be written as infinity).
std::vector<float> float_positions(const Mesh& mesh, const char* format);

/// What a file of st_mode `mode` is, for messages: "a directory", "a FIFO (named pipe)", "a
/// character device", "a block device", "a socket", else "not a regular file".
const char* file_kind(unsigned mode);

}  // namespace spheremorph::detail
