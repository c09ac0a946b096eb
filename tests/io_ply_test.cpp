// Tests of the PLY reader: ascii and binary round trips of every scalar type, tristrips, skipped
// elements, every located error, real files, and the assimp sample files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace {

using spheremorph::Error;
using spheremorph::ErrorCode;
using spheremorph::Format;
using spheremorph::PolygonSoup;
using spheremorph::ReadOptions;
using spheremorph::SourceKind;
using spheremorph::test::corpus;
using spheremorph::test::shared_mesh;

/// Parses PLY bytes named "t.ply".
PolygonSoup parse(const std::string& bytes, const ReadOptions& options = {}) {
  return spheremorph::parse_soup(bytes, Format::Ply, "t.ply", options);
}

/// The Error that parsing `bytes` throws (a test failure when none is thrown).
Error error_of(const std::string& bytes, const ReadOptions& options = {}) {
  return spheremorph::test::parse_error(bytes, Format::Ply, "t.ply", options);
}

/// The faces of a soup as vectors, for exact comparisons.
std::vector<std::vector<std::int32_t>> faces_of(const PolygonSoup& s) {
  std::vector<std::vector<std::int32_t>> out;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    out.emplace_back(s.face_begin(f), s.face_begin(f) + s.face_size(f));
  }
  return out;
}

enum class Enc { Ascii, Le, Be };

/// A PLY scalar type as the tests write it.
struct Type {
  const char* name;   ///< classic spelling
  const char* sized;  ///< sized spelling
  int size;
  bool is_float;
  bool is_signed;
};

constexpr Type kTypes[] = {
    {"char", "int8", 1, false, true},    {"uchar", "uint8", 1, false, false},
    {"short", "int16", 2, false, true},  {"ushort", "uint16", 2, false, false},
    {"int", "int32", 4, false, true},    {"uint", "uint32", 4, false, false},
    {"float", "float32", 4, true, true}, {"double", "float64", 8, true, true},
};

/// Appends the bytes of `v` in the byte order of `enc`.
template <class T>
void put_raw(std::string& out, T v, Enc enc) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const bool big_host = std::endian::native == std::endian::big;
  if ((enc == Enc::Be) != big_host) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

/// Appends one value of type `t` (text with a trailing blank for ascii).
void put(std::string& out, const Type& t, double v, Enc enc) {
  if (enc == Enc::Ascii) {
    char buf[64];
    if (t.is_float) {
      std::snprintf(buf, sizeof buf, "%.17g ", v);
    } else {
      std::snprintf(buf, sizeof buf, "%lld ", static_cast<long long>(v));
    }
    out += buf;
    return;
  }
  const std::string name = t.name;
  if (name == "char") put_raw(out, static_cast<std::int8_t>(v), enc);
  if (name == "uchar") put_raw(out, static_cast<std::uint8_t>(v), enc);
  if (name == "short") put_raw(out, static_cast<std::int16_t>(v), enc);
  if (name == "ushort") put_raw(out, static_cast<std::uint16_t>(v), enc);
  if (name == "int") put_raw(out, static_cast<std::int32_t>(v), enc);
  if (name == "uint") put_raw(out, static_cast<std::uint32_t>(v), enc);
  if (name == "float") put_raw(out, static_cast<float>(v), enc);
  if (name == "double") put_raw(out, v, enc);
}

/// Ends a record: a newline in ascii, nothing in binary.
void end_record(std::string& out, Enc enc) {
  if (enc == Enc::Ascii) {
    out.back() = '\n';
  }
}

const char* format_word(Enc enc) {
  return enc == Enc::Ascii ? "ascii"
         : enc == Enc::Le  ? "binary_little_endian"
                           : "binary_big_endian";
}

/// The tetrahedron of the round-trip tests, with coordinates every type can hold.
const std::vector<std::array<double, 3>> kTetraP = {{1, 2, 3}, {5, 2, 3}, {1, 6, 3}, {1, 2, 7}};
const std::vector<std::vector<std::int32_t>> kTetraF = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};

/// A PLY file of the tetrahedron (plus one quad face {0,1,2,3}) in the given encoding and types.
/// `extras` adds properties around the wanted ones (including lists) to force the general paths.
/// Fills the expected line / byte of each vertex and face record.
std::string tetra_file(Enc enc, const Type& coord, const Type& count, const Type& index,
                       bool extras, bool sized_names, std::vector<std::int64_t>& vsrc,
                       std::vector<std::int64_t>& fsrc, double frac) {
  auto tn = [&](const Type& t) { return std::string(sized_names ? t.sized : t.name); };
  std::string h = "ply\nformat " + std::string(format_word(enc)) + " 1.0\ncomment test\n";
  h += "element vertex 4\n";
  if (extras) h += "property " + tn(kTypes[3]) + " quality\n";
  h += "property " + tn(coord) + " x\nproperty " + tn(coord) + " y\n";
  if (extras) h += "property list " + tn(count) + " " + tn(kTypes[6]) + " uv\n";
  h += "property " + tn(coord) + " z\n";
  h += "element face 5\n";
  if (extras) h += "property " + tn(kTypes[0]) + " flags\n";
  h += "property list " + tn(count) + " " + tn(index) + " vertex_indices\n";
  if (extras) h += "property list " + tn(kTypes[1]) + " " + tn(kTypes[7]) + " texcoord\n";
  h += "end_header\n";
  std::int64_t line = std::count(h.begin(), h.end(), '\n') + 1;
  std::string d;
  vsrc.clear();
  fsrc.clear();
  for (std::size_t v = 0; v < kTetraP.size(); ++v) {
    vsrc.push_back(enc == Enc::Ascii ? line++ : static_cast<std::int64_t>(h.size() + d.size()));
    if (extras) put(d, kTypes[3], 65535, enc);
    put(d, coord, kTetraP[v][0] + frac, enc);
    put(d, coord, kTetraP[v][1] + frac, enc);
    if (extras) {
      put(d, count, static_cast<double>(v % 3), enc);
      for (std::size_t k = 0; k < v % 3; ++k) put(d, kTypes[6], 0.25, enc);
    }
    put(d, coord, kTetraP[v][2] + frac, enc);
    end_record(d, enc);
  }
  std::vector<std::vector<std::int32_t>> faces = kTetraF;
  faces.push_back({0, 1, 2, 3});
  for (std::size_t f = 0; f < faces.size(); ++f) {
    fsrc.push_back(enc == Enc::Ascii ? line++ : static_cast<std::int64_t>(h.size() + d.size()));
    if (extras) put(d, kTypes[0], -5, enc);
    put(d, count, static_cast<double>(faces[f].size()), enc);
    for (const auto i : faces[f]) put(d, index, i, enc);
    if (extras) {
      put(d, kTypes[1], 2, enc);
      put(d, kTypes[7], 0.5, enc);
      put(d, kTypes[7], -0.5, enc);
    }
    end_record(d, enc);
  }
  return h + d;
}

TEST(PlyReader, AsciiTetrahedronFromCorpus) {
  const PolygonSoup s = spheremorph::read_soup(corpus("ply/tetra_ascii.ply"));
  ASSERT_EQ(s.vertex_count(), 4);
  ASSERT_EQ(s.face_count(), 4);
  EXPECT_EQ(s.source_kind, SourceKind::Line);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, -1, -1}));
  EXPECT_EQ(faces_of(s),
            (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}));
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{11, 12, 13, 14}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{15, 16, 17, 18}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(PlyReader, RoundTripsEveryScalarTypeInEveryEncoding) {
  int files = 0;
  for (const Enc enc : {Enc::Ascii, Enc::Le, Enc::Be}) {
    for (const Type& coord : kTypes) {
      for (const Type& count : kTypes) {
        if (count.is_float) continue;
        for (const Type& index : kTypes) {
          for (const bool extras : {false, true}) {
            const bool sized = (files % 2) == 1;
            const double frac = coord.is_float ? 0.5 : 0.0;
            std::vector<std::int64_t> vsrc, fsrc;
            const std::string bytes =
                tetra_file(enc, coord, count, index, extras, sized, vsrc, fsrc, frac);
            SCOPED_TRACE(std::string(format_word(enc)) + " coord " + coord.name + " count " +
                         count.name + " index " + index.name + (extras ? " extras" : ""));
            const PolygonSoup s = parse(bytes);
            ++files;
            ASSERT_EQ(s.vertex_count(), 4);
            ASSERT_EQ(s.face_count(), 5);
            for (int v = 0; v < 4; ++v) {
              for (int k = 0; k < 3; ++k) EXPECT_EQ(s.positions[v][k], kTetraP[v][k] + frac);
            }
            auto expected = kTetraF;
            expected.push_back({0, 1, 2, 3});
            EXPECT_EQ(faces_of(s), expected);
            EXPECT_EQ(s.source_kind, enc == Enc::Ascii ? SourceKind::Line : SourceKind::ByteOffset);
            EXPECT_EQ(s.vertex_source, vsrc);
            EXPECT_EQ(s.face_source, fsrc);
            if (extras) {
              // The vertex extras are skipped with one warning (catalogue item 17).
              EXPECT_EQ(s.warnings, (std::vector<std::string>{
                                        "ignored vertex properties 'quality', 'uv' (element "
                                        "'vertex' at line 4; only x, y, z are read)"}));
            } else {
              EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(files, 3 * 8 * 6 * 8 * 2);
}

TEST(PlyReader, CrlfHeaderAndData) {
  const std::string bytes =
      "ply\r\nformat ascii 1.0\r\ncomment crlf\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n"
      "3 0 1 2\r\n";
  const PolygonSoup s = parse(bytes);
  EXPECT_EQ(s.vertex_count(), 3);
  EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{0, 1, 2}}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{14}));

  // A binary body after a CRLF header starts right after "end_header\r\n".
  std::string b =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n";
  const std::size_t header = b.size();
  for (int v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) put_raw(b, static_cast<float>(v == k + 1 ? 1 : 0), Enc::Le);
  }
  b += '\3';
  for (int i = 0; i < 3; ++i) put_raw(b, static_cast<std::int32_t>(i), Enc::Le);
  const PolygonSoup t = parse(b);
  EXPECT_EQ(t.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(t.vertex_source, (std::vector<std::int64_t>{static_cast<std::int64_t>(header),
                                                        static_cast<std::int64_t>(header + 12),
                                                        static_cast<std::int64_t>(header + 24)}));
  EXPECT_EQ(t.face_source, (std::vector<std::int64_t>{static_cast<std::int64_t>(header + 36)}));
}

TEST(PlyReader, TristripsAsciiAlternateOrientationAndSkipDegenerateJoints) {
  const PolygonSoup s = spheremorph::read_soup(corpus("ply/tristrips.ply"));
  // [0 1 2 3]: (0,1,2), (2,1,3). [1 3 4 4 5 2]: (1,3,4), (4,3,4) and (4,4,5) skipped, (5,4,2).
  EXPECT_EQ(faces_of(s),
            (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {2, 1, 3}, {1, 3, 4}, {5, 4, 2}}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{17, 17, 17, 17}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(PlyReader, TristripsBinaryWithUnsignedSeparatorsAndSeveralRecords) {
  for (const Enc enc : {Enc::Le, Enc::Be}) {
    std::string b = "ply\nformat " + std::string(format_word(enc)) +
                    " 1.0\nelement vertex 5\nproperty double x\nproperty double y\n"
                    "property double z\nelement tristrips 2\n"
                    "property list int uint vertex_indices\nend_header\n";
    for (int v = 0; v < 5; ++v) {
      for (int k = 0; k < 3; ++k) put_raw(b, static_cast<double>(v * 3 + k), enc);
    }
    const auto r0 = static_cast<std::int64_t>(b.size());
    const std::vector<std::uint32_t> s0 = {0, 1, 2, 3, 4, 0xffffffffu, 4, 3, 2};
    put_raw(b, static_cast<std::int32_t>(s0.size()), enc);
    for (auto i : s0) put_raw(b, i, enc);
    const auto r1 = static_cast<std::int64_t>(b.size());
    const std::vector<std::uint32_t> s1 = {1, 1, 2};  // one degenerate triangle only
    put_raw(b, static_cast<std::int32_t>(s1.size()), enc);
    for (auto i : s1) put_raw(b, i, enc);
    const PolygonSoup s = parse(b);
    EXPECT_EQ(faces_of(s),
              (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 2}}));
    EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{r0, r0, r0, r0}));
    EXPECT_EQ(s.positions[4], (std::array<double, 3>{12, 13, 14}));
    (void)r1;
  }
}

TEST(PlyReader, TristripsErrors) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  Error e = error_of(head + "4 0 1 -2 2\n");
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().line, 13);
  EXPECT_NE(e.message().find("tristrips record 0 has index -2"), std::string::npos) << e.what();
  e = error_of(head + "3 1 1 2\n");  // only a degenerate triangle: no faces at all
  EXPECT_EQ(e.code(), ErrorCode::Empty);
}

TEST(PlyReader, SkipsOtherElementsWithListsAscii) {
  const PolygonSoup s = spheremorph::read_soup(corpus("ply/other_elements.ply"));
  ASSERT_EQ(s.vertex_count(), 4);
  EXPECT_EQ(s.positions,
            (std::vector<std::array<double, 3>>{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}));
  EXPECT_EQ(faces_of(s),
            (std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{26, 27, 28, 29}));
  // Skipped elements and face properties are silent; skipped vertex properties are not.
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"ignored vertex properties 'red', 'uv' (element "
                                                  "'vertex' at line 3; only x, y, z are read)"}));
}

TEST(PlyReader, SkipsOtherElementsWithListsBinary) {
  for (const Enc enc : {Enc::Le, Enc::Be}) {
    std::string b = "ply\nformat " + std::string(format_word(enc)) +
                    " 1.0\nelement material 2\nproperty list uchar uchar name\n"
                    "property float shine\nelement vertex 3\nproperty short x\nproperty short y\n"
                    "property short z\nelement edge 1\nproperty int a\nproperty int b\n"
                    "element face 1\nproperty list ushort short vertex_index\n"
                    "element extra 2\nproperty list uint double values\nend_header\n";
    b += '\2';
    b += "ab";
    put_raw(b, 1.5f, enc);
    b += '\0';
    put_raw(b, 2.5f, enc);
    const auto v0 = static_cast<std::int64_t>(b.size());
    for (int v = 0; v < 3; ++v) {
      for (int k = 0; k < 3; ++k) put_raw(b, static_cast<std::int16_t>(-v - k), enc);
    }
    put_raw(b, static_cast<std::int32_t>(7), enc);
    put_raw(b, static_cast<std::int32_t>(8), enc);
    const auto f0 = static_cast<std::int64_t>(b.size());
    put_raw(b, static_cast<std::uint16_t>(3), enc);
    for (int i : {2, 1, 0}) put_raw(b, static_cast<std::int16_t>(i), enc);
    put_raw(b, static_cast<std::uint32_t>(2), enc);
    put_raw(b, 1.0, enc);
    put_raw(b, 2.0, enc);
    put_raw(b, static_cast<std::uint32_t>(0), enc);
    const PolygonSoup s = parse(b);
    EXPECT_EQ(s.positions,
              (std::vector<std::array<double, 3>>{{0, -1, -2}, {-1, -2, -3}, {-2, -3, -4}}));
    EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{2, 1, 0}}));
    EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{v0, v0 + 6, v0 + 12}));
    EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{f0}));
    EXPECT_TRUE(s.warnings.empty());
    // One byte cut off the last 'extra' record (which has no items) is a truncation there.
    const Error e = error_of(b.substr(0, b.size() - 1));
    EXPECT_EQ(e.code(), ErrorCode::Truncated);
    EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(b.size() - 4));
  }
}

// Catalogue item 17: vertex colours (and normals, texture coordinates, ...) are skipped with one
// warning per file that names them, in ascii and binary alike.
TEST(PlyReader, VertexPropertiesOtherThanXyzWarnOnce) {
  const std::string head =
      " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string expected =
      "ignored vertex properties 'red', 'green', 'blue', 'alpha' (element 'vertex' at line 3; "
      "only x, y, z are read)";
  const PolygonSoup a = parse("ply\nformat ascii" + head +
                              "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                              "0 1 0 0 0 255 255\n3 0 1 2\n");
  EXPECT_EQ(a.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(a.warnings, (std::vector<std::string>{expected}));
  std::string b = "ply\nformat binary_little_endian" + head;
  for (int v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) put_raw(b, static_cast<float>(v == k + 1 ? 1 : 0), Enc::Le);
    b += "\x10\x20\x30\xff";
  }
  b += '\3';
  for (int i = 0; i < 3; ++i) put_raw(b, static_cast<std::int32_t>(i), Enc::Le);
  const PolygonSoup s = parse(b);
  EXPECT_EQ(s.positions[2], (std::array<double, 3>{0, 1, 0}));
  EXPECT_EQ(s.warnings, (std::vector<std::string>{expected}));
  // One property; and past 8 names the rest are counted.
  std::string one =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty float quality\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n";
  EXPECT_EQ(parse(one).warnings,
            (std::vector<std::string>{"ignored vertex property 'quality' (element 'vertex' at "
                                      "line 3; only x, y, z are read)"}));
  std::string many = "ply\nformat ascii 1.0\nelement vertex 3\n";
  for (int k = 0; k < 10; ++k) many += "property float p" + std::to_string(k) + "\n";
  many +=
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 3; ++v)
    many += "0 0 0 0 0 0 0 0 0 0 " + std::string(v == 1   ? "1 0 0\n"
                                                 : v == 2 ? "0 1 0\n"
                                                          : "0 0 0\n");
  many += "3 0 1 2\n";
  const PolygonSoup m = parse(many);
  EXPECT_EQ(m.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(m.warnings,
            (std::vector<std::string>{"ignored vertex properties 'p0', 'p1', 'p2', 'p3', 'p4', "
                                      "'p5', 'p6', 'p7' and 2 more (element 'vertex' at line 3; "
                                      "only x, y, z are read)"}));
}

TEST(PlyReader, IntegerCoordinatesAndFloatIndices) {
  const std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\nproperty uchar y\n"
      "property short z\nelement face 1\nproperty list uchar float vertex_indices\n"
      "end_header\n-7 200 -300\n1 2 3\n4 5 6\n3 2.0 1 0\n";
  const PolygonSoup s = parse(bytes);
  EXPECT_EQ(s.positions[0], (std::array<double, 3>{-7, 200, -300}));
  EXPECT_EQ(faces_of(s), (std::vector<std::vector<std::int32_t>>{{2, 1, 0}}));
}

// ---- header errors ----------------------------------------------------------------------------

const std::string kBody =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
    "3 0 1 2\n";

TEST(PlyReader, HeaderErrorsNameTheItemAndLine) {
  struct Case {
    std::string bytes;
    std::int64_t line;
    std::string text;
  };
  const std::vector<Case> cases = {
      {"plyx\nformat ascii 1.0\n" + kBody, 1, "magic"},
      {"PLY\nformat ascii 1.0\n" + kBody, 1, "magic"},
      {"ply\nformat binary 1.0\n" + kBody, 2, "bad format 'binary'"},
      {"ply\nformat ascii 2.0\n" + kBody, 2, "version '2.0'"},
      {"ply\nformat ascii\n" + kBody, 2, "version ''"},
      {"ply\n" + kBody, 8, "no 'format' line"},
      {"ply\nformat ascii 1.0\nformat ascii 1.0\n" + kBody, 3, "second 'format'"},
      {"ply\nformat ascii 1.0\nproperty float x\n" + kBody, 3, "before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\n", 4,
       "unknown property type 'float128'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list float int x\n", 4,
       "count type of a list"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float\n", 4, "without a property name"},
      {"ply\nformat ascii 1.0\nelement vertex\n", 3, "needs a name and a count"},
      {"ply\nformat ascii 1.0\nelement vertex -3\n", 3, "bad count '-3'"},
      {"ply\nformat ascii 1.0\nelement vertex 3x\n", 3, "bad count '3x'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "element face 0\nproperty list uchar int vertex_indices\nend_header\n",
       3, "no property 'z'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property list uchar float z\nelement face 0\nend_header\n",
       3, "'z' of element 'vertex' is a list"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int indices\nend_header\n",
       7, "no list property 'vertex_indices'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty int vertex_indices\nend_header\n",
       7, "must be a list"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nelement vertex 2\n", 4, "a second element"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", 5, "no 'end_header'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.bytes.substr(0, 60));
    const Error e = error_of(c.bytes);
    EXPECT_EQ(e.code(), ErrorCode::BadHeader) << e.what();
    EXPECT_EQ(e.where().file, "t.ply");
    EXPECT_EQ(e.where().line, c.line) << e.what();
    EXPECT_NE(e.message().find(c.text), std::string::npos) << e.what();
  }
}

TEST(PlyReader, UnknownHeaderLinesAreIgnoredWithAWarning) {
  const PolygonSoup s =
      parse("ply\nformat ascii 1.0\nCreated by some exporter\nobj_info x\n" + kBody);
  EXPECT_EQ(s.face_count(), 1);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], "ignored 1 unknown header line(s), the first at line 3");
}

// ---- counts: empty and too large --------------------------------------------------------------

TEST(PlyReader, EmptyWhenThereAreNoVerticesOrNoFaces) {
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "property list uchar int vertex_indices\n";
  const std::vector<std::string> cases = {
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\n" +
          face + "end_header\n3 0 1 2\n",
      "ply\nformat ascii 1.0\n" + v3 + "end_header\n0 0 0\n1 0 0\n0 1 0\n",
      "ply\nformat ascii 1.0\n" + v3 + "element face 0\n" + face +
          "end_header\n0 0 0\n1 0 0\n0 1 0\n",
      "ply\nformat ascii 1.0\nelement face 1\n" + face + "end_header\n3 0 1 2\n",
      "ply\nformat binary_little_endian 1.0\nend_header\n",
  };
  for (const auto& c : cases) {
    const Error e = error_of(c);
    EXPECT_EQ(e.code(), ErrorCode::Empty) << e.what();
  }
}

TEST(PlyReader, HugeCountsAreTooLargeBeforeAllocation) {
  // ascii: 4e9 faces in a file of a few hundred bytes.
  Error e = error_of(spheremorph::read_file(corpus("ply/huge_face_count.ply")));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 7);
  EXPECT_NE(e.message().find("4000000000"), std::string::npos) << e.what();
  // binary: each face needs at least its 1-byte count; 100 vertices need 1200 bytes.
  const std::string vb =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4000000000\n"
      "property list uchar int vertex_indices\nend_header\n";
  e = error_of(vb + std::string(36 + 13, '\0'));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 7);
  e = error_of(
      "ply\nformat binary_big_endian 1.0\nelement vertex 100\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n" +
      std::string(1199, '\0'));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(e.message().find("only 1199 bytes"), std::string::npos) << e.what();
  // A count too large for 64 bits.
  e = error_of("ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n");
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 3);
  // A skipped element with a huge count is checked as well.
  e = error_of(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nelement edge 9000000000000000000\n"
      "property int a\nend_header\n" +
      std::string(49, '\0'));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 9);
}

TEST(PlyReader, CountsOverEachConfiguredLimitAreTooLarge) {
  ReadOptions vertices;
  vertices.max_vertices = 2;
  Error e = error_of("ply\nformat ascii 1.0\n" + kBody, vertices);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 3);  // 3 vertices > 2
  EXPECT_NE(e.message().find("over the limit of 2 vertices"), std::string::npos) << e.what();
  const std::string two_faces =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n";
  ReadOptions faces;
  faces.max_faces = 1;
  e = error_of(two_faces, faces);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 7);  // element face 2
  EXPECT_NE(e.message().find("over the limit of 1 faces"), std::string::npos) << e.what();
  ReadOptions corners;
  corners.max_corners = 5;  // 3 vertices and 1 face fit, but not 6 corners
  e = error_of(two_faces, corners);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 14);
  EXPECT_NE(e.message().find("face 1"), std::string::npos) << e.what();
  ReadOptions polygon;
  polygon.max_face_corners = 3;
  EXPECT_EQ(parse(two_faces, polygon).face_count(), 2);
  polygon.max_face_corners = 2;
  e = error_of(two_faces, polygon);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 13);
  EXPECT_NE(e.message().find("face 0 has 3 indices, over the limit of 2"), std::string::npos)
      << e.what();
}

/// True when every byte of `text` is printable ASCII.
bool printable_ascii(const std::string& text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

TEST(PlyReader, MessagesShowFileBytesEscapedAndCut) {
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f1 = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string data = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string roomy = "end_header\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n";
  struct Case {
    std::string bytes;
    ErrorCode code;
    std::int64_t line;
    std::string shown;  ///< how the file's bytes appear in the message
  };
  const std::vector<Case> cases = {
      {"ply\nformat \xC3\xA9 1.0\n" + v3 + f1 + data, ErrorCode::BadHeader, 2, "'\\xc3\\xa9'"},
      {"ply\nformat ascii 1.\x01\n" + v3 + f1 + data, ErrorCode::BadHeader, 2, "'1.\\x01'"},
      {"ply\nformat ascii 1.0\nelement v\xFF 3x\n", ErrorCode::BadHeader, 3,
       "bad count '3x' of element 'v\\xff'"},
      {"ply\nformat ascii 1.0\nelement v\xFF 99999999999999999999\n", ErrorCode::TooLarge, 3,
       "element 'v\\xff'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty fl\xFE x\n", ErrorCode::BadHeader, 4,
       "type 'fl\\xfe'"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 +
           "element e\x7F 1\nproperty list uchar int "
           "vertex_indices\nelement e\x7F 1\n",
       ErrorCode::BadHeader, 11, "a second element 'e\\x7f'"},
      {"ply\nformat ascii 1.0\n" + v3 + "element face 1\nproperty list uchar int w\xC3\xA9\n" +
           data,
       ErrorCode::BadHeader, 7, "element 'face' has no list property"},
      {"ply\nformat ascii 1.0\n" + v3 + "property float q\xC3\xA9\n" + f1 + roomy,
       ErrorCode::Truncated, 11, "before property 'q\\xc3\\xa9' of vertex 0"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 + "end_header\n0 0 0\n1 \xC3\xA9 0\n0 1 0\n3 0 1 2\n",
       ErrorCode::BadNumber, 11, "bad y coordinate '\\xc3\\xa9'"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 + "end_header\n0 0 0\n1 0 0\n0 1 0\n\xFF 0 1 2\n",
       ErrorCode::BadNumber, 13, "bad list count '\\xff'"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 \x01\x02\n",
       ErrorCode::BadNumber, 13, "bad index '\\x01\\x02'"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 + "element j\xFF 2\nproperty uchar a\n" + roomy + "7\n",
       ErrorCode::Truncated, 17, "after 1 of 2 'j\\xff' records"},
      {"ply\nformat ascii 1.0\n" + v3 + f1 + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 " +
           std::string(1 << 20, '7') + "x\n",
       ErrorCode::IndexOverflow, 13, "bad index '7777"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.shown);
    const Error e = error_of(c.bytes);
    EXPECT_EQ(e.code(), c.code) << e.what();
    EXPECT_EQ(e.where().line, c.line) << e.what();
    EXPECT_NE(e.message().find(c.shown), std::string::npos) << e.what();
    EXPECT_TRUE(printable_ascii(e.message())) << e.what();
    EXPECT_LT(e.message().size(), 300u);
  }
}

TEST(PlyReader, Utf16TextIsRefusedByName) {
  std::string text = "\xFF\xFE";
  for (const char ch : "ply\nformat ascii 1.0\n" + kBody) text += std::string{ch, '\0'};
  const Error e = error_of(text);
  EXPECT_EQ(e.code(), ErrorCode::BadHeader);
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.message(), "the file is UTF-16 encoded; save it as ASCII/UTF-8");
  EXPECT_EQ(parse("\xEF\xBB\xBFply\nformat ascii 1.0\n" + kBody).face_count(), 1);
}

// ---- data errors: ascii -----------------------------------------------------------------------

const std::string kAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReader, AsciiDataErrorsCarryCodeAndLine) {
  struct Case {
    std::string data;
    ErrorCode code;
    std::int64_t line;
    std::string text;
  };
  const std::vector<Case> cases = {
      // (Coordinates written "0.0" leave room for the shortest possible records: see below.)
      {"0.0 0.0 0.0\n1.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n3 0 2 1\n", ErrorCode::Truncated, 11,
       "property 'z' of vertex 1"},
      {"0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n", ErrorCode::Truncated, 14,
       "after 1 of 2 'face'"},
      {"0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n3 0 2\n", ErrorCode::Truncated, 14,
       "after 2 of 3"},
      // Without that room: 3 vertex lines of at least 6 bytes and 2 face lines of at least 8 ("3 a
      // b
      // c") cannot fit in the 32 bytes after the header, so the face count is refused first.
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ErrorCode::TooLarge, 7,
       "declares 2 records of at least 8 bytes each, but only 8 bytes are left"},
      {"0 0 0\n1 0 1.2.3\n0 1 0\n3 0 1 2\n3 0 2 1\n", ErrorCode::BadNumber, 11, "'1.2.3'"},
      {"0 0 0\n1 0 1e99999\n0 1 0\n3 0 1 2\n3 0 2 1\n", ErrorCode::BadNumber, 11, "1e99999"},
      {"0 0 0\n1,5 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", ErrorCode::BadNumber, 11, "'1,5'"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n-3 0 2 1\n", ErrorCode::BadNumber, 14,
       "face 1 has a negative list count -3"},
      {"0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n3 0 2 1\n", ErrorCode::BadNumber, 13, "list count 'x'"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2000000 0 2 1\n", ErrorCode::TooLarge, 14,
       "face 1 has 2000000 indices"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n5000 0 2 1\n", ErrorCode::TooLarge, 14, "face 1"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 -1 1\n", ErrorCode::BadIndex, 14,
       "face 1 has index -1, out of range [0, 3)"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 99999999999999999999\n", ErrorCode::IndexOverflow, 14,
       "face 1"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 1.5\n", ErrorCode::BadNumber, 14, "'1.5'"},
      {"0.0 0.0 0.0\n1 0 0\n0 1 0\n3 0 1 2\n0\n", ErrorCode::FewIndices, 14,
       "face 1 has 0 indices"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.data);
    const Error e = error_of(kAsciiHead + c.data);
    EXPECT_EQ(e.code(), c.code) << e.what();
    EXPECT_EQ(e.where().line, c.line) << e.what();
    EXPECT_EQ(e.where().byte, -1);
    EXPECT_NE(e.message().find(c.text), std::string::npos) << e.what();
  }
}

// Catalogue item 6: an ascii list count that its count type cannot hold (as no binary file could
// write it) is BAD_NUMBER naming the record, the count and the type.
TEST(PlyReader, AsciiListCountOverItsTypeIsBadNumber) {
  auto file = [](const std::string& count_type, int n) {
    std::string f =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list " +
        count_type + " int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" +
        std::to_string(n);
    for (int i = 0; i < n; ++i) f += " " + std::to_string(i % 3);
    return f + "\n";
  };
  Error e = error_of(file("uchar", 256));
  EXPECT_EQ(e.code(), ErrorCode::BadNumber) << e.what();
  EXPECT_EQ(e.where().line, 14);
  EXPECT_EQ(e.message(),
            "face 1 has a list count of 256 for property 'vertex_indices', more than its count "
            "type 'uchar' holds (at most 255)");
  // The type as the header spells it; each integer type's largest count.
  struct Case {
    const char* type;
    int most;
  };
  for (const Case c : {Case{"uint8", 255}, Case{"char", 127}, Case{"int8", 127},
                       Case{"short", 32767}, Case{"int16", 32767}}) {
    SCOPED_TRACE(c.type);
    ReadOptions wide;
    wide.max_face_corners = 100000;
    e = error_of(file(c.type, c.most + 1), wide);
    EXPECT_EQ(e.code(), ErrorCode::BadNumber) << e.what();
    EXPECT_NE(e.message().find("count type '" + std::string(c.type) + "' holds (at most " +
                               std::to_string(c.most) + ")"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(parse(file(c.type, c.most), wide).face_size(1), c.most);
  }
  // The largest count of the type reads fine.
  const PolygonSoup s = parse(file("uchar", 255));
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.face_size(1), 255);
  // A count over the polygon limit stays TOO_LARGE (the limit is checked first).
  e = error_of(file("uchar", 256), ReadOptions{.max_face_corners = 100});
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  // The lists of skipped properties and elements are checked too.
  std::string uv;
  for (int i = 0; i < 128; ++i) uv += " 0.5";
  e = error_of(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty list char float uv\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 0\n1 0 0 128" +
      uv + "\n0 1 0 0\n3 0 1 2\n");
  EXPECT_EQ(e.code(), ErrorCode::BadNumber) << e.what();
  EXPECT_EQ(e.where().line, 12);
  EXPECT_NE(e.message().find("vertex 1 has a list count of 128 for property 'uv'"),
            std::string::npos)
      << e.what();
}

TEST(PlyReader, AsciiCorpusErrors) {
  Error e = error_of(spheremorph::read_file(corpus("ply/index_out_of_range.ply")));
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().line, 14);
  EXPECT_NE(e.message().find("face 1 has index 3, out of range [0, 3)"), std::string::npos);
  e = error_of(spheremorph::read_file(corpus("ply/few_indices.ply")));
  EXPECT_EQ(e.code(), ErrorCode::FewIndices);
  EXPECT_EQ(e.where().line, 14);
  EXPECT_NE(e.message().find("face 1 has 2 indices"), std::string::npos);
  try {
    spheremorph::read_soup(corpus("ply/bad_magic.ply"));
    ADD_FAILURE() << "bad_magic.ply parsed";
  } catch (const Error& err) {
    EXPECT_EQ(err.code(), ErrorCode::BadHeader);
    EXPECT_EQ(err.where().line, 1);
  }
}

TEST(PlyReader, AsciiToleratesBlankLinesAndWarnsAboutExtraValues) {
  const PolygonSoup s = parse(kAsciiHead + "0 0 0 7\n\n1 0 0\n  \n0 1 0\n3 0 1 2 9\n3 0 2 1\n\n");
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{10, 12, 14}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{15, 16}));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0],
            "ignored extra values at the end of 2 record line(s), the first at line 10");
  const PolygonSoup t = parse(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\nmore\n");
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0], "ignored text after the last element, from line 15");
}

TEST(PlyReader, NanAndInfinityAreValues) {
  const PolygonSoup s = parse(kAsciiHead + "nan 0 0\n1 inf 0\n0 1 -inf\n3 0 1 2\n3 0 2 1\n");
  EXPECT_TRUE(std::isnan(s.positions[0][0]));
  EXPECT_EQ(s.positions[1][1], std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.positions[2][2], -std::numeric_limits<double>::infinity());
}

// ---- data errors: binary ----------------------------------------------------------------------

/// The tetrahedron (plus a quad) as binary little-endian float / uchar / int.
std::string binary_tetra(std::vector<std::int64_t>& vsrc, std::vector<std::int64_t>& fsrc) {
  return tetra_file(Enc::Le, kTypes[6], kTypes[1], kTypes[4], false, false, vsrc, fsrc, 0.5);
}

TEST(PlyReader, BinaryShortDataIsTruncatedAtTheRecordStart) {
  std::vector<std::int64_t> vsrc, fsrc;
  const std::string b = binary_tetra(vsrc, fsrc);
  // The last face (a quad: 17 bytes) loses two bytes.
  Error e = error_of(b.substr(0, b.size() - 2));
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_EQ(e.where().byte, fsrc.back());
  EXPECT_EQ(e.where().line, -1);
  EXPECT_NE(e.message().find("face 4 of 5"), std::string::npos) << e.what();
  // The file ends right after the count byte of face 2, or exactly before face 3: the faces left
  // cannot hold their minimum of 13 bytes (a count and 3 indices), so the header's face count is
  // refused before anything is read.
  for (const std::int64_t end : {fsrc[2] + 1, fsrc[3]}) {
    e = error_of(b.substr(0, static_cast<std::size_t>(end)));
    EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
    EXPECT_EQ(e.where().line, 8) << e.what();  // element face 5
    EXPECT_NE(e.message().find("records of at least 13 bytes"), std::string::npos) << e.what();
  }
  // Faces larger than the minimum leave room to be truncated in place: a 7-gon (29 bytes) and a
  // triangle need 26 bytes at least.
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 7\nproperty uchar x\n"
      "property uchar y\nproperty uchar z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 7; ++i) h += std::string{static_cast<char>(i), 0, 0};
  const auto f0 = static_cast<std::int64_t>(h.size());
  h += '\7';
  for (int i = 0; i < 7; ++i) put_raw(h, static_cast<std::int32_t>(i), Enc::Le);
  e = error_of(h);  // ends exactly before face 1
  EXPECT_EQ(e.code(), ErrorCode::Truncated) << e.what();
  EXPECT_EQ(e.where().byte, f0 + 29);
  EXPECT_NE(e.message().find("face 1 of 2"), std::string::npos) << e.what();
  h += '\3';
  put_raw(h, static_cast<std::int32_t>(0), Enc::Le);
  e = error_of(h);  // ends inside the indices of face 1
  EXPECT_EQ(e.code(), ErrorCode::Truncated) << e.what();
  EXPECT_EQ(e.where().byte, f0 + 29);
  put_raw(h, static_cast<std::int32_t>(1), Enc::Le);
  put_raw(h, static_cast<std::int32_t>(2), Enc::Le);
  EXPECT_EQ(parse(h).face_count(), 2);
}

TEST(PlyReader, BinaryShortVertexDataIsTooLargeOrTruncated) {
  std::vector<std::int64_t> vsrc, fsrc;
  const std::string b = binary_tetra(vsrc, fsrc);
  // The header alone cannot hold 4 vertices of 12 bytes and 5 faces of at least 13 bytes.
  Error e = error_of(b.substr(0, vsrc[3] + 5));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  // With the face element first, the vertex element is read after it and truncated in place.
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uchar int vertex_indices\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  const auto f0 = static_cast<std::int64_t>(h.size());
  h += '\3';
  for (int i = 0; i < 3; ++i) put_raw(h, static_cast<std::int32_t>(i), Enc::Le);
  h += std::string(36, '\0');
  const PolygonSoup s = parse(h);
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{f0}));
  EXPECT_EQ(s.vertex_source[0], f0 + 13);
  h += std::string(8, '\0');  // 8 bytes too many: a warning, not an error
  const PolygonSoup t = parse(h);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0],
            "ignored 8 bytes after the last element, from byte " + std::to_string(f0 + 13 + 36));
  // Two faces of at least 13 bytes each fit the size check, but the second one's list does not.
  std::string g =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  g += std::string(36, '\0');
  const auto g0 = static_cast<std::int64_t>(g.size());
  g += '\3';
  for (int i = 0; i < 3; ++i) put_raw(g, static_cast<std::int32_t>(i), Enc::Le);
  g += '\4';
  for (int i = 0; i < 3; ++i) put_raw(g, static_cast<std::int32_t>(i), Enc::Le);
  e = error_of(g);
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_EQ(e.where().byte, g0 + 13);
}

TEST(PlyReader, BinaryFaceErrorsNameTheFace) {
  std::vector<std::int64_t> vsrc, fsrc;
  std::string b = binary_tetra(vsrc, fsrc);
  std::string few = b;
  few[fsrc[1]] = '\2';
  Error e = error_of(few);
  EXPECT_EQ(e.code(), ErrorCode::FewIndices);
  EXPECT_EQ(e.where().byte, fsrc[1]);
  EXPECT_NE(e.message().find("face 1 has 2 indices"), std::string::npos) << e.what();

  std::string bad = b;
  bad[fsrc[2] + 5] = '\7';  // the second index of face 2 becomes 7
  e = error_of(bad);
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().byte, fsrc[2]);
  EXPECT_NE(e.message().find("face 2 has index 7, out of range [0, 4)"), std::string::npos);

  std::string neg = b;
  for (int k = 0; k < 4; ++k) neg[fsrc[3] + 1 + k] = '\xff';  // -1 as int32
  e = error_of(neg);
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().byte, fsrc[3]);
  EXPECT_NE(e.message().find("face 3 has index -1"), std::string::npos) << e.what();
}

/// The peak resident memory of this process in KiB (VmHWM of /proc/self/status), or -1.
std::int64_t peak_rss_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6));
  }
  return -1;
}

/// Resets the peak resident memory to the current one; false where the kernel does not allow it.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

/// A binary little-endian PLY of 3 vertices and `faces` triangles, all {0, 1, 2} except the
/// first, whose last index is `first_last`; fills the byte offset of the first face.
std::string many_triangles(std::int64_t faces, std::int32_t first_last, std::int64_t& face0) {
  std::string b =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face " +
      std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < 9; ++k) put_raw(b, k == 3 || k == 7 ? 1.0f : 0.0f, Enc::Le);
  face0 = static_cast<std::int64_t>(b.size());
  std::string tri;
  tri += '\3';
  for (std::int32_t i = 0; i < 3; ++i) put_raw(tri, i, Enc::Le);
  b.reserve(b.size() + static_cast<std::size_t>(faces) * tri.size());
  for (std::int64_t f = 0; f < faces; ++f) b += tri;
  std::memcpy(b.data() + face0 + 9, &first_last, 4);
  return b;
}

TEST(PlyReader, FaceRecordsNeedRoomForThreeIndices) {
  // 1000 faces declared, 1000 bytes of data: each could be an empty list, but a face needs a
  // count and 3 indices (13 bytes with 'list uchar int').
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar x\n"
      "property uchar y\nproperty uchar z\nelement face 1000\n"
      "property list uchar int vertex_indices\nend_header\n";
  Error e = error_of(head + std::string(9 + 1000, '\0'));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().line, 7);
  EXPECT_NE(e.message().find("1000 records of at least 13 bytes each, but only 1000 bytes"),
            std::string::npos)
      << e.what();
  e = error_of(spheremorph::read_file(corpus("ply/empty_faces.ply")));  // float coordinates
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().line, 8);
  // With 'list ushort short' the minimum is 2 + 3 * 2 bytes.
  std::string small = head;
  small.replace(small.find("list uchar int"), 14, "list ushort short");
  e = error_of(small + std::string(9 + 7999, '\0'));
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_NE(e.message().find("at least 8 bytes each"), std::string::npos) << e.what();
  // Ascii: a face line holds at least 4 values ("3 0 1 2").
  e = error_of(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 3\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n0\n0\n0\n");
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().line, 7);
}

TEST(PlyReader, BinaryFacesAllocateOnlyWhatTheyRead) {
  // 2M triangles whose first face is bad: the reader must not zero-fill room for all of them
  // (8 + 8 + 12 bytes a face, 56 MB) before it reads the first one.
  std::int64_t face0 = 0;
  const std::int64_t n = 2000000;
  const std::string b = many_triangles(n, 7, face0);
  ASSERT_TRUE(reset_peak_rss());
  const std::int64_t before = peak_rss_kib();
  ASSERT_GT(before, 0);
  const Error e = error_of(b);
  const std::int64_t grown = peak_rss_kib() - before;
  EXPECT_EQ(e.code(), ErrorCode::BadIndex) << e.what();
  EXPECT_EQ(e.where().byte, face0);
  EXPECT_LT(grown, 16 * 1024) << "peak RSS grew by " << grown << " KiB";
  // The same file without the bad index reads every face.
  const PolygonSoup s = parse(many_triangles(n, 2, face0));
  EXPECT_EQ(s.face_count(), n);
  EXPECT_EQ(s.indices.size(), static_cast<std::size_t>(3 * n));
  EXPECT_EQ(s.face_source[1], face0 + 13);
}

TEST(PlyReader, BinaryLimitsOnPolygonsAndStripTriangles) {
  std::vector<std::int64_t> vsrc, fsrc;
  const std::string b = binary_tetra(vsrc, fsrc);  // faces 0-3 triangles, face 4 a quad
  ReadOptions polygon;
  polygon.max_face_corners = 3;
  Error e = error_of(b, polygon);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().byte, fsrc[4]);
  EXPECT_NE(e.message().find("face 4 has 4 indices, over the limit of 3"), std::string::npos)
      << e.what();
  ReadOptions corners;
  corners.max_corners = 15;  // 4 triangles, then 4 more corners
  e = error_of(b, corners);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().byte, fsrc[4]);
  // Strips: the triangles count as faces as they are decoded.
  const std::string strips =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n";
  ReadOptions faces;
  faces.max_faces = 2;
  EXPECT_EQ(parse(strips, faces).face_count(), 2);
  faces.max_faces = 1;
  e = error_of(strips, faces);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  EXPECT_EQ(e.where().line, 14);
  EXPECT_NE(e.message().find("faces exceed the limit of 1"), std::string::npos) << e.what();
}

TEST(PlyReader, WrongEndiannessGivesBadIndexWithAHint) {
  std::vector<std::int64_t> vsrc, fsrc;
  std::string b = binary_tetra(vsrc, fsrc);
  const std::string le = "binary_little_endian";
  b.replace(b.find(le), le.size(), "binary_big_endian");
  const Error e = error_of(b);
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().byte, fsrc[0] - 3);
  EXPECT_NE(e.message().find("face 0 has index 16777216"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("other byte order it would be 1"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("'format' line (line 2)"), std::string::npos) << e.what();
}

// Catalogue item 7: little-endian coordinates in a file that says big-endian show as non-finite
// values; the warning points at the 'format' line. uchar indices read the same either way.
TEST(PlyReader, WrongEndiannessGivesNonFiniteCoordinatesWithAHint) {
  std::string b =
      "ply\ncomment written little-endian\nformat binary_big_endian 1.0\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nelement face 4\n"
      "property list uchar uchar vertex_indices\nend_header\n";
  for (const auto& p : kTetraP) {
    for (const double c : p) put_raw(b, static_cast<float>(c), Enc::Le);
  }
  const std::size_t x1 = b.size() - 3 * 12;              // vertex 1's x
  b.replace(x1, 4, std::string("\x7f\x80\x00\x00", 4));  // +inf read big-endian
  for (const auto& f : kTetraF) {
    b += '\3';
    for (const std::int32_t v : f) b += static_cast<char>(v);
  }
  const PolygonSoup s = parse(b);
  ASSERT_EQ(s.face_count(), 4);
  EXPECT_EQ(faces_of(s), kTetraF);
  EXPECT_EQ(s.positions[1][0], std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(s.positions[0][0]));
  EXPECT_EQ(s.warnings,
            (std::vector<std::string>{"1 vertices have NaN or infinite coordinates: is the byte "
                                      "order on the 'format' line (line 3) right?"}));
}

TEST(PlyReader, BinaryListCountsNegativeOrOverTheCap) {
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  std::string b = "ply\nformat binary_little_endian 1.0\n" + v3 +
                  "element face 1\nproperty list char int vertex_indices\nend_header\n" +
                  std::string(36, '\0');
  const auto f0 = static_cast<std::int64_t>(b.size());
  b += '\xfd';  // -3
  b += std::string(12, '\0');
  Error e = error_of(b);
  EXPECT_EQ(e.code(), ErrorCode::BadNumber);
  EXPECT_EQ(e.where().byte, f0);
  EXPECT_NE(e.message().find("face 0 has a negative list count -3"), std::string::npos);

  std::string c = "ply\nformat binary_little_endian 1.0\n" + v3 +
                  "element face 1\nproperty list int int vertex_indices\nend_header\n" +
                  std::string(36, '\0');
  const auto c0 = static_cast<std::int64_t>(c.size());
  put_raw(c, static_cast<std::int32_t>(0x03000000), Enc::Le);  // 3 in the other byte order
  for (int i = 0; i < 3; ++i) put_raw(c, static_cast<std::int32_t>(i), Enc::Le);
  e = error_of(c);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().byte, c0);
  EXPECT_NE(e.message().find("face 0 has 50331648 indices"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("other byte order it would be 3"), std::string::npos) << e.what();

  // A negative count in a skipped element's list.
  std::string d = "ply\nformat binary_little_endian 1.0\n" + v3 +
                  "element face 1\nproperty list uchar int vertex_indices\n"
                  "element junk 1\nproperty list short int values\nend_header\n" +
                  std::string(36, '\0') + '\3' + std::string(12, '\0');
  const auto j0 = static_cast<std::int64_t>(d.size());
  put_raw(d, static_cast<std::int16_t>(-1), Enc::Le);
  e = error_of(d);
  EXPECT_EQ(e.code(), ErrorCode::BadNumber);
  EXPECT_EQ(e.where().byte, j0);
  EXPECT_NE(e.message().find("'junk' record 0"), std::string::npos) << e.what();
}

// ---- real files -------------------------------------------------------------------------------

TEST(PlyReader, SharedMeshesHaveTheCheckerCounts) {
  // Counts from python3 ../shared/tools/meshcheck.py --json (the independent reference).
  struct Case {
    const char* file;
    std::int64_t vertices, faces, corners;
    SourceKind kind;
    const char* ignored;  ///< the vertex properties other than x, y, z, or ""
  };
  const Case cases[] = {
      {"bob.ply", 250, 500, 1500, SourceKind::ByteOffset, ""},
      {"horse.ply", 48485, 96966, 290898, SourceKind::ByteOffset, "'nx', 'ny', 'nz'"},
      {"bunny_messy.ply", 8171, 16301, 48903, SourceKind::Line, "'confidence', 'intensity'"},
      {"suzanne_soup.ply", 1966, 500, 32 * 3 + 468 * 4, SourceKind::Line,
       "'nx', 'ny', 'nz', 's', 't'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const PolygonSoup s = spheremorph::read_soup(shared_mesh(c.file));
    EXPECT_EQ(s.vertex_count(), c.vertices);
    EXPECT_EQ(s.face_count(), c.faces);
    EXPECT_EQ(static_cast<std::int64_t>(s.indices.size()), c.corners);
    EXPECT_EQ(s.source_kind, c.kind);
    EXPECT_EQ(static_cast<std::int64_t>(s.vertex_source.size()), c.vertices);
    EXPECT_EQ(static_cast<std::int64_t>(s.face_source.size()), c.faces);
    if (*c.ignored == '\0') {
      EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    } else {
      ASSERT_EQ(s.warnings.size(), 1u);
      EXPECT_EQ(s.warnings[0].find(std::string("ignored vertex properties ") + c.ignored + " ("),
                0u)
          << s.warnings[0];
    }
  }
  const PolygonSoup bunny = spheremorph::read_soup(shared_mesh("bunny_messy.ply"));
  EXPECT_EQ(bunny.positions[0][0], static_cast<double>(-0.036872));
  EXPECT_EQ(bunny.vertex_source[0], 13);  // the line after end_header
}

#ifdef SPHEREMORPH_ASSIMP_DIR  // defined where Debian's assimp-testmodels is installed
TEST(PlyReader, AssimpSampleFilesParseOrThrowError) {
  namespace fs = std::filesystem;
  const std::vector<std::string> dirs = {SPHEREMORPH_ASSIMP_DIR "/PLY",
                                         SPHEREMORPH_ASSIMP_DIR "/STL",
                                         SPHEREMORPH_ASSIMP_DIR "/invalid"};
  int parsed = 0, threw = 0;
  std::map<std::string, ErrorCode> failures;
  for (const auto& dir : dirs) {
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext != ".ply") continue;
      try {
        const PolygonSoup s = spheremorph::read_soup(entry.path().string());
        EXPECT_GT(s.face_count(), 0);
        ++parsed;
      } catch (const Error& e) {
        failures[entry.path().filename().string()] = e.code();
        ++threw;
      }
    }
  }
  EXPECT_EQ(parsed, 5);  // Wuson, cube, cube_binary, cube_uv, float-color
  EXPECT_EQ(threw, 4);
  // Point clouds (no face element) and the empty file.
  const std::map<std::string, ErrorCode> expected = {{"issue623.ply", ErrorCode::Empty},
                                                     {"points.ply", ErrorCode::Empty},
                                                     {"pond.0.ply", ErrorCode::Empty},
                                                     {"empty.ply", ErrorCode::Empty}};
  EXPECT_EQ(failures, expected);
  const PolygonSoup wuson = spheremorph::read_soup(SPHEREMORPH_ASSIMP_DIR "/PLY/Wuson.ply");
  EXPECT_EQ(wuson.vertex_count(), 11184);  // meshcheck.py
  EXPECT_EQ(wuson.face_count(), 3732);
}
#endif

// ---- scale ------------------------------------------------------------------------------------

/// A grid of (n+1)^2 vertices and 2n^2 triangles in the given encoding; `extras` adds a vertex
/// list and a face property, so the general (not the fast) binary paths read it.
std::string grid_file(int n, Enc enc, bool extras) {
  const int nv = (n + 1) * (n + 1);
  std::string s = "ply\nformat " + std::string(format_word(enc)) + " 1.0\nelement vertex " +
                  std::to_string(nv) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (extras) s += "property list uchar uchar junk\n";
  s += "element face " + std::to_string(2 * n * n) + "\nproperty list uchar int vertex_indices\n";
  if (extras) s += "property float quality\n";
  s += "end_header\n";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      put(s, kTypes[6], i * 0.5, enc);
      put(s, kTypes[6], j * 0.25, enc);
      put(s, kTypes[6], (i * j) % 7, enc);
      if (extras) put(s, kTypes[1], 0, enc);
      end_record(s, enc);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      for (const std::array<int, 3> t :
           {std::array<int, 3>{a, b, d}, std::array<int, 3>{a, d, c}}) {
        put(s, kTypes[1], 3, enc);
        for (int v : t) put(s, kTypes[4], v, enc);
        if (extras) put(s, kTypes[6], 1, enc);
        end_record(s, enc);
      }
    }
  }
  return s;
}

TEST(PlyReader, LargeGridIsTheSameInEveryEncodingAndPath) {
  const int n = 200;  // 80000 faces
  const PolygonSoup ref = parse(grid_file(n, Enc::Le, false));
  ASSERT_EQ(ref.vertex_count(), (n + 1) * (n + 1));
  ASSERT_EQ(ref.face_count(), 2 * n * n);
  EXPECT_EQ(ref.positions[n + 2], (std::array<double, 3>{0.5, 0.25, 1}));
  EXPECT_EQ(faces_of(ref)[1], (std::vector<std::int32_t>{0, n + 2, n + 1}));
  for (const Enc enc : {Enc::Ascii, Enc::Le, Enc::Be}) {
    for (const bool extras : {false, true}) {
      const PolygonSoup s = parse(grid_file(n, enc, extras));
      EXPECT_EQ(s.positions, ref.positions);
      EXPECT_EQ(s.indices, ref.indices);
      EXPECT_EQ(s.offsets, ref.offsets);
    }
  }
}

}  // namespace
