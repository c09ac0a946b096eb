// Tests of the STL reader: binary (also with a "solid" header), ascii in its variants, exact
// welding, every located error, and the assimp sample files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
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

using Tri = std::array<std::array<float, 3>, 3>;

/// Parses STL bytes named "t.stl".
PolygonSoup parse(const std::string& bytes, const ReadOptions& options = {}) {
  return spheremorph::parse_soup(bytes, Format::Stl, "t.stl", options);
}

/// The Error that parsing `bytes` throws (a test failure when none is thrown).
Error error_of(const std::string& bytes, const ReadOptions& options = {}) {
  return spheremorph::test::parse_error(bytes, Format::Stl, "t.stl", options);
}

/// Appends a little-endian value.
template <class T>
void put_le(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

/// A binary STL with the given 80-byte header text, facet count and facets.
std::string binary_stl(const std::string& header, std::uint32_t count,
                       const std::vector<Tri>& tris) {
  std::string s = header;
  s.resize(80, ' ');
  put_le(s, count);
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) put_le(s, 0.0f);  // normal
    for (const auto& p : t) {
      for (float c : p) put_le(s, c);
    }
    put_le(s, static_cast<std::uint16_t>(0x1234));  // attribute
  }
  return s;
}

/// The corners of face f as positions.
std::array<std::array<double, 3>, 3> corners(const PolygonSoup& s, std::int64_t f) {
  const auto* c = s.face_begin(f);
  return {s.positions[c[0]], s.positions[c[1]], s.positions[c[2]]};
}

const std::vector<Tri> kTwo = {Tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                               Tri{{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}};

TEST(StlReader, AsciiCubeIsWeldedIntoEightVertices) {
  const PolygonSoup s = spheremorph::read_soup(corpus("stl/cube_ascii.stl"));
  EXPECT_EQ(s.source_kind, SourceKind::Line);
  ASSERT_EQ(s.face_count(), 12);
  ASSERT_EQ(s.vertex_count(), 8);
  EXPECT_EQ(s.indices.size(), 36u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], "welded 36 STL corners into 8 vertices");
  // Each facet takes 7 lines after the solid line; vertex lines come 2 lines after "facet".
  for (int f = 0; f < 12; ++f) EXPECT_EQ(s.face_source[f], 2 + 7 * f);
  EXPECT_EQ(s.vertex_source[0], 4);
  EXPECT_EQ(s.vertex_source[1], 5);
  EXPECT_EQ(s.vertex_source[2], 6);
  EXPECT_EQ(s.vertex_source[3], 13);  // (1,0,0), first seen as facet 1's third corner
  EXPECT_EQ(corners(s, 0),
            (std::array<std::array<double, 3>, 3>{{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}}}));
  EXPECT_EQ((std::vector<std::int32_t>(s.indices.begin(), s.indices.begin() + 6)),
            (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(StlReader, AsciiVariantsUppercaseBlanksNoNameSeveralSolids) {
  const PolygonSoup s = spheremorph::read_soup(corpus("stl/messy_ascii.stl"));
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.vertex_count(), 4);
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{2, 13}));
  EXPECT_EQ(s.indices, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(s.positions[3], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"welded 6 STL corners into 4 vertices"}));

  const std::string crlf =
      "solid crlf\r\n facet normal 0 0 1\r\n  outer loop\r\n   vertex 0 0 0\r\n"
      "   vertex 1 0 0\r\n   vertex 0 1 0\r\n  endloop\r\n endfacet\r\nendsolid crlf\r\n";
  const PolygonSoup c = parse(crlf);
  EXPECT_EQ(c.face_count(), 1);
  EXPECT_EQ(c.vertex_source, (std::vector<std::int64_t>{4, 5, 6}));

  // "facet" without "normal", numbers with '+' and exponents, a missing final endsolid.
  const PolygonSoup d = parse(
      "solid\nfacet\nouter loop\nvertex +1e0 0 0\nvertex 0 2.5E-1 0\nvertex 0 0 -0\nendloop\n"
      "endfacet\n");
  EXPECT_EQ(d.positions[1], (std::array<double, 3>{0, 0.25, 0}));
  EXPECT_EQ(d.warnings.size(), 2u);
}

TEST(StlReader, BinaryWithSolidHeaderIsDecidedBySize) {
  const std::string b = binary_stl("solid this header lies", 2, kTwo);
  ASSERT_EQ(b.size(), 184u);
  const PolygonSoup s = parse(b);
  EXPECT_EQ(s.source_kind, SourceKind::ByteOffset);
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.vertex_count(), 4);
  EXPECT_EQ(s.indices, (std::vector<std::int32_t>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{84, 134}));
  // The first corner of each vertex: facet 0's three corners, then facet 1's second corner.
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{96, 108, 120, 134 + 24}));
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"welded 6 STL corners into 4 vertices"}));
  // read_soup sniffs it as STL although it starts with "solid".
  const std::string path = spheremorph::test::write_temp("solid_header.stl", b);
  EXPECT_EQ(spheremorph::read_soup(path).face_count(), 2);
}

TEST(StlReader, WeldingTreatsSignedZerosAsEqualAndIsExact) {
  const std::vector<Tri> tris = {Tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                 Tri{{{-0.0f, 0, -0.0f}, {0, 1, 0}, {1, 0, 1e-30f}}}};
  const PolygonSoup s = parse(binary_stl("bin", 2, tris));
  EXPECT_EQ(s.vertex_count(), 4);  // -0 welds with 0; 1e-30 does not weld with 0
  EXPECT_EQ(s.indices, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"welded 6 STL corners into 4 vertices"}));
}

TEST(StlReader, NonFiniteCoordinatesAreValues) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const PolygonSoup s =
      parse(binary_stl("bin", 1, {Tri{{{nan, 0, 0}, {inf, 0, 0}, {0, -inf, 0}}}}));
  EXPECT_EQ(s.vertex_count(), 3);
  EXPECT_TRUE(std::isnan(s.positions[0][0]));
  EXPECT_EQ(s.positions[2][1], -std::numeric_limits<double>::infinity());
  const PolygonSoup t = parse(
      "solid\nfacet normal nan nan nan\nouter loop\nvertex nan 0 0\nvertex inf 0 0\n"
      "vertex 0 -inf 0\nendloop\nendfacet\nendsolid\n");
  EXPECT_TRUE(std::isnan(t.positions[0][0]));
  EXPECT_EQ(t.positions[1][0], std::numeric_limits<double>::infinity());
}

TEST(StlReader, BinarySizeMismatchErrors) {
  // 3 facets declared, 2 and 10 bytes present: the data ends inside facet 2 at byte 184.
  std::string b = binary_stl("binary", 3, kTwo) + std::string(10, '\1');
  Error e = error_of(b);
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_EQ(e.where().byte, 184);
  EXPECT_NE(e.message().find("declares 3 facets"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("= 234 bytes"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("has 194 bytes"), std::string::npos) << e.what();
  // A "solid" header does not make truncated binary data ascii.
  e = error_of(binary_stl("solid but binary", 5, kTwo));
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_EQ(e.where().byte, 184);
  // 1 facet declared, 2 present.
  e = error_of(binary_stl("binary", 1, kTwo));
  EXPECT_EQ(e.code(), ErrorCode::BadHeader);
  EXPECT_EQ(e.where().byte, 134);
  EXPECT_NE(e.message().find("declares 1 facets"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("has 184 bytes"), std::string::npos) << e.what();
  // The largest count in a tiny file.
  e = error_of(binary_stl("binary", 0xffffffffu, kTwo));
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_NE(e.message().find("4294967295"), std::string::npos) << e.what();
  // Shorter than the header and not ascii.
  e = error_of(std::string("\x01\x02\x03 binary", 10));
  EXPECT_EQ(e.code(), ErrorCode::Truncated);
  EXPECT_EQ(e.where().byte, 0);
  // No facets at all.
  e = error_of(binary_stl("binary", 0, {}));
  EXPECT_EQ(e.code(), ErrorCode::Empty);
}

// Catalogue item 5: --lenient (ReadOptions::lenient) reads min(count, whole facets) and warns.
TEST(StlReader, LenientSizeMismatchReadsTheSmallerCountAndWarns) {
  ReadOptions lenient;
  lenient.lenient = true;
  // 3 facets declared, 2 and 10 bytes present (194 bytes): the 2 whole facets.
  PolygonSoup s = parse(binary_stl("binary", 3, kTwo) + std::string(10, '\1'), lenient);
  EXPECT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.vertex_count(), 4);
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{84, 134}));
  EXPECT_EQ(s.warnings,
            (std::vector<std::string>{"welded 6 STL corners into 4 vertices",
                                      "the binary STL declares 3 facets at byte 80 but its 194 "
                                      "bytes hold 2 and 10 bytes more; read 2 facets and ignored "
                                      "the bytes from byte 184 (--lenient)"}));
  // 5 declared, exactly 2 present: nothing is left unread.
  s = parse(binary_stl("solid but binary", 5, kTwo), lenient);
  EXPECT_EQ(s.face_count(), 2);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[1],
            "the binary STL declares 5 facets at byte 80 but its 184 bytes hold 2; read 2 facets "
            "(--lenient)");
  // 1 declared, 2 present: the first facet only, the second is ignored.
  s = parse(binary_stl("binary", 1, kTwo), lenient);
  EXPECT_EQ(s.face_count(), 1);
  EXPECT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[1],
            "the binary STL declares 1 facets at byte 80 but its 184 bytes hold 2; read 1 facets "
            "and ignored the bytes from byte 134 (--lenient)");
  // The largest count: the facets present, and the limits apply to those only.
  ReadOptions limited = lenient;
  limited.max_faces = 2;
  s = parse(binary_stl("binary", 0xffffffffu, kTwo), limited);
  EXPECT_EQ(s.face_count(), 2);
  EXPECT_NE(s.warnings[1].find("declares 4294967295 facets"), std::string::npos) << s.warnings[1];
  // A file of the right size has no warning of it.
  EXPECT_EQ(parse(binary_stl("binary", 2, kTwo), lenient).warnings.size(), 1u);
  // Nothing to read either way: the errors stay.
  Error e = error_of(binary_stl("binary", 0, kTwo), lenient);
  EXPECT_EQ(e.code(), ErrorCode::BadHeader) << e.what();
  e = error_of(binary_stl("binary", 2, {}) + std::string(49, '\1'), lenient);
  EXPECT_EQ(e.code(), ErrorCode::Truncated) << e.what();
  EXPECT_EQ(e.where().byte, 84);
}

TEST(StlReader, AsciiErrorsCarryCodeAndLine) {
  struct Case {
    std::string file;
    ErrorCode code;
    std::int64_t line;
    std::string text;
  };
  const std::vector<Case> cases = {
      {"bad_keyword.stl", ErrorCode::BadHeader, 7, "expected 'endloop'"},
      {"bad_number.stl", ErrorCode::BadNumber, 6, "'1.0.0'"},
      {"two_vertices.stl", ErrorCode::FewIndices, 9, "has 2 vertices"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const Error e = error_of(spheremorph::read_file(corpus("stl/" + c.file)));
    EXPECT_EQ(e.code(), c.code) << e.what();
    EXPECT_EQ(e.where().line, c.line) << e.what();
    EXPECT_NE(e.message().find(c.text), std::string::npos) << e.what();
  }
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  struct Inline {
    std::string bytes;
    ErrorCode code;
    std::int64_t line;
  };
  const std::vector<Inline> inline_cases = {
      {"solid x\n" + facet + "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid\n",
       ErrorCode::BadHeader, 2},
      {"solid x\n" + facet + "vertex 0 1\n", ErrorCode::Truncated, 7},  // where the file ends
      // The file ends after two vertex lines: cut off, not a facet with too few vertices.
      {"solid x\n" + facet, ErrorCode::Truncated, 6},
      {"solid x\n" + facet.substr(0, facet.size() - 1), ErrorCode::Truncated, 5},
      {"solid x\n" + facet + "vertex 0 1 0\nendloop\n", ErrorCode::Truncated, 8},
      {"solid x\n" + facet + "vertex 0 1 0\nendloop\nendfacet\nendsolid x\ngarbage\n",
       ErrorCode::BadHeader, 10},
      {"solid x\nfacet normal 0 0 x\n", ErrorCode::BadNumber, 2},
      {"solid x\nfacet normal 0 0 1\ninner loop\n", ErrorCode::BadHeader, 3},
      {"solid x\nvertex 0 0 0\n", ErrorCode::BadHeader, 2},
      {"solid x\nendsolid x\n", ErrorCode::Empty, 3},
      {"solid x\nendsolid x\nsolid y\nendsolid y\n", ErrorCode::Empty, 5},
  };
  for (const auto& c : inline_cases) {
    SCOPED_TRACE(c.bytes);
    const Error e = error_of(c.bytes);
    EXPECT_EQ(e.code(), c.code) << e.what();
    EXPECT_EQ(e.where().line, c.line) << e.what();
  }
}

TEST(StlReader, TruncatedAfterTwoVertexLinesSaysSo) {
  Error e = error_of("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n");
  EXPECT_EQ(e.code(), ErrorCode::Truncated) << e.what();
  EXPECT_EQ(e.message(), "the file ends inside the facet that starts at line 2");
  e = error_of(spheremorph::read_file(corpus("stl/truncated_facet.stl")));
  EXPECT_EQ(e.code(), ErrorCode::Truncated) << e.what();
  EXPECT_EQ(e.where().line, 6);  // where the file ends, after its 5 lines
}

TEST(StlReader, EachConfiguredLimit) {
  const std::string bin = binary_stl("binary", 2, kTwo);  // 2 facets, 4 vertices after welding
  ReadOptions faces;
  faces.max_faces = 1;
  Error e = error_of(bin, faces);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().byte, 80);
  EXPECT_NE(e.message().find("2 facets are over the limit of 1 faces"), std::string::npos)
      << e.what();
  ReadOptions corners;
  corners.max_corners = 5;
  e = error_of(bin, corners);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().byte, 80);
  EXPECT_NE(e.message().find("6 corners, over the limit of 5"), std::string::npos) << e.what();
  ReadOptions polygon;
  polygon.max_face_corners = 2;
  e = error_of(bin, polygon);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  ReadOptions vertices;
  vertices.max_vertices = 4;
  EXPECT_EQ(parse(bin, vertices).vertex_count(), 4);
  vertices.max_vertices = 3;  // the 4th distinct position is facet 1's second corner
  e = error_of(bin, vertices);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().byte, 134 + 24);
  EXPECT_NE(e.message().find("more than 3 distinct vertices after welding"), std::string::npos)
      << e.what();
  // Ascii: facets are counted as they start, vertices located by line.
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\n";
  const std::string two = "solid a\n" + facet +
                          "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
                          "vertex 0 1 0\nendloop\nendfacet\nendsolid a\n";
  ASSERT_EQ(parse(two).vertex_count(), 4);
  e = error_of(two, faces);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 9);
  e = error_of(two, vertices);
  EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  EXPECT_EQ(e.where().line, 12);
}

TEST(StlReader, MessagesShowFileBytesEscapedAndCut) {
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"solid x\n\xC3\xA9t\xC3\xA9\n", "found '\\xc3\\xa9t\\xc3\\xa9'"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 \xFF" + std::string(100000, '1') + " 0\n",
       "value '\\xff1111"},
      {"solid x\nfacet normal 0 0 1\n\x80uter loop\n", "found '\\x80uter'"},
      {"solid x\n" + facet + "vertex 0 1 0\nend\xE2\x80\x94loop\n",
       "found 'end\\xe2\\x80\\x94loop'"},
      {"solid x\n" + facet + "vertex 0 1 0\nendloop\nend\xC3\x9F" + "acet\n",
       "found 'end\\xc3\\x9facet'"},
  };
  for (const auto& [bytes, shown] : cases) {
    SCOPED_TRACE(shown);
    const Error e = error_of(bytes);
    EXPECT_NE(e.message().find(shown), std::string::npos) << e.what();
    EXPECT_LT(e.message().size(), 200u) << e.what();
    for (const char c : e.message()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << e.what();
  }
}

TEST(StlReader, Utf16TextIsRefusedByName) {
  std::string text = "\xFF\xFE";
  for (const char ch : std::string("solid x\nendsolid x\n")) text += std::string{ch, '\0'};
  Error e = error_of(text);
  EXPECT_EQ(e.code(), ErrorCode::BadHeader) << e.what();
  EXPECT_EQ(e.message(), "the file is UTF-16 encoded; save it as ASCII/UTF-8");
  EXPECT_EQ(e.where().line, 1);
  // A binary STL whose header starts with the same bytes is still binary (decided by size).
  EXPECT_EQ(parse(binary_stl("\xFF\xFE header", 2, kTwo)).face_count(), 2);
  // A UTF-8 mark before "solid" is skipped.
  EXPECT_EQ(parse("\xEF\xBB\xBFsolid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                  "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n")
                .face_count(),
            1);
}

#ifdef SPHEREMORPH_ASSIMP_DIR  // defined where Debian's assimp-testmodels is installed
TEST(StlReader, AssimpSampleFilesParseOrThrowError) {
  namespace fs = std::filesystem;
  struct Expect {
    std::int64_t vertices, faces;
  };
  // Vertex counts after exact welding, from python3 ../shared/tools/meshcheck.py.
  const std::map<std::string, Expect> expected = {
      {"3DSMaxExport.STL", {1042, 2000}},        {"Spider_ascii.stl", {722, 1368}},
      {"Spider_binary.stl", {722, 1368}},        {"Wuson.stl", {2117, 3732}},
      {"sphereWithHole.stl", {146, 285}},        {"triangle.stl", {3, 1}},
      {"triangle_with_empty_solid.stl", {3, 1}}, {"triangle_with_two_solids.stl", {6, 2}},
  };
  int parsed = 0, threw = 0;
  for (const std::string dir : {SPHEREMORPH_ASSIMP_DIR "/STL", SPHEREMORPH_ASSIMP_DIR "/invalid",
                                SPHEREMORPH_ASSIMP_DIR "/PLY"}) {
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext != ".stl") continue;
      const std::string file = entry.path().filename().string();
      try {
        const PolygonSoup s = spheremorph::read_soup(entry.path().string());
        ++parsed;
        ASSERT_EQ(expected.count(file), 1u) << file;
        EXPECT_EQ(s.vertex_count(), expected.at(file).vertices) << file;
        EXPECT_EQ(s.face_count(), expected.at(file).faces) << file;
      } catch (const Error& e) {
        ADD_FAILURE() << e.what();
        ++threw;
      }
    }
  }
  EXPECT_EQ(parsed, 8);
  EXPECT_EQ(threw, 0);
}
#endif

}  // namespace
