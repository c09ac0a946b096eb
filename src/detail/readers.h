// Per-format parsers behind parse_soup (io.cpp dispatches). Each throws Error with `name` as file.
#pragma once

#include <string>
#include <string_view>

#include "spheremorph/errors.h"
#include "spheremorph/io.h"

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

}  // namespace spheremorph::detail
