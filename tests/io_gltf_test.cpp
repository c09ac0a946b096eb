// Tests of the glTF reader: scenes and node transforms, primitive modes, index types, sparse and
// external buffers, and a precise error for every kind of broken file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "helpers.h"
#include "io/readers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph {
namespace {

using nlohmann::json;
using P3 = std::array<double, 3>;

constexpr int kByte = 5121, kShort = 5123, kUint = 5125, kFloat = 5126;

std::string base64(const std::string& in) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v =
        (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8) | std::uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kDigits[(v >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint8_t(in[i]) << 16;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

template <typename T>
std::string pack(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

/// Builds small glTF files: one buffer, views and accessors appended as needed.
struct Builder {
  json doc = {{"asset", {{"version", "2.0"}}},
              {"accessors", json::array()},
              {"bufferViews", json::array()},
              {"meshes", json::array()},
              {"nodes", json::array()}};
  std::string bin;

  int view(const std::string& bytes, int stride = 0) {
    while (bin.size() % 4) bin += '\0';
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    bin += bytes;
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int accessor(int view, int component_type, std::size_t count, const char* type,
               std::size_t offset = 0) {
    json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (offset) a["byteOffset"] = offset;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int positions(const std::vector<float>& xyz) {
    return accessor(view(pack(xyz)), kFloat, xyz.size() / 3, "VEC3");
  }
  template <typename T>
  int indices(const std::vector<T>& values, int component_type) {
    return accessor(view(pack(values)), component_type, values.size(), "SCALAR");
  }
  /// A mesh with the given primitives and a root node showing it (no scenes).
  int mesh(const json& primitives) {
    doc["meshes"].push_back({{"primitives", primitives}});
    const int m = static_cast<int>(doc["meshes"].size()) - 1;
    doc["nodes"].push_back({{"mesh", m}});
    return m;
  }
  static json primitive(int position, int indices = -1, int mode = 4) {
    json p = {{"attributes", {{"POSITION", position}}}, {"mode", mode}};
    if (indices >= 0) p["indices"] = indices;
    return p;
  }
  /// The .gltf text with the buffer as a data URI (`declared` overrides its byteLength).
  std::string gltf(long declared = -1) const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", declared >= 0 ? std::size_t(declared) : bin.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return d.dump();
  }
  /// The .glb bytes with the buffer in the BIN chunk.
  std::string glb() const {
    json d = doc;
    std::string b = bin;
    while (b.size() % 4) b += '\0';
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::string out = "glTF";
    auto put = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    put(2);
    put(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + b.size()));
    put(static_cast<std::uint32_t>(text.size()));
    put(0x4E4F534A);
    out += text;
    put(static_cast<std::uint32_t>(b.size()));
    put(0x004E4942);
    out += b;
    return out;
  }
};

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

PolygonSoup parse_text(const std::string& text, const std::string& base_dir = "") {
  return parse_soup(text, Format::Gltf, "t.gltf", {}, base_dir);
}

/// Runs f, expects Error with `code` and a message containing `part`; returns the error.
template <typename F>
Error expect_error(ErrorCode code, const std::string& part, F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << "message: " << e.message();
    return e;
  }
  ADD_FAILURE() << "no error thrown";
  return Error(ErrorCode::Internal, "none");
}

std::vector<std::vector<std::int32_t>> faces_of(const PolygonSoup& s) {
  std::vector<std::vector<std::int32_t>> out;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    out.emplace_back(s.face_begin(f), s.face_begin(f) + s.face_size(f));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Scenes and transforms
// ---------------------------------------------------------------------------------------------

TEST(GltfRead, HierarchyWithMatrixAndTrsOfTheDefaultSceneOnly) {
  const PolygonSoup s = read_soup(test::corpus("gltf/hierarchy.gltf"));
  ASSERT_EQ(s.vertex_count(), 9);  // nodes 1, 2, 3; node 4 is only in scene 1
  ASSERT_EQ(s.face_count(), 3);
  EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}));
  // Node 1: T(10,0,0) · (matrix: scale 2, then +(0,5,0)).
  EXPECT_EQ(s.positions[0], (P3{10, 5, 0}));
  EXPECT_EQ(s.positions[1], (P3{12, 5, 0}));
  EXPECT_EQ(s.positions[2], (P3{10, 7, 0}));
  // Node 2, child of node 1: rotate 90° about z after scaling z by 3.
  const P3 want[3] = {{10, 5, 0}, {10, 7, 0}, {8, 5, 0}};
  for (int v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.positions[3 + v][k], want[v][k], 1e-12);
  }
  // Node 3: translation only, exact.
  EXPECT_EQ(s.positions[6], (P3{10, 0, 0}));
  EXPECT_EQ(s.positions[7], (P3{11, 0, 0}));
  EXPECT_EQ(s.positions[8], (P3{10, 1, 0}));
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.name, test::corpus("gltf/hierarchy.gltf"));
}

TEST(GltfRead, WithoutScenesEveryRootNodeCounts) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));                       // node 0, a root
  b.doc["nodes"].push_back({{"mesh", 0}, {"translation", {0, 0, 5}}});  // node 1, a root
  b.doc["nodes"].push_back({{"children", {3}}});                        // node 2, a root
  b.doc["nodes"].push_back({{"mesh", 0}, {"scale", {2, 2, 2}}});        // node 3, child of 2
  const PolygonSoup s = parse_text(b.gltf());
  ASSERT_EQ(s.face_count(), 3);
  EXPECT_EQ(s.positions[3], (P3{0, 0, 5}));
  EXPECT_EQ(s.positions[7], (P3{2, 0, 0}));
}

TEST(GltfRead, SceneZeroWhenNoDefaultScene) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["nodes"].push_back({{"mesh", 0}, {"translation", {1, 0, 0}}});
  b.doc["scenes"] = json::array({{{"nodes", {1}}}, {{"nodes", {0}}}});
  const PolygonSoup s = parse_text(b.gltf());
  ASSERT_EQ(s.vertex_count(), 3);
  EXPECT_EQ(s.positions[0], (P3{1, 0, 0}));
}

TEST(GltfRead, MirroringTransformKeepsTheOutsideOutside) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["nodes"][0]["scale"] = {-1, 1, 1};
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{0, 2, 1}}));
  EXPECT_EQ(s.positions[1], (P3{-1, 0, 0}));
}

TEST(GltfRead, NodeCycleIsBadHeader) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["nodes"][0]["children"] = {1};
  b.doc["nodes"].push_back({{"children", {2}}});
  b.doc["nodes"].push_back({{"children", {1}}});
  b.doc["scenes"] = json::array({{{"nodes", {0}}}});
  expect_error(ErrorCode::BadHeader, "node 1 is reached twice", [&] { parse_text(b.gltf()); });
}

TEST(GltfRead, BadNodeFieldsAreBadHeader) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  // (A node with both 'matrix' and TRS cannot be detected: tinygltf drops the TRS.)
  Builder bad_matrix = b;
  bad_matrix.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  expect_error(ErrorCode::BadHeader, "node 0: 'matrix' has 15 numbers, not 16",
               [&] { parse_text(bad_matrix.gltf()); });
  Builder short_t = b;
  short_t.doc["nodes"][0]["translation"] = {1, 2};
  expect_error(ErrorCode::BadHeader, "node 0: 'translation' has 2 numbers",
               [&] { parse_text(short_t.gltf()); });
  Builder bad_mesh = b;
  bad_mesh.doc["nodes"][0]["mesh"] = 3;
  expect_error(ErrorCode::BadHeader, "node 0 refers to mesh 3",
               [&] { parse_text(bad_mesh.gltf()); });
  Builder bad_child = b;
  bad_child.doc["nodes"][0]["children"] = {7};
  bad_child.doc["scenes"] = json::array({{{"nodes", {0}}}});
  expect_error(ErrorCode::BadHeader, "node 7 does not exist",
               [&] { parse_text(bad_child.gltf()); });
}

// ---------------------------------------------------------------------------------------------
// Primitives
// ---------------------------------------------------------------------------------------------

TEST(GltfRead, NonIndexedTriangles) {
  Builder b;
  const int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 6, 5, 5, 5, 6, 5});
  b.mesh(json::array({Builder::primitive(pos)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {3, 4, 5}}));
  EXPECT_EQ(s.positions[4], (P3{6, 5, 5}));
}

TEST(GltfRead, Uint8Uint16AndUint32IndicesAcrossPrimitives) {
  Builder b;
  const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const int p8 = b.positions(quad);
  const int i8 = b.indices<std::uint8_t>({0, 1, 2, 0, 2, 3}, kByte);
  const int p16 = b.positions(quad);
  const int i16 = b.indices<std::uint16_t>({3, 2, 1}, kShort);
  const int p32 = b.positions(quad);
  const int i32 = b.indices<std::uint32_t>({1, 3, 0}, kUint);
  b.mesh(json::array(
      {Builder::primitive(p8, i8), Builder::primitive(p16, i16), Builder::primitive(p32, i32)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(s.vertex_count(), 12);  // no welding: each primitive brings its own vertices
  EXPECT_EQ(faces_of(s),
            (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {0, 2, 3}, {7, 6, 5}, {9, 11, 8}}));
}

TEST(GltfRead, TriangleStripAndFan) {
  Builder b;
  const int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
  const int idx = b.indices<std::uint16_t>({0, 1, 2, 3, 4}, kShort);
  b.mesh(json::array({Builder::primitive(pos, idx, 5), Builder::primitive(pos, idx, 6)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(faces_of(s),
            (std::vector<std::vector<std::int32_t>>{{0, 1, 2},
                                                    {1, 3, 2},
                                                    {2, 3, 4},  // strip
                                                    {6, 7, 5},
                                                    {7, 8, 5},
                                                    {8, 9, 5}}));  // fan, vertices 5..9
}

TEST(GltfRead, PointsAndLinesAreSkippedWithOneWarning) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos, -1, 0), Builder::primitive(pos, -1, 1),
                      Builder::primitive(pos), Builder::primitive(pos, -1, 3)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(s.face_count(), 1);
  EXPECT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], "glTF: skipped 3 point/line primitive(s)");
}

TEST(GltfRead, SparsePositionsReplaceTheBase) {
  Builder b;
  const int base_view = b.view(pack(kTriangle));
  const int idx_view = b.view(pack(std::vector<std::uint8_t>{2, 0, 0, 0}));
  const int val_view = b.view(pack(std::vector<float>{7, 8, 9}));
  const int pos = b.accessor(base_view, kFloat, 3, "VEC3");
  b.doc["accessors"][pos]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", idx_view}, {"componentType", kByte}}},
      {"values", {{"bufferView", val_view}}}};
  b.mesh(json::array({Builder::primitive(pos)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(s.positions[1], (P3{1, 0, 0}));
  EXPECT_EQ(s.positions[2], (P3{7, 8, 9}));
}

TEST(GltfRead, StridedPositions) {
  Builder b;
  // x y z pad, three times: stride 16.
  const int view = b.view(pack(std::vector<float>{0, 0, 0, -1, 2, 0, 0, -1, 0, 3, 0, -1}), 16);
  const int pos = b.accessor(view, kFloat, 3, "VEC3");
  b.mesh(json::array({Builder::primitive(pos)}));
  const PolygonSoup s = parse_text(b.gltf());
  EXPECT_EQ(s.positions[1], (P3{2, 0, 0}));
  EXPECT_EQ(s.positions[2], (P3{0, 3, 0}));
}

TEST(GltfRead, ImagesAreNotDecoded) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  // Not a PNG at all: a decoding loader would fail.
  b.doc["images"] = json::array({{{"uri", "data:image/png;base64,AAAAAAAA"}}});
  EXPECT_EQ(parse_text(b.gltf()).face_count(), 1);
}

// ---------------------------------------------------------------------------------------------
// GLB
// ---------------------------------------------------------------------------------------------

TEST(GlbRead, ByteOffsetsOfTheBinChunk) {
  Builder b;
  const int pos = b.positions(kTriangle);
  const int idx = b.indices<std::uint16_t>({0, 1, 2}, kShort);
  b.mesh(json::array({Builder::primitive(pos, idx)}));
  const std::string glb = b.glb();
  const PolygonSoup s = parse_soup(glb, Format::Unknown, "t.glb");
  ASSERT_EQ(s.face_count(), 1);
  EXPECT_EQ(s.positions[2], (P3{0, 1, 0}));
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, glb.data() + 12, 4);
  const std::int64_t bin = 28 + json_size;
  ASSERT_EQ(s.source_kind, SourceKind::ByteOffset);
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{bin, bin + 12, bin + 24}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{bin + 36}));
}

TEST(GlbRead, HeaderProblemsAtTheirByteOffsets) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  const std::string glb = b.glb();
  const auto parse = [](const std::string& bytes) {
    return parse_soup(bytes, Format::Glb, "t.glb");
  };
  Error e = expect_error(ErrorCode::Truncated, "the header declares",
                         [&] { parse(glb.substr(0, glb.size() - 4)); });
  EXPECT_EQ(e.where().byte, 8);
  std::string v1 = glb;
  v1[4] = 1;
  e = expect_error(ErrorCode::BadHeader, "glTF 1.0 is not supported; convert it to glTF 2.0",
                   [&] { parse(v1); });
  EXPECT_EQ(e.where().byte, 4);
  e = expect_error(ErrorCode::Truncated, "fewer than the 20", [&] { parse(glb.substr(0, 10)); });
  // A BIN chunk that claims more than the file holds (tinygltf would read past the end).
  std::string long_bin = glb;
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, glb.data() + 12, 4);
  const std::uint32_t huge = 4096;
  std::memcpy(long_bin.data() + 20 + json_size, &huge, 4);
  e = expect_error(ErrorCode::Truncated, "the BIN chunk declares 4096 bytes",
                   [&] { parse(long_bin); });
  EXPECT_EQ(e.where().byte, 20 + json_size);
}

TEST(GlbRead, BufferLongerThanTheBinChunkIsTruncated) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  json d = b.doc;
  std::string glb = b.glb();
  // Rewrite the JSON with byteLength 40 (> 36 in the BIN chunk), same length by padding.
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, glb.data() + 12, 4);
  std::string text = glb.substr(20, json_size);
  const auto at = text.find("\"byteLength\":36}]");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 17, "\"byteLength\":40}]");
  glb.replace(20, json_size, text);
  expect_error(ErrorCode::Truncated, "buffer 0 has byteLength 40, but the BIN chunk holds 36",
               [&] { parse_soup(glb, Format::Glb, "t.glb"); });
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

TEST(GltfErrors, IndexOutOfRangeIsBadIndex) {
  Builder b;
  const int pos = b.positions(kTriangle);
  const int idx = b.indices<std::uint16_t>({0, 1, 7}, kShort);
  b.mesh(json::array({Builder::primitive(pos, idx)}));
  expect_error(ErrorCode::BadIndex,
               "mesh 0 primitive 0 indices (accessor 1): index 2 is 7, but POSITION has 3 vertices",
               [&] { parse_text(b.gltf()); });
}

TEST(GltfErrors, ViewPastTheBufferIsTruncated) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["bufferViews"][0]["byteLength"] = 48;
  b.bin += std::string(4, '\0');  // 40 bytes in the buffer, 48 claimed by the view
  expect_error(ErrorCode::Truncated,
               "bufferView 0 spans bytes [0, 48) of buffer 0, which has only 40",
               [&] { parse_text(b.gltf()); });
}

TEST(GltfErrors, AccessorPastTheViewIsTruncated) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["accessors"][0]["count"] = 4;
  expect_error(ErrorCode::Truncated, "needs 4 elements of 12 bytes", [&] { parse_text(b.gltf()); });
  b.doc["accessors"][0]["count"] = 3;
  b.doc["accessors"][0]["byteOffset"] = 4;
  expect_error(ErrorCode::Truncated, "from byte 4 of bufferView 0, which has 36",
               [&] { parse_text(b.gltf()); });
}

TEST(GltfErrors, DataUriShorterThanByteLengthIsTruncated) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  expect_error(ErrorCode::Truncated, "buffer 0 has byteLength 48, but its data URI holds 36",
               [&] { parse_text(b.gltf(48)); });
}

TEST(GltfErrors, BadBase64InADataUriIsBadHeaderNamingTheBuffer) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  json doc = json::parse(b.gltf());
  std::string uri = doc["buffers"][0]["uri"];
  const std::size_t data = uri.find(',') + 1;
  uri[data + 5] = '!';  // same length, one character outside the alphabet
  doc["buffers"][0]["uri"] = uri;
  const Error e = expect_error(ErrorCode::BadHeader, "buffer 0: its data URI is not valid base64",
                               [&] { parse_text(doc.dump()); });
  EXPECT_NE(e.message().find("character 5"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("'!'"), std::string::npos) << e.message();
  uri[data + 5] = 'A';
  doc["buffers"][0]["uri"] = uri + "===";
  expect_error(ErrorCode::BadHeader, "buffer 0: its data URI is not valid base64",
               [&] { parse_text(doc.dump()); });
}

TEST(GltfErrors, NodeInstancesAreBoundedBeforeAnythingIsDecoded) {
  // One triangle drawn by five nodes: five copies, five triangles, fifteen vertices.
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  for (int i = 0; i < 4; ++i) b.doc["nodes"].push_back({{"mesh", 0}});
  const std::string text = b.gltf();
  EXPECT_EQ(parse_text(text).face_count(), 5);
  ReadOptions faces;
  faces.max_faces = 4;
  const Error e = expect_error(ErrorCode::TooLarge, "5 node(s) with a mesh",
                               [&] { parse_soup(text, Format::Gltf, "t.gltf", faces); });
  EXPECT_NE(e.message().find("5 triangles in all, over the limit of 4 faces (--max-faces)"),
            std::string::npos)
      << e.message();
  ReadOptions vertices;
  vertices.max_vertices = 14;
  expect_error(ErrorCode::TooLarge, "15 vertices in all, over the limit of 14",
               [&] { parse_soup(text, Format::Gltf, "t.gltf", vertices); });
  ReadOptions corners;
  corners.max_corners = 14;
  expect_error(ErrorCode::TooLarge, "15 face corners in all, over the limit of 14",
               [&] { parse_soup(text, Format::Gltf, "t.gltf", corners); });
}

TEST(GltfErrors, ManyInstancesOfABigMeshFailFast) {
  // 2000 nodes drawing one mesh whose accessors claim 2^24 triangles (the data is never
  // decoded): refused from the counts alone, before any allocation for the copies.
  Builder b;
  const int pos = b.positions(kTriangle);
  const int idx =
      b.accessor(b.view(std::string(12, '\0')), kUint, 3 * (std::size_t{1} << 24), "SCALAR");
  b.mesh(json::array({Builder::primitive(pos, idx)}));
  for (int i = 1; i < 2000; ++i) b.doc["nodes"].push_back({{"mesh", 0}});
  expect_error(ErrorCode::TooLarge, "2000 node(s) with a mesh", [&] { parse_text(b.gltf()); });
}

TEST(GltfErrors, NoTrianglesIsEmpty) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos, -1, 0)}));
  expect_error(ErrorCode::Empty, "no triangles", [&] { parse_text(b.gltf()); });
  Builder none;
  none.positions(kTriangle);
  expect_error(ErrorCode::Empty, "no triangles", [&] { parse_text(none.gltf()); });
}

TEST(GltfErrors, WrongAccessorTypesAreBadHeader) {
  Builder b;
  const int pos = b.positions(kTriangle);
  const int idx = b.indices<std::uint16_t>({0, 1, 2}, kShort);
  b.mesh(json::array({Builder::primitive(pos, idx)}));
  Builder vec2 = b;
  vec2.doc["accessors"][0]["type"] = "VEC2";
  expect_error(ErrorCode::BadHeader,
               "mesh 0 primitive 0 POSITION (accessor 0) has type VEC2, expected VEC3",
               [&] { parse_text(vec2.gltf()); });
  Builder ints = b;
  ints.doc["accessors"][0]["componentType"] = kUint;
  expect_error(ErrorCode::BadHeader, "has componentType 5125", [&] { parse_text(ints.gltf()); });
  Builder float_idx = b;
  float_idx.doc["accessors"][1]["componentType"] = kFloat;
  float_idx.doc["accessors"][1]["count"] = 1;
  expect_error(ErrorCode::BadHeader, "indices (accessor 1) has componentType 5126",
               [&] { parse_text(float_idx.gltf()); });
  Builder missing = b;
  missing.doc["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}};
  expect_error(ErrorCode::BadHeader, "has no POSITION attribute",
               [&] { parse_text(missing.gltf()); });
  Builder bad_acc = b;
  bad_acc.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
  expect_error(ErrorCode::BadHeader, "refers to accessor 9, which does not exist",
               [&] { parse_text(bad_acc.gltf()); });
  Builder count = b;
  count.doc["accessors"][1]["count"] = 2;
  expect_error(ErrorCode::BadHeader, "2 corners, not a multiple of 3",
               [&] { parse_text(count.gltf()); });
  Builder mode = b;
  mode.doc["meshes"][0]["primitives"][0]["mode"] = 9;
  expect_error(ErrorCode::BadHeader, "has mode 9", [&] { parse_text(mode.gltf()); });
}

TEST(GltfErrors, TinygltfFailuresAreBadHeaderWithItsText) {
  expect_error(ErrorCode::BadHeader, "glTF: ", [&] { parse_text("{\"asset\": {\"version\": "); });
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  expect_error(ErrorCode::BadHeader, "requires the extension KHR_draco_mesh_compression",
               [&] { parse_text(b.gltf()); });
}

TEST(GltfErrors, TinygltfTextIsEscaped) {
  // A syntax error that makes the JSON parser quote the bytes it read.
  const Error e = expect_error(ErrorCode::BadHeader, "glTF: ", [&] {
    parse_text(std::string("{\"asset\": {\"version\": \"2.0\"}, \"x\": \xC3\xA9\x01") +
               std::string(1000, '\xFF') + "}");
  });
  for (const char c : e.message()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << e.message();
  EXPECT_LT(e.message().size(), 400u);
  EXPECT_NE(e.message().find("\\x"), std::string::npos) << e.message();
}

TEST(GltfErrors, DeepJsonNestingIsRefusedBeforeTinygltf) {
  // 20000 nested arrays in "extras" would overflow tinygltf's recursive parser.
  const std::string head = "{\"asset\": {\"version\": \"2.0\"}, \"extras\": ";
  const std::string deep = head + std::string(20000, '[') + std::string(20000, ']') + "}";
  // The outer object is level 1, so the 64th '[' is level 65.
  Error e = expect_error(ErrorCode::BadHeader,
                         "more than 64 levels deep at byte " + std::to_string(head.size() + 63),
                         [&] { parse_text(deep); });
  EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(head.size() + 63));
  // Brackets inside strings, escaped quotes included, do not count; 64 levels are fine.
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["extras"] = {{"s", std::string(100, '[') + "\"{{{" + std::string(100, '{')}};
  json nest = json::array();
  for (int i = 0; i < 61; ++i) nest = json::array({nest});  // 62 arrays
  b.doc["extras"]["n"] = nest;  // in the object "extras", in the root object: 64 levels
  EXPECT_EQ(parse_text(b.gltf()).face_count(), 1);
  b.doc["extras"]["n"] = json::array({nest});
  expect_error(ErrorCode::BadHeader, "more than 64 levels", [&] { parse_text(b.gltf()); });
  // In a GLB, the offset counts from the start of the file.
  Builder g;
  const int gpos = g.positions(kTriangle);
  g.mesh(json::array({Builder::primitive(gpos)}));
  g.doc["extras"] = json::array({json::array({nest})});  // 65 levels
  const std::string glb = g.glb();
  e = expect_error(ErrorCode::BadHeader, "more than 64 levels",
                   [&] { parse_soup(glb, Format::Glb, "t.glb"); });
  const auto at = static_cast<std::size_t>(e.where().byte);
  ASSERT_LT(at, glb.size());
  EXPECT_EQ(glb[at], '[');
  EXPECT_GE(at, 20u);
}

TEST(GltfErrors, CorpusFilesOfTheseProblems) {
  Error e = expect_error(ErrorCode::BadHeader, "more than 64 levels deep at byte 103",
                         [&] { read_soup(test::corpus("gltf/deep_extras.gltf")); });
  EXPECT_EQ(e.where().byte, 103);  // the 64th '[', from byte 40: level 65
  expect_error(ErrorCode::BadHeader, "glTF 1.0 is not supported",
               [&] { read_soup(test::corpus("gltf/version_1.gltf")); });
  expect_error(ErrorCode::Io,
               "buffer 0: the external file '../../../../../../tmp/x/secret.bin' lies outside",
               [&] { read_soup(test::corpus("gltf/escape_uri.gltf")); });
}

TEST(GltfErrors, Gltf1IsRefusedByName) {
  const std::string v1 =
      "{\"asset\": {\"version\": \"1.0\"}, \"meshes\": {\"m\": {\"primitives\": []}}, "
      "\"nodes\": {}, \"scene\": \"s\", \"scenes\": {\"s\": {\"nodes\": []}}}";
  expect_error(ErrorCode::BadHeader, "glTF 1.0 is not supported; convert it to glTF 2.0",
               [&] { parse_text(v1); });
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  b.doc["asset"]["version"] = "3.0";
  expect_error(ErrorCode::BadHeader, "asset.version '3.0' is not supported",
               [&] { parse_text(b.gltf()); });
  b.doc["asset"]["version"] = "2.1";
  EXPECT_EQ(parse_text(b.gltf()).face_count(), 1);
}

#ifdef SPHEREMORPH_ASSIMP_DIR  // defined where Debian's assimp-testmodels is installed
TEST(GltfErrors, AssimpGltf1SamplesAreRefusedByName) {
  namespace fs = std::filesystem;
  int seen = 0;
  for (const auto& entry : fs::recursive_directory_iterator(SPHEREMORPH_ASSIMP_DIR "/glTF")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    SCOPED_TRACE(entry.path().string());
    ++seen;
    expect_error(ErrorCode::BadHeader, "glTF 1.0 is not supported",
                 [&] { read_soup(entry.path().string()); });
  }
  EXPECT_EQ(seen, 7);  // TwoBoxes.gltf, BoxTextured (4 variants), CesiumMilkTruck, Cube_v1
}
#endif

TEST(GltfErrors, TooManyElementsIsTooLarge) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  ReadOptions small;
  small.max_vertices = 2;
  expect_error(ErrorCode::TooLarge, "POSITION (accessor 0) has 3 elements, over the limit of 2",
               [&] { parse_soup(b.gltf(), Format::Gltf, "t.gltf", small); });
}

TEST(GltfErrors, EachLimitPerAccessorAndInTotal) {
  // Two primitives of 3 vertices and one indexed triangle each.
  Builder b;
  const int pos = b.positions(kTriangle);
  const int idx = b.indices(std::vector<std::uint16_t>{0, 1, 2}, kShort);
  b.mesh(json::array({Builder::primitive(pos, idx), Builder::primitive(pos, idx)}));
  const std::string text = b.gltf();
  auto parse_with = [&](const ReadOptions& o) { return parse_soup(text, Format::Gltf, "t", o); };
  ReadOptions none;
  const PolygonSoup s = parse_with(none);
  EXPECT_EQ(s.vertex_count(), 6);
  EXPECT_EQ(s.face_count(), 2);
  ReadOptions corners;
  corners.max_corners = 2;  // the indices accessor alone
  expect_error(ErrorCode::TooLarge, "indices (accessor 1) has 3 elements, over the limit of 2",
               [&] { parse_with(corners); });
  corners.max_corners = 5;  // both primitives together
  expect_error(ErrorCode::TooLarge, "over 5 face corners (the limit), at mesh 0 primitive 1",
               [&] { parse_with(corners); });
  ReadOptions vertices;
  vertices.max_vertices = 5;
  expect_error(ErrorCode::TooLarge, "over 5 vertices (the limit), at mesh 0 primitive 1",
               [&] { parse_with(vertices); });
  ReadOptions faces;
  faces.max_faces = 1;
  expect_error(ErrorCode::TooLarge, "over 1 faces (the limit), at mesh 0 primitive 1",
               [&] { parse_with(faces); });
  ReadOptions polygon;
  polygon.max_face_corners = 3;
  EXPECT_EQ(parse_with(polygon).face_count(), 2);
  polygon.max_face_corners = 2;
  expect_error(ErrorCode::TooLarge, "over the limit of 2 corners", [&] { parse_with(polygon); });
}

// ---------------------------------------------------------------------------------------------
// External buffers
// ---------------------------------------------------------------------------------------------

/// A .gltf whose buffer is the file `bin_name` beside it.
std::string external_gltf(const Builder& b, const std::string& bin_name) {
  json d = b.doc;
  d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", bin_name}}});
  return d.dump();
}

TEST(GltfExternal, ResolvedRelativeToTheFile) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  const auto dir = test::temp_dir() / "external";
  std::filesystem::create_directories(dir / "data");
  test::write_temp("external/data/tri.bin", b.bin);
  const std::string path = test::write_temp("external/tri.gltf", external_gltf(b, "data/tri.bin"));
  const PolygonSoup s = read_soup(path);
  EXPECT_EQ(s.face_count(), 1);
  EXPECT_EQ(s.positions[1], (P3{1, 0, 0}));
  // Percent escapes in the URI name the file as it is on disk.
  test::write_temp("external/data/tri angle.bin", b.bin);
  EXPECT_EQ(parse_text(external_gltf(b, "data/tri%20angle.bin"), dir.string()).face_count(), 1);
  // Parsed from memory: no folder to resolve it in.
  expect_error(ErrorCode::Io, "refers to the external file 'data/tri.bin'",
               [&] { parse_text(external_gltf(b, "data/tri.bin")); });
  // A missing file.
  expect_error(ErrorCode::Io, "cannot open the external file",
               [&] { parse_text(external_gltf(b, "data/none.bin"), dir.string()); });
  // A file shorter than byteLength, also behind an escaped name.
  test::write_temp("external/data/short one.bin", b.bin.substr(0, 20));
  expect_error(ErrorCode::Truncated, "buffer 0 has byteLength 36, but",
               [&] { parse_text(external_gltf(b, "data/short%20one.bin"), dir.string()); });
}

TEST(GltfExternal, UrisOutsideTheFolderAreRefused) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  const auto root = test::temp_dir() / "escape";
  std::filesystem::create_directories(root / "inner");
  std::filesystem::create_directories(root / "inner2");
  const std::string secret = test::write_temp("escape/secret.bin", b.bin);
  test::write_temp("escape/inner2/tri.bin", b.bin);
  test::write_temp("escape/inner/tri.bin", b.bin);
  const std::string inner = (root / "inner").string();
  auto read_with = [&](const std::string& uri) {
    return read_soup(test::write_temp("escape/inner/t.gltf", external_gltf(b, uri)));
  };
  EXPECT_EQ(read_with("tri.bin").face_count(), 1);
  EXPECT_EQ(read_with("./../inner/tri.bin").face_count(), 1);
  // Up and out, however it is spelled: each file exists, none is read.
  std::string up;
  for (auto p = root; p.has_relative_path(); p = p.parent_path()) up += "../";
  const std::string deep = "../" + up + secret.substr(1);  // from root/inner up to "/"
  ASSERT_TRUE(std::filesystem::equivalent(root / "inner" / deep, secret));
  for (const std::string uri : {std::string("../secret.bin"), std::string("%2e%2e/secret.bin"),
                                std::string("../inner2/tri.bin"), deep}) {
    SCOPED_TRACE(uri);
    const Error e = expect_error(ErrorCode::Io, "lies outside the folder of the glTF file",
                                 [&] { read_with(uri); });
    EXPECT_NE(e.message().find("buffer 0: the external file '" + uri.substr(0, 40)),
              std::string::npos)
        << e.message();
  }
  // Absolute paths and URLs, even to a file that exists.
  for (const std::string uri : {secret, "file://" + secret, inner + "/tri.bin"}) {
    SCOPED_TRACE(uri);
    expect_error(ErrorCode::Io, "is an absolute path or URL", [&] { read_with(uri); });
  }
  // The same through a GLB whose buffer is external.
  json d = b.doc;
  d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "../secret.bin"}}});
  std::string text = d.dump();
  while (text.size() % 4) text += ' ';
  std::string glb = "glTF";
  auto put = [&](std::uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  put(2);
  put(static_cast<std::uint32_t>(20 + text.size()));
  put(static_cast<std::uint32_t>(text.size()));
  put(0x4E4F534A);
  glb += text;
  expect_error(ErrorCode::Io, "lies outside the folder",
               [&] { read_soup(test::write_temp("escape/inner/t.glb", glb)); });
}

TEST(GltfExternal, BareFileNameResolvesInTheWorkingFolder) {
  Builder b;
  const int pos = b.positions(kTriangle);
  b.mesh(json::array({Builder::primitive(pos)}));
  const auto dir = test::temp_dir() / "cwd";
  std::filesystem::create_directories(dir);
  test::write_temp("cwd/bare.bin", b.bin);
  test::write_temp("cwd/bare.gltf", external_gltf(b, "bare.bin"));
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  std::int64_t faces = -1;
  try {
    faces = read_soup("bare.gltf").face_count();
  } catch (const Error& e) {
    ADD_FAILURE() << e.what();
  }
  std::filesystem::current_path(old);
  EXPECT_EQ(faces, 1);
}

}  // namespace
}  // namespace spheremorph
