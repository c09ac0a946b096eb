// glb_builder.h: building blocks for GLB files (tinygltf models), shared by the GLB mesh writer
// (glb_write.cpp) and the morph exporter.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <string>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/io/glb_bytes.h"

namespace spheremorph::detail {

/// A model with the asset block and one (empty) buffer, the one a GLB stores in its BIN chunk;
/// `reserve` bytes are set aside for it (growing a large buffer costs copies).
tinygltf::Model new_glb_model(std::size_t reserve);

/// Appends bytes to buffer 0 at a 4-byte aligned offset as a new buffer view; returns its index.
/// `target` is TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, or 0.
int add_buffer_view(tinygltf::Model& model, const void* data, std::size_t size, int target);

/// Adds a float32 VEC3 accessor over xyz (3·n floats) with its own view and min/max (glTF requires
/// them for POSITION and morph-target positions). Returns the accessor index.
int add_vec3_accessor(tinygltf::Model& model, const std::vector<float>& xyz, int target);

/// Adds the faces as a uint32 SCALAR index accessor (ELEMENT_ARRAY_BUFFER); returns its index.
int add_index_accessor(tinygltf::Model& model, const Eigen::MatrixX3i& F);

/// The float32 positions of a mesh (#V·3). \throw Error(NonFinite) for a coordinate that is not a
/// finite float32; Error(InvalidArgument) for a face index outside the vertices.
std::vector<float> glb_positions(const Mesh& mesh);

/// Area-weighted unit vertex normals (float32 xyz, #V·3). A vertex whose faces' normals cancel (or
/// that has no face) gets +z, since glTF requires unit normals.
std::vector<float> vertex_normals(const Mesh& mesh);

/// Adds a mesh with one TRIANGLES primitive, a node showing it and a default scene holding the
/// node (normal < 0: no NORMAL). Returns the mesh index.
int add_mesh_node(tinygltf::Model& model, int position, int normal, int indices);

/// Serialises a model as GLB (buffer 0 becomes the BIN chunk; its bytes are moved out of the
/// model, never copied).
/// \throw Error(InvalidArgument) when the result would exceed the 4 GiB a GLB can hold.
/// \throw Error(Internal) when a buffer other than 0 has data or tinygltf cannot serialise it.
GlbBytes serialize_glb(tinygltf::Model&& model);

}  // namespace spheremorph::detail
