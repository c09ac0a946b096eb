// morph_glb.cpp: a merged mesh as a glTF 2.0 binary with one morph target and an animation that
// plays it (encode_morph_glb, write_morph_glb), and the reader that gives it back
// (read_morph_glb).
//
// Layout: buffer 0 holds, each in its own view, POSITION (PA), NORMAL (of PA), the uint32
// indices, the target's POSITION and NORMAL deltas (all ARRAY_BUFFER / ELEMENT_ARRAY_BUFFER
// views), then the animation's key times and weights (views without a target, as glTF requires
// for animation data). One mesh, one node, one scene, one animation: nothing is left unused.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/vertex_normals.h"
#include "io/glb_builder.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph {

namespace {

// ---------------------------------------------------------------------------------------------
// Encoding
// ---------------------------------------------------------------------------------------------

/// Checks what the encoder relies on: a non-empty mesh, PA and PB of one size, faces indexing
/// existing vertices, and every coordinate a finite float32. \throw Error(InvalidArgument).
void check_merged(const MergedMesh& merged) {
  const Eigen::Index n = merged.PA.rows();
  if (n == 0 || merged.F.rows() == 0) {
    throw Error(ErrorCode::InvalidArgument, "morph GLB: the merged mesh is empty (" +
                                                std::to_string(n) + " vertices, " +
                                                std::to_string(merged.F.rows()) + " faces)");
  }
  if (merged.PB.rows() != n) {
    throw Error(ErrorCode::InvalidArgument, "morph GLB: the merged mesh has " + std::to_string(n) +
                                                " positions on A but " +
                                                std::to_string(merged.PB.rows()) + " on B");
  }
  for (Eigen::Index f = 0; f < merged.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = merged.F(f, k);
      if (v < 0 || v >= n) {
        throw Error(ErrorCode::InvalidArgument, "morph GLB: face " + std::to_string(f) +
                                                    " refers to vertex " + std::to_string(v) +
                                                    " of " + std::to_string(n));
      }
    }
  }
  for (const auto* P : {&merged.PA, &merged.PB}) {
    for (Eigen::Index v = 0; v < n; ++v) {
      for (int k = 0; k < 3; ++k) {
        // Compared before converting: a double outside the float range has no float32 value.
        if (!(std::fabs((*P)(v, k)) <= double{FLT_MAX})) {
          throw Error(ErrorCode::InvalidArgument,
                      std::string("morph GLB: vertex ") + std::to_string(v) + " on " +
                          (P == &merged.PA ? "A" : "B") +
                          " has a coordinate that is not a finite float32");
        }
      }
    }
  }
}

/// Checks the optional attributes of `options` against the merged mesh of `n` vertices.
/// \throw Error(InvalidArgument).
void check_extras(const MergedMesh& merged, const MorphGlbOptions& options) {
  const Eigen::Index n = merged.PA.rows();
  if (options.inbetweens.size() != options.inbetween_times.size())
    throw Error(ErrorCode::InvalidArgument,
                "morph GLB: " + std::to_string(options.inbetweens.size()) +
                    " in-between shapes and " + std::to_string(options.inbetween_times.size()) +
                    " times");
  for (std::size_t k = 0; k < options.inbetweens.size(); ++k) {
    const double t = options.inbetween_times[k];
    if (options.inbetweens[k].rows() != n)
      throw Error(ErrorCode::InvalidArgument, "morph GLB: in-between shape " + std::to_string(k) +
                                                  " has " +
                                                  std::to_string(options.inbetweens[k].rows()) +
                                                  " rows for " + std::to_string(n) + " vertices");
    if (!(t > 0 && t < 1) || (k > 0 && !(t > options.inbetween_times[k - 1])))
      throw Error(ErrorCode::InvalidArgument,
                  "morph GLB: the in-between times are not strictly increasing in (0, 1)");
  }
  if (options.sphere &&
      (merged.S.rows() != n || !merged.S.allFinite() || merged.S.cwiseAbs().maxCoeff() > 2)) {
    throw Error(ErrorCode::InvalidArgument,
                "morph GLB: _SPHERE needs " + std::to_string(n) +
                    " finite points on the unit sphere, the merged mesh has " +
                    std::to_string(merged.S.rows()));
  }
  for (const auto* r : {&options.region_a, &options.region_b}) {
    if (r->empty()) continue;
    const char* name = r == &options.region_a ? "_REGION_A" : "_REGION_B";
    if (static_cast<Eigen::Index>(r->size()) != n) {
      throw Error(ErrorCode::InvalidArgument, std::string("morph GLB: ") + name + " has " +
                                                  std::to_string(r->size()) + " ids for " +
                                                  std::to_string(n) + " vertices");
    }
    for (const std::int32_t id : *r) {
      if (id < 0 || id > (1 << 24)) {
        throw Error(ErrorCode::InvalidArgument, std::string("morph GLB: ") + name +
                                                    " holds the id " + std::to_string(id) +
                                                    ", outside 0 .. 2^24");
      }
    }
  }
}

/// The positions as float32 xyz (already checked to be in range).
std::vector<float> float_xyz(const Eigen::MatrixX3d& P) {
  std::vector<float> out(static_cast<std::size_t>(P.rows()) * 3);
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    for (int k = 0; k < 3; ++k)
      out[static_cast<std::size_t>(v) * 3 + k] = static_cast<float>(P(v, k));
  }
  return out;
}

/// Per component, the float32 delta taking `base` to `target`: their difference (exact in double
/// for float32 inputs of similar magnitude) rounded once to float32, the float nearest to the
/// exact delta, so that base + delta is as close to target as a float32 delta allows. A viewer's
/// float32 sum base + delta is then target itself whenever the difference is a float32 (e.g.
/// whenever base and target lie within a factor of 2 of each other), else within an ulp of it.
/// \throw Error(InvalidArgument) naming the vertex when a difference is out of the float32 range.
std::vector<float> deltas(const std::vector<float>& base, const std::vector<float>& target,
                          const char* what) {
  std::vector<float> out(base.size());
  for (std::size_t i = 0; i < base.size(); ++i) {
    const double diff = static_cast<double>(target[i]) - static_cast<double>(base[i]);
    if (!(std::fabs(diff) <= double{FLT_MAX})) {
      throw Error(ErrorCode::InvalidArgument, std::string("morph GLB: the ") + what +
                                                  " delta of vertex " + std::to_string(i / 3) +
                                                  " is outside the float32 range");
    }
    out[i] = static_cast<float>(diff);
  }
  return out;
}

/// Adds a float32 SCALAR accessor with min/max: animation data (`target` 0, as glTF requires for
/// it) or a vertex attribute (TINYGLTF_TARGET_ARRAY_BUFFER).
int add_scalar_accessor(tinygltf::Model& model, const std::vector<float>& values, int target = 0) {
  tinygltf::Accessor acc;
  acc.bufferView =
      detail::add_buffer_view(model, values.data(), values.size() * sizeof(float), target);
  acc.byteOffset = 0;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  acc.type = TINYGLTF_TYPE_SCALAR;
  acc.count = values.size();
  double lo = values[0], hi = values[0];
  for (const float x : values) lo = std::min<double>(lo, x), hi = std::max<double>(hi, x);
  acc.minValues = {lo};
  acc.maxValues = {hi};
  model.accessors.push_back(acc);
  return static_cast<int>(model.accessors.size()) - 1;
}

/// The morph target that holds shape k (0 for A, 1 .. K − 1 the in-betweens, K for B): target 0
/// is B, so that a tool that knows only one target still shows A -> B; the in-betweens follow in
/// order. -1 for A (no target: all weights 0).
int target_of_shape(std::size_t k, std::size_t targets) {
  if (k == 0) return -1;
  return k == targets ? 0 : static_cast<int>(k);
}

/// The animation's key times and weights for `times` (the shapes' times in [0, 1]: 0 for A, then
/// the in-betweens', then 1 for B; K = times.size() − 1 targets, in target_of_shape's order):
/// forward over the first half of `seconds`, each key at its shape's time, then back, each
/// shape's weights one-hot (A: all 0).
/// \throw Error(InvalidArgument) unless the key times are finite float32s, strictly increasing
/// (a glTF animation requires it).
void animation_keys(double seconds, const std::vector<double>& times, std::vector<float>& keys,
                    std::vector<float>& weights) {
  const bool in_range = seconds > 0 && seconds <= double{FLT_MAX};
  const std::size_t shapes = times.size(), targets = shapes - 1;
  std::vector<std::size_t> order;  // the shape of each key: 0 .. K, then K − 1 .. 0
  for (std::size_t k = 0; k < shapes; ++k) order.push_back(k);
  for (std::size_t k = targets; k-- > 0;) order.push_back(k);
  keys.clear();
  weights.clear();
  for (std::size_t i = 0; i < order.size(); ++i) {
    const double half = 0.5 * (in_range ? seconds : 0.0);
    const double at = i < shapes ? half * times[order[i]] : half + half * (1 - times[order[i]]);
    keys.push_back(static_cast<float>(at));
    const int on = target_of_shape(order[i], targets);
    for (std::size_t target = 0; target < targets; ++target)
      weights.push_back(static_cast<int>(target) == on ? 1.0f : 0.0f);
  }
  bool increasing = in_range;
  for (std::size_t i = 1; i < keys.size(); ++i) increasing = increasing && keys[i - 1] < keys[i];
  if (!increasing) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", seconds);
    throw Error(ErrorCode::InvalidArgument,
                std::string("morph GLB: the animation length ") + buf +
                    " s is not a positive float32 that separates every key time");
  }
}

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

[[noreturn]] void bad(const std::string& path, const std::string& message) {
  throw Error(ErrorCode::BadHeader, "morph GLB: " + message, Location{path});
}

/// The file's morph targets in the order of their times: by mesh.extras.targetTimes when it
/// gives `count` distinct numbers in (0, 1] (ours: B first, at 1, then the in-betweens), else
/// the file's own order (one target, or a file that says nothing: the last is B).
std::vector<std::size_t> target_order(const tinygltf::Value& extras, std::size_t count) {
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (!extras.IsObject() || !extras.Has("targetTimes")) return order;
  const tinygltf::Value& times = extras.Get("targetTimes");
  if (!times.IsArray() || times.ArrayLen() != count) return order;
  std::vector<double> t(count);
  for (std::size_t k = 0; k < count; ++k) {
    const tinygltf::Value& v = times.Get(static_cast<int>(k));
    if (!v.IsNumber()) return order;
    t[k] = v.GetNumberAsDouble();
    if (!(t[k] > 0 && t[k] <= 1)) return order;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return t[i] < t[j]; });
  for (std::size_t k = 1; k < count; ++k)
    if (!(t[order[k - 1]] < t[order[k]])) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      return order;
    }
  return order;
}

/// Accepts any image without decoding it (a morph GLB has none; only geometry is read).
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}
/// The reader touches no file but the one it was given: every external URI is refused.
bool no_file_exists(const std::string&, void*) { return false; }
std::string same_path(const std::string& path, void*) { return path; }
bool no_read(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  if (err) *err += "external files are not read";
  return false;
}
bool no_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed";
  return false;
}

/// The elements of one accessor after checking that it exists, has `type` and an allowed
/// component type, is dense, and lies inside its view and the view inside its buffer.
struct AccessorBytes {
  const unsigned char* first = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  int component_type = 0;
};

AccessorBytes checked_accessor(const tinygltf::Model& model, int index, int type,
                               const std::vector<int>& component_types, const std::string& what,
                               const std::string& path) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    bad(path, what + " refers to accessor " + std::to_string(index) + ", which does not exist");
  const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(index)];
  const std::string name = what + " (accessor " + std::to_string(index) + ")";
  if (acc.type != type) bad(path, name + " has the wrong type");
  std::size_t component = 0;
  for (const int ct : component_types) {
    if (acc.componentType == ct)
      component = static_cast<std::size_t>(
          tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(ct)));
  }
  if (component == 0 || acc.normalized) bad(path, name + " has the wrong component type");
  if (acc.sparse.isSparse) bad(path, name + " is sparse, which is not supported");
  if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size())
    bad(path, name + " has no buffer view");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    bad(path, name + ": its buffer view has no buffer");
  const std::vector<unsigned char>& buffer =
      model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    bad(path, name + ": its buffer view lies outside the buffer");
  const std::size_t element =
      component *
      static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type)));
  const std::size_t stride = view.byteStride == 0 ? element : view.byteStride;
  if (stride < element) bad(path, name + ": the byte stride is smaller than an element");
  AccessorBytes out{buffer.data() + view.byteOffset + acc.byteOffset, stride, acc.count,
                    acc.componentType};
  if (acc.count == 0) return out;
  // Each step is checked before the next is computed, so nothing can overflow.
  if (acc.byteOffset > view.byteLength || element > view.byteLength - acc.byteOffset ||
      acc.count - 1 > (view.byteLength - acc.byteOffset - element) / stride) {
    bad(path, name + ": " + std::to_string(acc.count) + " elements do not fit in its buffer view");
  }
  return out;
}

/// Reads a float32 VEC3 accessor as #count by 3 doubles.
Eigen::MatrixX3d read_vec3(const tinygltf::Model& model, int index, const std::string& what,
                           const std::string& path) {
  const AccessorBytes a = checked_accessor(model, index, TINYGLTF_TYPE_VEC3,
                                           {TINYGLTF_COMPONENT_TYPE_FLOAT}, what, path);
  if (a.count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    bad(path, what + " has more vertices than a 32-bit index can name");
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(a.count), 3);
  for (std::size_t i = 0; i < a.count; ++i) {
    float xyz[3];
    std::memcpy(xyz, a.first + i * a.stride, sizeof xyz);
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = xyz[k];
  }
  return out;
}

/// Reads a float32 SCALAR accessor of region ids: each a whole number in 0 .. 2^24.
std::vector<std::int32_t> read_ids(const tinygltf::Model& model, int index, Eigen::Index vertices,
                                   const std::string& what, const std::string& path) {
  const AccessorBytes a = checked_accessor(model, index, TINYGLTF_TYPE_SCALAR,
                                           {TINYGLTF_COMPONENT_TYPE_FLOAT}, what, path);
  if (a.count != static_cast<std::size_t>(vertices))
    bad(path, what + " has " + std::to_string(a.count) + " ids for " + std::to_string(vertices) +
                  " vertices");
  std::vector<std::int32_t> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    float x;
    std::memcpy(&x, a.first + i * a.stride, sizeof x);
    if (!(x >= 0 && x <= float(1 << 24)) || x != std::floor(x))
      bad(path, what + " " + std::to_string(i) + " is not a region id");
    out[i] = static_cast<std::int32_t>(x);
  }
  return out;
}

/// Reads the triangle indices (any unsigned component type), each checked against `vertices`.
Eigen::MatrixX3i read_triangles(const tinygltf::Model& model, int index, Eigen::Index vertices,
                                const std::string& path) {
  const AccessorBytes a = checked_accessor(
      model, index, TINYGLTF_TYPE_SCALAR,
      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
      "the indices", path);
  if (a.count % 3 != 0) bad(path, std::to_string(a.count) + " indices are not whole triangles");
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(a.count / 3), 3);
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = a.first + i * a.stride;
    std::uint64_t v = 0;
    if (a.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      v = *p;
    } else if (a.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      std::uint16_t x;
      std::memcpy(&x, p, sizeof x);
      v = x;
    } else {
      std::uint32_t x;
      std::memcpy(&x, p, sizeof x);
      v = x;
    }
    if (v >= static_cast<std::uint64_t>(vertices)) {
      throw Error(ErrorCode::BadIndex,
                  "morph GLB: index " + std::to_string(i) + " is " + std::to_string(v) + ", of " +
                      std::to_string(vertices) + " vertices",
                  Location{path});
    }
    F(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = static_cast<int>(v);
  }
  return F;
}

}  // namespace

GlbBytes encode_morph_glb(const MergedMesh& merged, const MorphGlbOptions& options) {
  check_merged(merged);
  check_extras(merged, options);
  std::vector<double> shape_times = {0.0};
  shape_times.insert(shape_times.end(), options.inbetween_times.begin(),
                     options.inbetween_times.end());
  shape_times.push_back(1.0);
  std::vector<float> key_times, key_weights;
  animation_keys(options.seconds, shape_times, key_times, key_weights);
  const std::vector<float> pa = float_xyz(merged.PA);
  const std::vector<float> na = detail::unit_vertex_normals(merged.PA, merged.F);

  const auto n = static_cast<std::size_t>(merged.PA.rows());
  const std::size_t targets = options.inbetweens.size() + 1;
  // The buffer's exact size up front (positions and normals, each target's two deltas, the
  // indices, the sphere and region attributes, the animation keys, 4-byte alignment), so that it
  // never regrows: a regrowth would hold the old and the doubled buffer at once.
  const std::size_t region_bytes =
      (options.region_a.empty() ? 0 : n * 4) + (options.region_b.empty() ? 0 : n * 4);
  tinygltf::Model model = detail::new_glb_model(
      n * (2 + 2 * targets) * 12 + static_cast<std::size_t>(merged.F.rows()) * 12 +
      (options.sphere ? n * 12 : 0) + region_bytes + (key_times.size() + key_weights.size()) * 4 +
      4 * (8 + 2 * targets));
  const int position = detail::add_vec3_accessor(model, pa, TINYGLTF_TARGET_ARRAY_BUFFER);
  const int normal = detail::add_vec3_accessor(model, na, TINYGLTF_TARGET_ARRAY_BUFFER);
  const int indices = detail::add_index_accessor(model, merged.F);
  // Each target (B, then the in-betweens: target_of_shape): its position and normal deltas
  // from A.
  std::vector<std::map<std::string, int>> target_attributes;
  for (std::size_t k = 0; k < targets; ++k) {
    const Eigen::MatrixX3d& shape = k == 0 ? merged.PB : options.inbetweens[k - 1];
    const std::vector<float> p = float_xyz(shape);
    const std::vector<float> normals = detail::unit_vertex_normals(shape, merged.F);
    const int target_position =
        detail::add_vec3_accessor(model, deltas(pa, p, "position"), TINYGLTF_TARGET_ARRAY_BUFFER);
    const int target_normal = detail::add_vec3_accessor(model, deltas(na, normals, "normal"),
                                                        TINYGLTF_TARGET_ARRAY_BUFFER);
    target_attributes.push_back({{"POSITION", target_position}, {"NORMAL", target_normal}});
  }
  const int mesh_index = detail::add_mesh_node(model, position, normal, indices);

  tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(mesh_index)];
  mesh.name = options.mesh_name;
  // The node shows A until the animation (or a user) moves the weights.
  mesh.weights.assign(targets, 0.0);
  mesh.primitives[0].targets = target_attributes;
  // Custom attributes (glTF: application-specific, `_` first) after everything else, so that a
  // file without them has the same layout as before.
  std::map<std::string, int>& attributes = mesh.primitives[0].attributes;
  if (options.sphere) {
    attributes["_SPHERE"] =
        detail::add_vec3_accessor(model, float_xyz(merged.S), TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  for (const auto* r : {&options.region_a, &options.region_b}) {
    if (r->empty()) continue;
    const std::vector<float> ids(r->begin(), r->end());
    attributes[r == &options.region_a ? "_REGION_A" : "_REGION_B"] =
        add_scalar_accessor(model, ids, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  // Where three.js (GLTFLoader) and Blender's importer look for the names of morph targets.
  // targetTimes (ours): the t of each target, for viewers that play the in-betweens in order.
  tinygltf::Value::Array names{tinygltf::Value(options.target_name)}, times{tinygltf::Value(1.0)};
  for (const double t : options.inbetween_times) {
    char name[64];
    std::snprintf(name, sizeof name, "t=%.4g", t);
    names.emplace_back(std::string(name));
    times.emplace_back(t);
  }
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(std::move(names));
  extras["targetTimes"] = tinygltf::Value(std::move(times));
  mesh.extras = tinygltf::Value(std::move(extras));
  const int node = static_cast<int>(model.nodes.size()) - 1;
  model.nodes[static_cast<std::size_t>(node)].name = options.mesh_name;

  // From A through each target to B and back, linearly, so that a viewer's looping playback is
  // seamless (one target: the weight 0 -> 1 -> 0).
  tinygltf::AnimationSampler sampler;
  sampler.input = add_scalar_accessor(model, key_times);
  sampler.output = add_scalar_accessor(model, key_weights);
  sampler.interpolation = "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = node;
  channel.target_path = "weights";
  tinygltf::Animation animation;
  animation.name = options.mesh_name;
  animation.samplers.push_back(sampler);
  animation.channels.push_back(channel);
  model.animations.push_back(std::move(animation));

  return detail::serialize_glb(std::move(model));
}

void write_morph_glb(const std::string& path, const MergedMesh& merged,
                     const MorphGlbOptions& options) {
  write_file_atomically(path, encode_morph_glb(merged, options).pieces());
}

MorphGlbContents read_morph_glb(const std::string& path) {
  std::string bytes = read_file(path);
  // The library's glTF reader checks the container, the JSON and every accessor of the base
  // mesh before tinygltf is trusted with the file (tinygltf checks little on its own).
  parse_soup(bytes, Format::Glb, path);

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_image, nullptr);
  loader.SetFsCallbacks(
      tinygltf::FsCallbacks{&no_file_exists, &same_path, &no_read, &no_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn,
                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), "")) {
    bad(path, "tinygltf cannot load it: " + err.substr(0, 500));
  }
  std::string().swap(bytes);  // the model holds its own copy of the buffer (gigabytes at 1M + 1M)
  if (model.meshes.empty()) bad(path, "the file has no mesh");
  const tinygltf::Mesh& mesh = model.meshes[0];
  if (mesh.primitives.size() != 1)
    bad(path, "mesh 0 has " + std::to_string(mesh.primitives.size()) + " primitives, not 1");
  const tinygltf::Primitive& prim = mesh.primitives[0];
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
    bad(path, "the primitive's mode is " + std::to_string(prim.mode) + ", not triangles");
  if (prim.targets.empty()) bad(path, "the primitive has no morph target");
  const auto base_it = prim.attributes.find("POSITION");
  if (base_it == prim.attributes.end()) bad(path, "the primitive has no POSITION");
  if (prim.indices < 0) bad(path, "the primitive has no indices");

  MorphGlbContents out;
  out.base = read_vec3(model, base_it->second, "POSITION", path);
  std::vector<Eigen::MatrixX3d> shapes;  // in the file's order
  for (std::size_t k = 0; k < prim.targets.size(); ++k) {
    const std::string what = "morph target " + std::to_string(k);
    const auto delta_it = prim.targets[k].find("POSITION");
    if (delta_it == prim.targets[k].end()) bad(path, what + " has no POSITION");
    const Eigen::MatrixX3d delta = read_vec3(model, delta_it->second, what + "'s POSITION", path);
    if (delta.rows() != out.base.rows()) {
      bad(path, what + " has " + std::to_string(delta.rows()) + " positions, the base " +
                    std::to_string(out.base.rows()));
    }
    shapes.push_back(out.base + delta);
  }
  const std::vector<std::size_t> order = target_order(mesh.extras, prim.targets.size());
  for (const std::size_t k : order) out.targets.push_back(std::move(shapes[k]));
  out.target = out.targets.back();
  out.F = read_triangles(model, prim.indices, out.base.rows(), path);
  if (mesh.extras.IsObject()) {
    const tinygltf::Value& names = mesh.extras.Get("targetNames");
    const int last = static_cast<int>(order.back());
    if (names.IsArray() && static_cast<int>(names.ArrayLen()) > last && names.Get(last).IsString())
      out.target_name = names.Get(last).Get<std::string>();
  }
  out.animations = static_cast<int>(model.animations.size());
  // The viewer's optional attributes (encode_morph_glb's options).
  if (const auto it = prim.attributes.find("_SPHERE"); it != prim.attributes.end()) {
    out.sphere = read_vec3(model, it->second, "_SPHERE", path);
    if (out.sphere.rows() != out.base.rows())
      bad(path, "_SPHERE has " + std::to_string(out.sphere.rows()) + " points, the base " +
                    std::to_string(out.base.rows()));
  }
  if (const auto it = prim.attributes.find("_REGION_A"); it != prim.attributes.end())
    out.region_a = read_ids(model, it->second, out.base.rows(), "_REGION_A", path);
  if (const auto it = prim.attributes.find("_REGION_B"); it != prim.attributes.end())
    out.region_b = read_ids(model, it->second, out.base.rows(), "_REGION_B", path);
  return out;
}

}  // namespace spheremorph
