// Tests for the OFF reader: header variants, counts on the header line, comments, extra values on
// vertex and face lines, and each error case with its exact code and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph {
namespace {

using test::corpus;
using test::face;

PolygonSoup parse(const std::string& text, const ReadOptions& options = {}) {
  return parse_soup(text, Format::Off, "case.off", options);
}

// Parses `text`, expecting an Error with `code` at `line` of "case.off"; returns the message.
std::string expect_error(const std::string& text, ErrorCode code, std::int64_t line,
                         const ReadOptions& options = {}) {
  return test::expect_parse_error(text, Format::Off, "case.off", code, line, options);
}

// The tetrahedron of helpers.h (vertices and faces), after a header line.
const std::string kTetraBody =
    "4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";

// Checks that `s` is helpers.h's tetrahedron.
void expect_tetrahedron(const PolygonSoup& s) {
  const PolygonSoup t = test::tetrahedron();
  EXPECT_EQ(s.positions, t.positions);
  EXPECT_EQ(s.indices, t.indices);
  EXPECT_EQ(s.offsets, t.offsets);
}

TEST(OffRead, Tetrahedron) {
  const PolygonSoup s = parse("OFF\n" + kTetraBody);
  expect_tetrahedron(s);
  EXPECT_EQ(s.name, "case.off");
  EXPECT_EQ(s.source_kind, SourceKind::Line);
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{3, 4, 5, 6}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{7, 8, 9, 10}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(OffRead, CountsOnTheHeaderLine) {
  const PolygonSoup s = parse("OFF " + kTetraBody);
  expect_tetrahedron(s);
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{2, 3, 4, 5}));
}

TEST(OffRead, CountsWithoutEdgeCount) {
  expect_tetrahedron(
      parse("OFF\n4 4\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n"
            "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n"));
}

TEST(OffRead, CommentsAndBlankLinesAnywhere) {
  const PolygonSoup s = parse(
      "# leading comment\n\nOFF # header comment\n# counts next\n4 4 6 # counts\n\n"
      "1 1 1 # vertex 0\n  # indented comment\n1 -1 -1\n\n-1 1 -1#glued\n-1 -1 1\n"
      "# faces\n3 0 1 2 # face 0\n3 0 3 1\n\n3 0 2 3#glued\n3 1 3 2\n# end\n\n");
  expect_tetrahedron(s);
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{7, 9, 11, 12}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{14, 15, 17, 18}));
}

TEST(OffRead, CrlfAndNoFinalNewline) {
  const PolygonSoup s = parse(
      "OFF\r\n4 4 0\r\n1 1 1\r\n1 -1 -1\r\n-1 1 -1\r\n-1 -1 1\r\n3 0 1 2\r\n3 0 3 1\r\n"
      "3 0 2 3\r\n3 1 3 2");
  expect_tetrahedron(s);
  EXPECT_EQ(s.face_source.back(), 10);
}

TEST(OffRead, CrOnlyLineEnds) {
  const PolygonSoup s = parse(
      "OFF\r# comment\r4 4 0\r1 1 1\r1 -1 -1\r-1 1 -1\r-1 -1 1\r3 0 1 2\r3 0 3 1\r"
      "3 0 2 3\r3 1 3 2\r");
  expect_tetrahedron(s);
  EXPECT_EQ(s.face_source.back(), 11);
  expect_error(
      "OFF\r4 4 0\r1 1 1\r1 -1 x\r-1 1 -1\r-1 -1 1\r3 0 1 2\r3 0 3 1\r3 0 2 3\r"
      "3 1 3 2\r",
      ErrorCode::BadNumber, 4);
}

TEST(OffRead, VariantsWithExtraVertexValues) {
  // Catalogue item 17: what the header says the values are, in one warning for the file.
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"COFF", "colours"},
      {"NOFF", "normals"},
      {"CNOFF", "colours and normals"},
      {"STOFF", "texture coordinates"},
      {"STCOFF", "texture coordinates and colours"},
      {"STNOFF", "texture coordinates and normals"},
      {"STCNOFF", "texture coordinates, colours and normals"},
      {"OFF", "extra values (after x y z)"},
  };
  for (const auto& [header, what] : variants) {
    SCOPED_TRACE(header);
    // Up to 12 values after xyz (ST 2 + C 4 + N 3 fit easily); they are all ignored.
    const PolygonSoup s = parse(header +
                                "\n4 4 0\n1 1 1 0.1 0.2 0.3 1\n1 -1 -1 1 2 3 4 5 6 7 8 9\n"
                                "-1 1 -1 0 0\n-1 -1 1 9 9 9\n"
                                "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n");
    expect_tetrahedron(s);
    EXPECT_EQ(s.warnings, (std::vector<std::string>{"ignored the " + what + " of 4 vertices (" +
                                                    header + "), the first at line 3"}));
  }
  // Only the vertices that have such values count; a comment is none.
  const PolygonSoup one = parse(
      "COFF\n4 4 0\n1 1 1 # red\n1 -1 -1\n-1 1 -1 255 0 0\n-1 -1 1\n"
      "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n");
  expect_tetrahedron(one);
  EXPECT_EQ(
      one.warnings,
      (std::vector<std::string>{"ignored the colours of 1 vertex (COFF), the first at line 5"}));
  // A header that announces values the lines do not have: nothing is ignored, no warning.
  EXPECT_TRUE(parse("CNOFF\n" + kTetraBody).warnings.empty());
}

TEST(OffRead, FaceColoursAreIgnored) {
  const PolygonSoup s = parse(
      "OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n"
      "3 0 1 2 255 0 0\n3 0 3 1 0.5 0.5 0.5 1\n3 0 2 3 7\n3 1 3 2\n");
  expect_tetrahedron(s);
}

TEST(OffRead, Polygons) {
  const PolygonSoup s = parse(
      "OFF\n6 3 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 2 0\n-1 1 0\n4 0 1 2 3\n5 0 1 2 3 4\n"
      "6 5 4 3 2 1 0\n");
  EXPECT_EQ(s.offsets, (std::vector<std::int64_t>{0, 4, 9, 15}));
  EXPECT_EQ(face(s, 2), (std::vector<std::int32_t>{5, 4, 3, 2, 1, 0}));
}

TEST(OffRead, NanAndInfAreValuesForValidation) {
  const PolygonSoup s = parse("OFF\n3 1 0\nnan 0 0\n1 inf 0\n0 1 -inf\n3 0 1 2\n");
  EXPECT_TRUE(std::isnan(s.positions[0][0]));
  EXPECT_EQ(s.positions[1][1], INFINITY);
  EXPECT_EQ(s.positions[2][2], -INFINITY);
}

TEST(OffRead, Utf8ByteOrderMark) { expect_tetrahedron(parse("\xEF\xBB\xBFOFF\n" + kTetraBody)); }

TEST(OffRead, CorpusFiles) {
  const PolygonSoup cube = read_soup(corpus("off/cube.off"));
  const PolygonSoup want = test::cube_quads();
  EXPECT_EQ(cube.positions, want.positions);
  EXPECT_EQ(cube.indices, want.indices);
  EXPECT_EQ(cube.offsets, want.offsets);
  EXPECT_EQ(cube.vertex_source.front(), 6);
  EXPECT_EQ(cube.face_source, (std::vector<std::int64_t>{15, 16, 17, 18, 19, 20}));
  for (const char* file : {"off/tetra_colors.off", "off/tetra_normals.off", "off/tetra_cnoff.off",
                           "off/tetra_stoff.off"}) {
    SCOPED_TRACE(file);
    const PolygonSoup s = read_soup(corpus(file));
    expect_tetrahedron(s);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("of 4 vertices"), std::string::npos) << s.warnings[0];
  }
}

// ---- errors, one case each, with the exact code and line ----

TEST(OffErrors, MissingOrInvalidHeader) {
  std::string msg = expect_error(kTetraBody, ErrorCode::BadHeader, 1);
  EXPECT_NE(msg.find("missing OFF header"), std::string::npos) << msg;
  expect_error("\n# comment\nPLY\n" + kTetraBody, ErrorCode::BadHeader, 3);
  msg = expect_error("XOFF\n" + kTetraBody, ErrorCode::BadHeader, 1);
  EXPECT_NE(msg.find("'XOFF'"), std::string::npos) << msg;
  expect_error("NCOFF\n" + kTetraBody, ErrorCode::BadHeader, 1);
  expect_error("off\n" + kTetraBody, ErrorCode::BadHeader, 1);
  expect_error("# nothing but a comment\n\n", ErrorCode::BadHeader, -1);
}

TEST(OffErrors, FourDimensionalAndNDimensional) {
  std::string msg = expect_error("4OFF\n" + kTetraBody, ErrorCode::BadHeader, 1);
  EXPECT_NE(msg.find("'4OFF'"), std::string::npos) << msg;
  msg = expect_error("\nnOFF\n3\n" + kTetraBody, ErrorCode::BadHeader, 2);
  EXPECT_NE(msg.find("'nOFF'"), std::string::npos) << msg;
  expect_error("C4OFF\n" + kTetraBody, ErrorCode::BadHeader, 1);
}

TEST(OffErrors, BinaryOff) {
  const std::string msg =
      expect_error("OFF BINARY\n" + std::string(12, '\0'), ErrorCode::BadHeader, 1);
  EXPECT_EQ(msg, "binary OFF is not supported");
}

TEST(OffErrors, BadCounts) {
  expect_error("OFF\n-4 4 0\n", ErrorCode::BadNumber, 2);
  expect_error("OFF\n4 -4 0\n", ErrorCode::BadNumber, 2);
  expect_error("OFF\n4 x 0\n", ErrorCode::BadNumber, 2);
  expect_error("OFF\n4.5 4 0\n", ErrorCode::BadNumber, 2);
  expect_error("OFF 4 4 -1\n", ErrorCode::BadNumber, 1);
  const std::string msg = expect_error("OFF\n4\n1 1 1\n", ErrorCode::BadNumber, 2);
  EXPECT_NE(msg.find("missing face count"), std::string::npos) << msg;
  expect_error("OFF\n99999999999999999999 4 0\n", ErrorCode::TooLarge, 2);
}

TEST(OffErrors, MissingCounts) { expect_error("OFF\n# no counts\n\n", ErrorCode::Truncated, 1); }

TEST(OffErrors, CountsLargerThanTheData) {
  // Under the element limit, but more than the 26 bytes that follow could hold.
  std::string msg =
      expect_error("OFF 100000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ErrorCode::TooLarge, 1);
  EXPECT_NE(msg.find("bytes follow"), std::string::npos) << msg;
  expect_error("OFF\n3 100000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ErrorCode::TooLarge, 2);
  // Over the element limit.
  msg = expect_error("OFF 1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ErrorCode::TooLarge, 1);
  EXPECT_NE(msg.find("limit"), std::string::npos) << msg;
}

TEST(OffErrors, OverEachConfiguredLimit) {
  const std::string quad = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 3 2\n";
  ReadOptions vertices;
  vertices.max_vertices = 4;
  EXPECT_EQ(parse(quad, vertices).face_count(), 1);
  std::string msg = expect_error("OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n1 1 1\n3 0 1 2\n",
                                 ErrorCode::TooLarge, 2, vertices);
  EXPECT_NE(msg.find("vertex count 5 is over the limit of 4"), std::string::npos) << msg;

  ReadOptions faces;
  faces.max_faces = 1;
  EXPECT_EQ(parse(quad, faces).face_count(), 1);
  msg = expect_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", ErrorCode::TooLarge, 2,
                     faces);
  EXPECT_NE(msg.find("face count 2 is over the limit of 1"), std::string::npos) << msg;

  ReadOptions corners;
  corners.max_corners = 5;
  EXPECT_EQ(parse(quad, corners).face_count(), 1);
  msg = expect_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", ErrorCode::TooLarge, 7,
                     corners);
  EXPECT_NE(msg.find("more than 5 face corners"), std::string::npos) << msg;

  ReadOptions polygon;
  polygon.max_face_corners = 4;
  EXPECT_EQ(parse(quad, polygon).face_count(), 1);
  msg = expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n5 0 1 2 0 1\n", ErrorCode::TooLarge, 6,
                     polygon);
  EXPECT_NE(msg.find("over the limit of 4 for one polygon"), std::string::npos) << msg;
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999999999999999 0 1 2\n", ErrorCode::TooLarge,
               6);
}

// Vertex lines of the tetrahedron with room to spare: the 8 lines of "4 4 0" need at least 48
// bytes.
const std::string kTetraVertices =
    "1.000000 1.000000 1.000000\n1.000000 -1.000000 -1.000000\n-1.000000 1.000000 -1.000000\n"
    "-1.000000 -1.000000 1.000000\n";

TEST(OffErrors, TruncatedData) {
  const std::string three = kTetraVertices.substr(0, kTetraVertices.rfind("-1.000000 -1"));
  std::string msg = expect_error("OFF\n4 4 0\n" + three, ErrorCode::Truncated, 5);
  EXPECT_NE(msg.find("3 of the 4 vertices"), std::string::npos) << msg;
  msg = expect_error("OFF\n4 4 0\n" + kTetraVertices + "3 0 1 2\n3 0 3 1\n\n# end\n",
                     ErrorCode::Truncated, 8);
  EXPECT_NE(msg.find("2 of the 4 faces"), std::string::npos) << msg;
  expect_error("OFF\n4 4 0\n" + kTetraVertices + "3 0 1 2\n3 0 3 1", ErrorCode::Truncated, 8);
  expect_error("OFF\n4 4 0\n" + kTetraVertices, ErrorCode::Truncated, 6);
}

TEST(OffErrors, CountsNeedSixBytesALine) {
  // 8 lines of at least 6 bytes (the last without its newline) need 47 bytes: 46 are too few,
  // before anything is reserved; with 47 the reader goes on (and finds face 0 too short).
  const std::string head = "OFF\n4 4 0\n";
  const std::string lines = "1 1 1\n1 1 0\n1 0 1\n0 1 1\n3 0 1\n3 0 1\n3 0 2\n3 1 2";
  ASSERT_EQ(lines.size(), 47u);
  std::string msg = expect_error(head + lines.substr(0, 46), ErrorCode::TooLarge, 2);
  EXPECT_NE(msg.find("only 46 bytes follow"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  msg = expect_error(head + lines, ErrorCode::Truncated, 7);
  EXPECT_NE(msg.find("face 0 declares 3 corners but the line has 2"), std::string::npos) << msg;
}

TEST(OffErrors, Utf16TextIsRefusedByName) {
  std::string msg = expect_error(std::string("\xFF\xFEO\0F\0F\0\n\0", 10), ErrorCode::BadHeader, 1);
  EXPECT_EQ(msg, "the file is UTF-16 encoded; save it as ASCII/UTF-8");
  msg = expect_error(std::string("\0\0\xFE\xFF\0\0\0O", 8), ErrorCode::BadHeader, 1);
  EXPECT_EQ(msg, "the file is UTF-32 encoded; save it as ASCII/UTF-8");
  // A UTF-8 mark is skipped.
  EXPECT_EQ(parse("\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").face_count(), 1);
}

TEST(OffErrors, MessagesShowFileBytesEscapedAndCut) {
  const std::string msg = expect_error(
      "OFF\n3 1 0\n0 0 0\n1 0 \xFF\x7F" + std::string(100000, '9') + "\n0 1 0\n3 0 1 2\n",
      ErrorCode::BadNumber, 4);
  EXPECT_NE(msg.find("'\\xff\\x7f999"), std::string::npos) << msg;
  EXPECT_LT(msg.size(), 200u);
  for (const char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << msg;
}

TEST(OffErrors, ShortLines) {
  std::string msg =
      expect_error("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", ErrorCode::Truncated, 4);
  EXPECT_NE(msg.find("vertex 1 has only 2"), std::string::npos) << msg;
  msg = expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2 # 3\n", ErrorCode::Truncated, 6);
  EXPECT_NE(msg.find("declares 4 corners"), std::string::npos) << msg;
}

TEST(OffErrors, IndexOutOfRange) {
  std::string msg = expect_error(
      "OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 4\n3 1 3 2\n",
      ErrorCode::BadIndex, 9);
  EXPECT_NE(msg.find("index 4 of face 2 is out of range [0, 4)"), std::string::npos) << msg;
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ErrorCode::BadIndex, 6);
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n",
               ErrorCode::IndexOverflow, 6);
}

TEST(OffErrors, FewerThanThreeCorners) {
  expect_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n", ErrorCode::FewIndices, 7);
  expect_error("OFF\n3 1 0\n0.0 0.0 0.0\n1 0 0\n0 1 0\n0\n", ErrorCode::FewIndices, 6);
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", ErrorCode::BadNumber, 6);
}

TEST(OffErrors, BadNumbers) {
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 1.2.3\n0 1 0\n3 0 1 2\n", ErrorCode::BadNumber, 4);
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 1e99999\n0 1 0\n3 0 1 2\n", ErrorCode::BadNumber, 4);
  expect_error("OFF\n3 1 0\n0 0 0\n1,5 0 0\n0 1 0\n3 0 1 2\n", ErrorCode::BadNumber, 4);
  expect_error(std::string("OFF\n3 1 0\n0 0 0\n1") + '\0' + " 0 0\n0 1 0\n3 0 1 2\n",
               ErrorCode::BadNumber, 4);
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 x 2\n", ErrorCode::BadNumber, 6);
  // One vertex more than the header says: the extra vertex line is read as a face.
  const std::string msg =
      expect_error("OFF\n2 1 0\n0 0 0\n1 0 0\n0.5 1 0\n3 0 1 2\n", ErrorCode::BadNumber, 5);
  EXPECT_NE(msg.find("vertex count"), std::string::npos) << msg;
}

TEST(OffErrors, ZeroFaces) {
  const std::string msg =
      expect_error("OFF\n4 0 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n", ErrorCode::Empty, 2);
  EXPECT_NE(msg.find("no faces"), std::string::npos) << msg;
  expect_error("OFF 0 0 0\n", ErrorCode::Empty, 1);
}

TEST(OffErrors, DataAfterTheLastFace) {
  expect_error(
      "OFF\n4 3 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n"
      "# comment\n\n3 1 3 2\n",
      ErrorCode::BadHeader, 12);
}

TEST(OffErrors, MegabyteLines) {
  const std::string body = "3 1 0\n0 0 0" + std::string(1 << 20, ' ') + "9\n1 0 0\n0 1 0\n";
  EXPECT_EQ(parse("OFF\n" + body + "3 0 1 2" + std::string(1 << 20, ' ') + "\n").face_count(), 1);
  const std::string msg =
      expect_error("OFF\n3 1 0\n0 0 " + std::string(1 << 20, '1') + "x\n", ErrorCode::BadNumber, 3);
  EXPECT_LT(msg.size(), 200u);
}

// Each handwritten corpus file, read through read_soup (content sniffing, then the extension).
TEST(OffErrors, CorpusFiles) {
  struct Case {
    const char* file;
    ErrorCode code;
    std::int64_t line;
  };
  const Case cases[] = {
      {"off/no_header.off", ErrorCode::BadHeader, 1},
      {"off/four_d.off", ErrorCode::BadHeader, 2},
      {"off/binary.off", ErrorCode::BadHeader, 1},
      {"off/negative_count.off", ErrorCode::BadNumber, 2},
      {"off/huge_count.off", ErrorCode::TooLarge, 1},
      {"off/truncated_vertices.off", ErrorCode::Truncated, 5},
      {"off/truncated_faces.off", ErrorCode::Truncated, 8},
      {"off/index_out_of_range.off", ErrorCode::BadIndex, 9},
      {"off/two_corners.off", ErrorCode::FewIndices, 8},
      {"off/no_faces.off", ErrorCode::Empty, 2},
      {"off/extra_data.off", ErrorCode::BadHeader, 10},
      {"off/bad_number.off", ErrorCode::BadNumber, 4},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = corpus(c.file);
    ASSERT_TRUE(std::filesystem::exists(path));
    try {
      read_soup(path);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(error_code_name(e.code()), std::string(error_code_name(c.code))) << e.what();
      EXPECT_EQ(e.where().line, c.line) << e.what();
      EXPECT_EQ(e.where().file, path);
    }
  }
}

}  // namespace
}  // namespace spheremorph
