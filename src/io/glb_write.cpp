// glb_write.cpp: the GLB mesh writer and the tinygltf building blocks it is made of
// (detail/glb_builder.h).
#include <Eigen/Geometry>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/glb_builder.h"
#include "io/readers.h"

namespace spheremorph::detail {

/// A model with the asset block and one (empty) buffer, the one a GLB stores in its BIN chunk;
/// `reserve` bytes are set aside for it (growing a large buffer costs copies).
tinygltf::Model new_glb_model(std::size_t reserve) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "spheremorph";
  model.buffers.emplace_back();
  model.buffers[0].data.reserve(reserve);
  return model;
}

/// Appends bytes to buffer 0 at a 4-byte aligned offset as a new buffer view; returns its index.
/// `target` is TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, or 0.
int add_buffer_view(tinygltf::Model& model, const void* data, std::size_t size, int target) {
  std::vector<unsigned char>& buf = model.buffers[0].data;
  buf.resize((buf.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buf.size();
  view.byteLength = size;
  view.target = target;
  const auto* bytes = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), bytes, bytes + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

/// Adds a float32 VEC3 accessor over xyz (3·n floats) with its own view; min/max are set (glTF
/// requires them for POSITION and morph-target positions). Returns the accessor index.
int add_vec3_accessor(tinygltf::Model& model, const std::vector<float>& xyz, int target) {
  tinygltf::Accessor acc;
  acc.bufferView = add_buffer_view(model, xyz.data(), xyz.size() * sizeof(float), target);
  acc.byteOffset = 0;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  acc.type = TINYGLTF_TYPE_VEC3;
  acc.count = xyz.size() / 3;
  acc.minValues.assign(3, 0.0);
  acc.maxValues.assign(3, 0.0);
  for (std::size_t i = 0; i < acc.count; ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      const double x = xyz[i * 3 + k];
      if (i == 0 || x < acc.minValues[k]) acc.minValues[k] = x;
      if (i == 0 || x > acc.maxValues[k]) acc.maxValues[k] = x;
    }
  }
  model.accessors.push_back(acc);
  return static_cast<int>(model.accessors.size()) - 1;
}

/// Adds the faces as a uint32 SCALAR index accessor (ELEMENT_ARRAY_BUFFER); returns its index.
int add_index_accessor(tinygltf::Model& model, const Eigen::MatrixX3i& F) {
  std::vector<std::uint32_t> indices(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      indices[static_cast<std::size_t>(f) * 3 + k] = static_cast<std::uint32_t>(F(f, k));
  }
  tinygltf::Accessor acc;
  acc.bufferView = add_buffer_view(model, indices.data(), indices.size() * sizeof(std::uint32_t),
                                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  acc.byteOffset = 0;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  acc.type = TINYGLTF_TYPE_SCALAR;
  acc.count = indices.size();
  model.accessors.push_back(acc);
  return static_cast<int>(model.accessors.size()) - 1;
}

std::vector<float> glb_positions(const Mesh& mesh) {
  check_faces(mesh, "GLB");
  return float_positions(mesh, "GLB");
}

/// Area-weighted unit vertex normals (float32 xyz). A vertex whose faces' normals cancel (or that
/// has no face) gets +z, since glTF requires unit normals.
std::vector<float> vertex_normals(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> N(static_cast<std::size_t>(mesh.V.rows()), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = twice the area
    for (int k = 0; k < 3; ++k) N[static_cast<std::size_t>(mesh.F(f, k))] += n;
  }
  std::vector<float> out(static_cast<std::size_t>(mesh.V.rows()) * 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    Eigen::Vector3d n = N[static_cast<std::size_t>(v)];
    // Rescale first so that tiny or huge sums normalise without underflow or overflow.
    const double m = n.cwiseAbs().maxCoeff();
    if (m > 0 && std::isfinite(m)) {
      n /= m;
      n.normalize();
    } else {
      n = Eigen::Vector3d::UnitZ();
    }
    for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(v) * 3 + k] = static_cast<float>(n(k));
  }
  return out;
}

/// Adds a mesh with one TRIANGLES primitive, a node showing it and a default scene holding the
/// node. Returns the mesh index (a later exporter adds morph targets to its primitive).
int add_mesh_node(tinygltf::Model& model, int position, int normal, int indices) {
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = position;
  if (normal >= 0) prim.attributes["NORMAL"] = normal;
  prim.indices = indices;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = static_cast<int>(model.meshes.size()) - 1;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  model.scenes.push_back(scene);
  model.defaultScene = static_cast<int>(model.scenes.size()) - 1;
  return node.mesh;
}

namespace {

void put_u32(std::string& out, std::uint32_t x) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xff));
}

std::uint32_t get_u32(const std::string& in, std::size_t at) {
  std::uint32_t x = 0;
  for (int k = 3; k >= 0; --k) x = x << 8 | static_cast<unsigned char>(in[at + k]);
  return x;
}

}  // namespace

/// Serialises a model as GLB (buffer 0 becomes the BIN chunk).
/// tinygltf writes the JSON of the model with buffer 0 emptied, and the container (a 12-byte
/// header, the JSON chunk, the BIN chunk) is put together here around the buffer's own bytes,
/// which are moved, never copied: tinygltf would copy them into a chunk of its own and then into
/// its stream, and joining them into one string would copy them once more, each a whole file
/// at once, which set the peak memory of a whole morph.
/// \throw Error(InvalidArgument) when the result would exceed the 4 GiB a GLB can hold.
GlbBytes serialize_glb(tinygltf::Model&& model) {
  GlbBytes out;
  if (!model.buffers.empty()) out.bin = std::move(model.buffers[0].data);
  for (std::size_t b = 1; b < model.buffers.size(); ++b) {
    if (!model.buffers[b].data.empty())
      throw Error(ErrorCode::Internal, "GLB: only buffer 0 can be stored in a GLB");
  }
  const std::vector<unsigned char>& bin = out.bin;
  if (bin.size() > (std::uint64_t{1} << 32) - (std::uint64_t{1} << 20)) {
    throw Error(ErrorCode::InvalidArgument,
                "cannot write GLB: " + std::to_string(bin.size()) + " bytes of data, over 4 GiB");
  }
  model.buffers[0].data.clear();
  tinygltf::TinyGLTF writer;
  std::ostringstream json_glb;
  if (!writer.WriteGltfSceneToStream(&model, json_glb, false, true)) {
    throw Error(ErrorCode::Internal, "tinygltf could not serialise the GLB");
  }
  // Its JSON chunk (tinygltf pads it with spaces), with buffer 0's true length.
  const std::string small = std::move(json_glb).str();
  if (small.size() < 20 || get_u32(small, 16) != 0x4E4F534Au)
    throw Error(ErrorCode::Internal, "tinygltf's GLB has no JSON chunk");
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(small.substr(20, get_u32(small, 12)));
  if (!json.contains("buffers") || json["buffers"].empty())
    throw Error(ErrorCode::Internal, "tinygltf's GLB has no buffer");
  json["buffers"][0]["byteLength"] = bin.size();
  std::string text = json.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  const std::size_t bin_padded = (bin.size() + 3) / 4 * 4;

  std::string& head = out.head;
  head.reserve(12 + 8 + text.size() + 8);
  head.append("glTF");
  put_u32(head, 2);
  put_u32(head,
          static_cast<std::uint32_t>(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin_padded)));
  put_u32(head, static_cast<std::uint32_t>(text.size()));
  put_u32(head, 0x4E4F534Au);  // "JSON"
  head.append(text);
  if (!bin.empty()) {
    put_u32(head, static_cast<std::uint32_t>(bin_padded));
    put_u32(head, 0x004E4942u);  // "BIN\0"
    out.tail.assign(bin_padded - bin.size(), '\0');
  }
  return out;
}

std::string encode_glb(const Mesh& mesh) {
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0) {
    throw Error(ErrorCode::Empty, "cannot write GLB: the mesh has " +
                                      std::to_string(mesh.V.rows()) + " vertices and " +
                                      std::to_string(mesh.F.rows()) + " faces");
  }
  const std::vector<float> positions = glb_positions(mesh);
  tinygltf::Model model = new_glb_model(static_cast<std::size_t>(mesh.V.rows()) * 24 +
                                        static_cast<std::size_t>(mesh.F.rows()) * 12 + 16);
  const int position = add_vec3_accessor(model, positions, TINYGLTF_TARGET_ARRAY_BUFFER);
  const int normal = add_vec3_accessor(model, vertex_normals(mesh), TINYGLTF_TARGET_ARRAY_BUFFER);
  // NORMAL needs no min/max; they are harmless and keep the block reusable as it is.
  const int indices = add_index_accessor(model, mesh.F);
  add_mesh_node(model, position, normal, indices);
  return serialize_glb(std::move(model)).joined();
}

}  // namespace spheremorph::detail
