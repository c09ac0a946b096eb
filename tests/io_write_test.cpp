// Tests of the encoders (OBJ, OFF, PLY, STL, GLB): exact bytes where the format is fixed, and a
// round trip through write_mesh and read_soup for every writer and several meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph {
namespace {

using test::temp_dir;

/// Fan-triangulates every face of a soup (the test's own triangulation: the cube's quads are
/// convex).
PolygonSoup fan_triangulate(const PolygonSoup& in) {
  PolygonSoup out;
  out.positions = in.positions;
  for (std::int64_t f = 0; f < in.face_count(); ++f) {
    const std::int32_t* c = in.face_begin(f);
    for (std::int64_t k = 1; k + 1 < in.face_size(f); ++k) {
      const std::int32_t t[3] = {c[0], c[k], c[k + 1]};
      out.add_face(t, 3);
    }
  }
  return out;
}

Mesh cube_mesh() { return to_mesh(fan_triangulate(test::cube_quads())); }

/// A tetrahedron whose coordinates are hard to print and parse: 0.1, 1e-300, -0.0, 1e300, a
/// subnormal, and the largest double below 1.
Mesh awkward_mesh() {
  return to_mesh(test::soup_of({{0.1, 1e-300, -0.0},
                                {1e300, -0.1, 0.30000000000000004},
                                {-2.5e-310, 0.9999999999999999, 123456789.123456789},
                                {-1e300, 1e-5, -7.0}},
                               {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}));
}

/// A tetrahedron with float32-representable awkward values (-0.0, a float subnormal, near
/// FLT_MAX), for the float32 formats; no two positions are equal even when -0.0 == 0.0.
Mesh awkward_float_mesh() {
  return to_mesh(test::soup_of({{0.1, 1e-30, -0.0},
                                {3e38, -0.1, 0.30000000000000004},
                                {-1e-40, 0.9999999999999999, 123456789.123456789},
                                {-3e38, 1e-5, -7.0}},
                               {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}));
}

struct NamedMesh {
  const char* name;
  Mesh mesh;
};

std::vector<NamedMesh> exact_meshes() {
  return {{"tetrahedron", test::tetrahedron_mesh()},
          {"cube", cube_mesh()},
          {"octahedron", to_mesh(test::octahedron())},
          {"awkward", awkward_mesh()}};
}

std::vector<NamedMesh> float_meshes() {
  return {{"tetrahedron", test::tetrahedron_mesh()},
          {"cube", cube_mesh()},
          {"octahedron", to_mesh(test::octahedron())},
          {"awkward_float", awkward_float_mesh()}};
}

/// Bitwise equality, so that -0.0 and 0.0 differ.
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

/// Expects the soup to hold exactly the mesh: positions bit for bit, faces index for index.
void expect_exact(const PolygonSoup& s, const Mesh& m, const std::string& what) {
  ASSERT_EQ(s.vertex_count(), m.V.rows()) << what;
  ASSERT_EQ(s.face_count(), m.F.rows()) << what;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bits(s.positions[v][k], m.V(v, k)))
          << what << ": vertex " << v << "[" << k << "] read " << s.positions[v][k] << ", wrote "
          << m.V(v, k);
    }
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    ASSERT_EQ(s.face_size(f), 3) << what;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.face_begin(f)[k], m.F(f, k)) << what << " face " << f;
  }
}

using Tri = std::array<std::array<double, 3>, 3>;

/// A triangle's corners, float-rounded, rotated so that the smallest corner comes first (the
/// orientation is kept, so a flipped triangle does not match).
Tri canonical(Tri t, bool round) {
  if (round) {
    for (auto& p : t) {
      for (auto& x : p) x = to_float(x);
    }
  }
  const auto first = std::min_element(t.begin(), t.end()) - t.begin();
  std::rotate(t.begin(), t.begin() + first, t.end());
  return t;
}

// ---------------------------------------------------------------------------------------------
// Exact bytes
// ---------------------------------------------------------------------------------------------

TEST(EncodeObj, TetrahedronExactText) {
  EXPECT_EQ(encode_mesh(test::tetrahedron_mesh(), Format::Obj),
            "# spheremorph\n"
            "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\n"
            "f 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
}

TEST(EncodeObj, ShortestRoundTripNumbers) {
  const std::string text = encode_mesh(awkward_mesh(), Format::Obj);
  EXPECT_NE(text.find("\nv 0.1 1e-300 -0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nv 1e+300 -0.1 0.30000000000000004\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nv -2.5e-310 0.9999999999999999 123456789.12345679\n"), std::string::npos)
      << text;
}

TEST(EncodeObj, NonFiniteCoordinatesAreWrittenAsText) {
  Mesh m = test::tetrahedron_mesh();
  m.V(0, 0) = std::numeric_limits<double>::quiet_NaN();
  m.V(0, 1) = std::numeric_limits<double>::infinity();
  m.V(0, 2) = -std::numeric_limits<double>::infinity();
  const std::string text = encode_mesh(m, Format::Obj);
  EXPECT_EQ(text.substr(0, 28), "# spheremorph\nv nan inf -inf") << text;
}

TEST(EncodeOff, TetrahedronExactText) {
  EXPECT_EQ(encode_mesh(test::tetrahedron_mesh(), Format::Off),
            "OFF\n4 4 0\n"
            "1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n"
            "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n");
}

TEST(EncodePly, HeaderAndBinaryBody) {
  const Mesh m = test::tetrahedron_mesh();
  const std::string bytes = encode_mesh(m, Format::Ply);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment spheremorph\nelement vertex 4\n"
      "property double x\nproperty double y\nproperty double z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.size(), header.size() + 4 * 24 + 4 * 13);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  double y1 = 0;  // vertex 1, y
  std::memcpy(&y1, bytes.data() + header.size() + 24 + 8, 8);
  EXPECT_EQ(y1, -1.0);
  const char* face3 = bytes.data() + header.size() + 4 * 24 + 3 * 13;
  EXPECT_EQ(static_cast<unsigned char>(face3[0]), 3u);
  std::int32_t c[3];
  std::memcpy(c, face3 + 1, 12);
  EXPECT_EQ(c[0], 1);
  EXPECT_EQ(c[1], 3);
  EXPECT_EQ(c[2], 2);
}

TEST(EncodeStl, BinaryLayoutAndNormals) {
  const Mesh m = to_mesh(test::octahedron());
  const std::string bytes = encode_mesh(m, Format::Stl);
  ASSERT_EQ(bytes.size(), 84u + 50u * 8u);
  EXPECT_NE(bytes.substr(0, 5), "solid");
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  EXPECT_EQ(n, 8u);
  // Facet 0 is (+x, +y, +z): normal (1,1,1)/sqrt(3), computed in double and rounded once.
  float f[12];
  std::memcpy(f, bytes.data() + 84, sizeof f);
  const float expected = static_cast<float>(1.0 / std::sqrt(3.0));
  EXPECT_EQ(f[0], expected);
  EXPECT_EQ(f[1], expected);
  EXPECT_EQ(f[2], expected);
  EXPECT_EQ(f[3], 1.0f);   // corner 0 = vertex 0 = (1, 0, 0)
  EXPECT_EQ(f[7], 1.0f);   // corner 1 = vertex 2 = (0, 1, 0)
  EXPECT_EQ(f[11], 1.0f);  // corner 2 = vertex 4 = (0, 0, 1)
  std::uint16_t attr = 1;
  std::memcpy(&attr, bytes.data() + 84 + 48, 2);
  EXPECT_EQ(attr, 0u);
  EXPECT_EQ(sniff_format(bytes), Format::Stl);
}

TEST(EncodeStl, DegenerateFacetGetsZeroNormal) {
  Mesh m = test::tetrahedron_mesh();
  m.V.row(2) = m.V.row(1);  // face 0 = (0, 1, 2) now has two equal corners
  const std::string bytes = encode_mesh(m, Format::Stl);
  float normal[3] = {1, 1, 1};
  std::memcpy(normal, bytes.data() + 84, sizeof normal);
  EXPECT_EQ(normal[0], 0.0f);
  EXPECT_EQ(normal[1], 0.0f);
  EXPECT_EQ(normal[2], 0.0f);
}

/// The JSON chunk and the BIN chunk of a GLB.
struct GlbParts {
  nlohmann::json json;
  std::string bin;
};

GlbParts split_glb(const std::string& glb) {
  GlbParts parts;
  std::uint32_t header[5];
  std::memcpy(header, glb.data(), sizeof header);
  EXPECT_EQ(std::memcmp(glb.data(), "glTF", 4), 0);
  EXPECT_EQ(header[1], 2u);
  EXPECT_EQ(header[2], glb.size());
  EXPECT_EQ(header[3] % 4, 0u);
  parts.json = nlohmann::json::parse(glb.substr(20, header[3]));
  std::uint32_t bin_header[2];
  std::memcpy(bin_header, glb.data() + 20 + header[3], 8);
  EXPECT_EQ(bin_header[1], 0x004E4942u);
  parts.bin = glb.substr(28 + header[3], bin_header[0]);
  return parts;
}

TEST(EncodeGlb, StructureMinMaxAndUnitNormals) {
  const Mesh m = cube_mesh();
  const GlbParts g = split_glb(encode_mesh(m, Format::Glb));
  const auto& j = g.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["asset"]["generator"], "spheremorph");
  ASSERT_EQ(j["meshes"].size(), 1u);
  ASSERT_EQ(j["meshes"][0]["primitives"].size(), 1u);
  const auto& prim = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);
  ASSERT_EQ(j["nodes"].size(), 1u);
  EXPECT_EQ(j["nodes"][0]["mesh"], 0);
  EXPECT_EQ(j["scene"], 0);
  EXPECT_EQ(j["scenes"][0]["nodes"], nlohmann::json::array({0}));

  const auto& pos = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pos["componentType"], 5126);
  EXPECT_EQ(pos["type"], "VEC3");
  EXPECT_EQ(pos["count"], 8);
  EXPECT_EQ(pos["min"], nlohmann::json::array({0, 0, 0}));
  EXPECT_EQ(pos["max"], nlohmann::json::array({1, 1, 1}));

  const auto& idx = j["accessors"][prim["indices"].get<int>()];
  EXPECT_EQ(idx["componentType"], 5125);
  EXPECT_EQ(idx["type"], "SCALAR");
  EXPECT_EQ(idx["count"], 36);
  EXPECT_EQ(j["bufferViews"][idx["bufferView"].get<int>()]["target"], 34963);

  const auto& nrm = j["accessors"][prim["attributes"]["NORMAL"].get<int>()];
  EXPECT_EQ(nrm["componentType"], 5126);
  EXPECT_EQ(nrm["type"], "VEC3");
  const auto& view = j["bufferViews"][nrm["bufferView"].get<int>()];
  const std::size_t offset = view.value("byteOffset", 0u);
  ASSERT_LE(offset + 8 * 12, g.bin.size());
  for (int v = 0; v < 8; ++v) {
    float n[3];
    std::memcpy(n, g.bin.data() + offset + 12 * v, 12);
    const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
    EXPECT_NEAR(len, 1.0, 1e-6) << "vertex " << v;
    // Corner vertices of the unit cube: the normal points away from the centre in every axis.
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(n[k] > 0, m.V(v, k) > 0.5) << "vertex " << v << " axis " << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

TEST(Encode, BadFaceIndexIsInvalidArgumentForEveryFormat) {
  Mesh m = test::tetrahedron_mesh();
  m.F(2, 1) = 4;
  for (Format f : {Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Glb}) {
    try {
      encode_mesh(m, f);
      ADD_FAILURE() << format_name(f) << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << format_name(f);
      EXPECT_NE(e.message().find("face 2 corner 1 has vertex index 4"), std::string::npos)
          << e.message();
    }
  }
}

TEST(Encode, Float32FormatsRejectValuesOutsideFloat) {
  for (Format f : {Format::Stl, Format::Glb}) {
    try {
      encode_mesh(awkward_mesh(), f);
      ADD_FAILURE() << format_name(f) << ": no error";
    } catch (const Error& e) {
      // A finite double beyond float32 is out of the format's range, not a NaN (docs/limits.md).
      EXPECT_EQ(e.code(), ErrorCode::OutOfRange) << format_name(f);
      EXPECT_NE(e.message().find("vertex 1 has coordinate 1e+300"), std::string::npos)
          << e.message();
    }
  }
  Mesh nan = test::tetrahedron_mesh();
  nan.V(3, 2) = std::nan("");
  EXPECT_THROW(
      {
        try {
          encode_mesh(nan, Format::Glb);
        } catch (const Error& e) {
          EXPECT_EQ(e.code(), ErrorCode::NonFinite);
          throw;
        }
      },
      Error);
}

TEST(Encode, GltfTextAndUnknownAreNotWritable) {
  for (Format f : {Format::Gltf, Format::Unknown}) {
    try {
      encode_mesh(test::tetrahedron_mesh(), f);
      ADD_FAILURE() << format_name(f);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
  }
}

TEST(Encode, GlbOfAnEmptyMeshIsEmpty) {
  Mesh m;
  try {
    encode_mesh(m, Format::Glb);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Empty);
  }
  EXPECT_EQ(encode_mesh(m, Format::Obj), "# spheremorph\n");
  EXPECT_EQ(encode_mesh(m, Format::Stl).size(), 84u);
}

// ---------------------------------------------------------------------------------------------
// Round trips through files
// ---------------------------------------------------------------------------------------------

std::string temp_path(const std::string& name) { return (temp_dir() / name).string(); }

/// Writes with write_mesh, reads with read_soup, and expects the exact mesh back.
void exact_round_trip(const char* ext) {
  for (const auto& [name, mesh] : exact_meshes()) {
    const std::string path = temp_path(std::string("rt_") + name + "." + ext);
    write_mesh(path, mesh);
    const PolygonSoup s = read_soup(path);
    expect_exact(s, mesh, std::string(ext) + " " + name);
  }
}

TEST(RoundTrip, Obj) { exact_round_trip("obj"); }
TEST(RoundTrip, Off) { exact_round_trip("off"); }
TEST(RoundTrip, Ply) { exact_round_trip("ply"); }

TEST(RoundTrip, Glb) {
  for (const auto& [name, mesh] : float_meshes()) {
    const std::string path = temp_path(std::string("rt_") + name + ".glb");
    write_mesh(path, mesh);
    const PolygonSoup s = read_soup(path);
    Mesh rounded = mesh;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      for (int k = 0; k < 3; ++k) rounded.V(v, k) = to_float(mesh.V(v, k));
    }
    expect_exact(s, rounded, std::string("glb ") + name);
  }
}

TEST(RoundTrip, Stl) {
  for (const auto& [name, mesh] : float_meshes()) {
    const std::string path = temp_path(std::string("rt_") + name + ".stl");
    write_mesh(path, mesh);
    const PolygonSoup s = read_soup(path);
    // The reader welds the facet corners by position: every vertex comes back once.
    EXPECT_EQ(s.vertex_count(), mesh.V.rows()) << name;
    ASSERT_EQ(s.face_count(), mesh.F.rows()) << name;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      ASSERT_EQ(s.face_size(f), 3);
      Tri wrote, read;
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a) wrote[k][a] = mesh.V(mesh.F(f, k), a);
        read[k] = s.positions[s.face_begin(f)[k]];
      }
      EXPECT_EQ(canonical(read, false), canonical(wrote, true)) << name << " face " << f;
    }
  }
}

TEST(RoundTrip, ExplicitFormatOverridesTheExtension) {
  const std::string path = temp_path("explicit.txt");
  write_mesh(path, test::tetrahedron_mesh(), Format::Off);
  EXPECT_EQ(read_file(path), encode_mesh(test::tetrahedron_mesh(), Format::Off));
}

}  // namespace
}  // namespace spheremorph
