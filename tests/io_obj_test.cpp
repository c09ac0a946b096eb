// Tests for the OBJ reader: every face syntax, relative indices, line endings, comments, warnings,
// each error case with its exact code and line, real meshes, and the assimp sample files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph {
namespace {

using test::corpus;
using test::face;
using test::shared_mesh;

PolygonSoup parse(const std::string& text, const ReadOptions& options = {}) {
  return parse_soup(text, Format::Obj, "case.obj", options);
}

// Parses `text`, expecting an Error with `code` at `line` of "case.obj"; returns the message.
std::string expect_error(const std::string& text, ErrorCode code, std::int64_t line,
                         const ReadOptions& options = {}) {
  return test::expect_parse_error(text, Format::Obj, "case.obj", code, line, options);
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjRead, Triangle) {
  const PolygonSoup s = parse(kTriangle + "f 1 2 3\n");
  EXPECT_EQ(s.name, "case.obj");
  EXPECT_EQ(s.source_kind, SourceKind::Line);
  ASSERT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.face_count(), 1);
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{4}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjRead, EveryFaceSyntax) {
  const PolygonSoup s = parse(kTriangle +
                              "f 1 2 3\n"
                              "f 3/1 2/2 1/3\n"
                              "f 1//7 3//8 2//9\n"
                              "f 2/4/5 3/5/6 1/6/7\n"
                              "f 1/1 2//2 3/3/3\n");
  ASSERT_EQ(s.face_count(), 5);
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{2, 1, 0}));
  EXPECT_EQ(face(s, 2), (std::vector<std::int32_t>{0, 2, 1}));
  EXPECT_EQ(face(s, 3), (std::vector<std::int32_t>{1, 2, 0}));
  EXPECT_EQ(face(s, 4), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{4, 5, 6, 7, 8}));
}

TEST(ObjRead, NegativeIndicesResolveAtTheirLine) {
  const PolygonSoup s = parse(kTriangle +
                              "f -3 -2 -1\n"
                              "v 1 1 0\n"
                              "f -1 -2 -3/-1/-1\n"
                              "f 1 -1 -2\n");
  ASSERT_EQ(s.face_count(), 3);
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{3, 2, 1}));
  EXPECT_EQ(face(s, 2), (std::vector<std::int32_t>{0, 3, 2}));
}

TEST(ObjRead, PolygonsOfAnySize) {
  std::string text;
  for (int i = 0; i < 12; ++i) text += "v " + std::to_string(i) + " 0 0\n";
  text += "f 1 2 3 4\nf 1 2 3 4 5\nf 1 2 3 4 5 6 7 8 9 10 11 12\n";
  const PolygonSoup s = parse(text);
  ASSERT_EQ(s.face_count(), 3);
  EXPECT_EQ(s.offsets, (std::vector<std::int64_t>{0, 4, 9, 21}));
  EXPECT_EQ(s.indices.back(), 11);
}

TEST(ObjRead, CrlfNoFinalNewlineBlankLinesLeadingBlanks) {
  const PolygonSoup s =
      parse("\r\n  v 0 0 0\r\n\tv 1 0 0\r\n\r\nv 0 1 0   \r\n\r\n  f 1 2 3\r\nf 3 2 1");
  ASSERT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.positions[2], (std::array<double, 3>{0, 1, 0}));
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{2, 3, 5}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{7, 8}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{2, 1, 0}));
}

TEST(ObjRead, CrOnlyLineEndsAreLineBreaks) {
  // Old Mac OS text: every line ends in a lone '\r'; the lines are counted as such.
  const PolygonSoup s = parse("# cr only\rv 0 0 0\rv 1 0 0\r\rv 0 1 0\rf 1 2 3\rf 3 2 \\\r1\r");
  ASSERT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{2, 3, 5}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{6, 7}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{2, 1, 0}));
  // Errors name the right line; "\r\n" is one line end, a lone '\r' another.
  expect_error("v 0 0 0\rv 0 0 0\r\nv 1.2.3 0 0\r", ErrorCode::BadNumber, 3);
  expect_error("v 0 0 0\rv 0 0 0\rv 0 1 0\rf 1 2 4\r", ErrorCode::BadIndex, 4);
}

TEST(ObjRead, CrOnlyFileIsSniffedAndReadFromDisk) {
  const std::string path =
      test::write_temp("cr_only.mesh", "# made on a Mac\rv 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r");
  const PolygonSoup s = read_soup(path);
  EXPECT_EQ(s.format, "obj");
  EXPECT_EQ(s.face_count(), 1);
}

TEST(ObjRead, Comments) {
  const PolygonSoup s = parse(
      "# header comment\n"
      "v 0 0 0 # trailing\n"
      "v 1 0 0#glued\n"
      "v 0 1 0\n"
      "#f 1 2 3\n"
      "   # indented comment\n"
      "f 1 2 3#glued 1 2\n"
      "f 3 2 1 # 1\n");
  ASSERT_EQ(s.vertex_count(), 3);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, 0, 0}));
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(s.offsets, (std::vector<std::int64_t>{0, 3, 6}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{7, 8}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjRead, VertexWithWeightOrColours) {
  const PolygonSoup s = parse("v 0 0 0 1\nv 1 0 0 0.5 0.25 0.125\nv 0 1 0 1 2 3 4\nf 1 2 3\n");
  ASSERT_EQ(s.vertex_count(), 3);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.positions[2], (std::array<double, 3>{0, 1, 0}));
  // Catalogue item 17: colours are ignored with one warning for the file; a weight w alone
  // (line 1) is not a colour.
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"ignored the colours (values after x y z) of 2 "
                                                  "'v' lines, the first at line 2"}));
  const PolygonSoup w = parse("v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 0.5\nf 1 2 3\n");
  EXPECT_TRUE(w.warnings.empty()) << w.warnings.front();
  // Colours on a continued line count once; the first such line is named.
  const PolygonSoup c = parse("v 0 0 0\nv 1 0 0 \\\n 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n");
  EXPECT_EQ(c.warnings, (std::vector<std::string>{"ignored 1 'l' line (polylines)",
                                                  "ignored the colours (values after x y z) of 1 "
                                                  "'v' line, the first at line 2"}));
}

TEST(ObjRead, NumberFormats) {
  const PolygonSoup s = parse("v +1 2. -3.5e2\nv 1E2 .5 -0\nv 1e-300 -2.5E+3 7\nf 1 2 3\n");
  EXPECT_EQ(s.positions[0], (std::array<double, 3>{1, 2, -350}));
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{100, 0.5, 0}));
  EXPECT_EQ(s.positions[2], (std::array<double, 3>{1e-300, -2500, 7}));
}

TEST(ObjRead, NanAndInfAreValuesForValidation) {
  const PolygonSoup s = parse("v nan inf -inf\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(std::isnan(s.positions[0][0]));
  EXPECT_EQ(s.positions[0][1], INFINITY);
  EXPECT_EQ(s.positions[0][2], -INFINITY);
}

TEST(ObjRead, LineContinuation) {
  const PolygonSoup s =
      parse("v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\  \n 4 3\nf 1 2 3\n");
  ASSERT_EQ(s.vertex_count(), 4);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{1, 2, 4, 5}));
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, 3, 2}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{6, 8}));
}

TEST(ObjRead, Utf8ByteOrderMark) {
  const PolygonSoup s = parse("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(s.vertex_count(), 3);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjRead, IgnoredKeywordsWarnOncePerKeywordWithCounts) {
  const PolygonSoup s =
      parse("mtllib a.mtl\no thing\ng group\n" + kTriangle +
            "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 1\nvp 0.5\ns 1\nusemtl red\nusemtl blue\n"
            "l 1 2\np 3\nfoo bar\nfoo\ncstype bspline\n"
            "f 1/1/1 2/2/2 3/3/2\n");
  ASSERT_EQ(s.face_count(), 1);
  const std::vector<std::string> expected = {
      "ignored 1 'mtllib' line (materials)",     "ignored 1 'o' line (object names)",
      "ignored 1 'g' line (group names)",        "ignored 3 'vt' lines (texture coordinates)",
      "ignored 2 'vn' lines (normals)",          "ignored 1 'vp' line (parameter-space vertices)",
      "ignored 1 's' line (smoothing groups)",   "ignored 2 'usemtl' lines (materials)",
      "ignored 1 'l' line (polylines)",          "ignored 1 'p' line (points)",
      "ignored 2 'foo' lines (unknown keyword)", "ignored 1 'cstype' line (unknown keyword)",
  };
  EXPECT_EQ(s.warnings, expected);
}

TEST(ObjRead, ManyDistinctUnknownKeywordsAreSummed) {
  std::string text = kTriangle + "f 1 2 3\n";
  for (int i = 0; i < 40; ++i) text += "kw" + std::to_string(i) + " 1\n";
  const PolygonSoup s = parse(text);
  ASSERT_EQ(s.warnings.size(), 17u);
  EXPECT_EQ(s.warnings[0], "ignored 1 'kw0' line (unknown keyword)");
  EXPECT_EQ(s.warnings[16], "ignored 24 more lines with other unknown keywords");
}

TEST(ObjRead, NonAsciiAndNulBytesInIgnoredLines) {
  const std::string text = kTriangle + std::string("\xC3\xA9t\xC3\xA9 1 2\n# caf\xC3\xA9\n") +
                           std::string(1, '\0') + "x 1\n" + "f 1 2 3 # \xFF\xFE\n";
  const PolygonSoup s = parse(text);
  ASSERT_EQ(s.face_count(), 1);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0], "ignored 1 '\\xc3\\xa9t\\xc3\\xa9' line (unknown keyword)");
  EXPECT_EQ(s.warnings[1], "ignored 1 '\\x00x' line (unknown keyword)");
}

TEST(ObjRead, MegabyteLines) {
  std::string text = kTriangle;
  text += "# " + std::string(1 << 20, 'c') + "\n";
  text += "vt" + std::string(1 << 20, ' ') + "1 2\n";
  text += "f 1 2 3" + std::string(1 << 20, ' ') + "\n";
  text += "g " + std::string(1 << 20, 'x') + "\n";
  std::string big_key(1 << 20, 'k');
  text += big_key + " 1\n";
  const PolygonSoup s = parse(text);
  ASSERT_EQ(s.face_count(), 1);
  EXPECT_EQ(s.face_source[0], 6);
  ASSERT_EQ(s.warnings.size(), 3u);
  EXPECT_EQ(s.warnings[2], "ignored 1 '" + std::string(32, 'k') + "' line (unknown keyword)");

  const std::string msg = expect_error(kTriangle + "v 1 2 " + std::string(1 << 20, '7') + "x\n",
                                       ErrorCode::BadNumber, 4);
  EXPECT_LT(msg.size(), 200u) << "the bad token is cut in the message";
}

TEST(ObjRead, ReservationGuessDoesNotLimitLeadingBlankRecords) {
  std::string text;
  for (int i = 0; i < 100; ++i)
    text += "  v " + std::to_string(i) + " " + std::to_string(i % 7) + " 1\n";
  for (int i = 0; i < 98; ++i) text += "\tf " + std::to_string(i + 1) + " -1 -2\n";
  const PolygonSoup s = parse(text);
  EXPECT_EQ(s.vertex_count(), 100);
  EXPECT_EQ(s.face_count(), 98);
  EXPECT_EQ(face(s, 97), (std::vector<std::int32_t>{97, 99, 98}));
}

TEST(ObjRead, GeneratedGridWithRelativeIndices) {
  // An n x n grid of quads whose faces use relative indices, written right after each row.
  const int n = 150;
  std::string text;
  std::int64_t expected_faces = 0;
  for (int r = 0; r <= n; ++r) {
    for (int c = 0; c <= n; ++c) {
      text += "v " + std::to_string(c) + " " + std::to_string(r) + " 0\n";
    }
    if (r == 0) continue;
    // Vertex (r', c) is row r' of the rows read so far; -1 is (r, n).
    for (int c = 0; c < n; ++c) {
      const int a = -(n + 1) * 2 + c;  // (r-1, c) relative to the end of row r
      text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " +
              std::to_string(a + n + 2) + " " + std::to_string(a + n + 1) + "\n";
      ++expected_faces;
    }
  }
  const PolygonSoup s = parse(text);
  ASSERT_EQ(s.vertex_count(), (n + 1) * (n + 1));
  ASSERT_EQ(s.face_count(), expected_faces);
  // The last face is the quad (n-1, n-1), (n-1, n), (n, n), (n, n-1).
  const std::int32_t last = (n + 1) * (n + 1) - 1;
  EXPECT_EQ(face(s, expected_faces - 1),
            (std::vector<std::int32_t>{last - n - 2, last - n - 1, last, last - 1}));
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, n + 2, n + 1}));
}

// ---- errors, one case each, with the exact code and line ----

TEST(ObjErrors, MalformedCoordinates) {
  expect_error("v 0 0 0\nv 1.2.3 0 0\n", ErrorCode::BadNumber, 2);
  expect_error("v 0 0 1e99999\n", ErrorCode::BadNumber, 1);
  expect_error("\n\nv 0 1,5 0\n", ErrorCode::BadNumber, 3);
  expect_error("v 0 0 -\n", ErrorCode::BadNumber, 1);
  expect_error("v 0x1 0 0\n", ErrorCode::BadNumber, 1);
  expect_error("v 1 2 3.1+e2\n", ErrorCode::BadNumber, 1);
  const std::string msg = expect_error("v 0 1,5 0\n", ErrorCode::BadNumber, 1);
  EXPECT_NE(msg.find("'1,5'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("y coordinate"), std::string::npos) << msg;
}

TEST(ObjErrors, MissingCoordinate) {
  const std::string msg = expect_error(kTriangle + "v 1 2\nf 1 2 3\n", ErrorCode::BadNumber, 4);
  EXPECT_NE(msg.find("missing z coordinate"), std::string::npos) << msg;
  expect_error("v\n", ErrorCode::BadNumber, 1);
  expect_error("v 1 2 # 3\n", ErrorCode::BadNumber, 1);
  expect_error("v 1 2", ErrorCode::BadNumber, 1);
}

TEST(ObjErrors, NulInsideANumber) {
  expect_error(std::string("v 0 0 0\nv 1") + '\0' + " 2 3\n", ErrorCode::BadNumber, 2);
  expect_error(kTriangle + "f 1 2" + '\0' + " 3\n", ErrorCode::BadNumber, 4);
}

TEST(ObjErrors, IndexZero) {
  const std::string msg = expect_error(kTriangle + "f 1 2 3\nf 0 1 2\n", ErrorCode::BadIndex, 5);
  EXPECT_EQ(msg, "index 0 is not allowed; OBJ indices start at 1");
  expect_error(kTriangle + "f 1/0 2 0//1\n", ErrorCode::BadIndex, 4);
}

TEST(ObjErrors, ForwardReference) {
  const std::string msg =
      expect_error("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", ErrorCode::BadIndex, 3);
  EXPECT_NE(msg.find("index 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 vertices"), std::string::npos) << msg;
}

TEST(ObjErrors, IndexOutOfRange) {
  const std::string msg = expect_error(kTriangle + "\n\nf 1 2 9\n", ErrorCode::BadIndex, 6);
  EXPECT_NE(msg.find("index 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 vertices"), std::string::npos) << msg;
}

TEST(ObjErrors, RelativeIndexBeforeFirstVertex) {
  const std::string msg = expect_error(kTriangle + "f -1 -2 -4\n", ErrorCode::BadIndex, 4);
  EXPECT_NE(msg.find("-4"), std::string::npos) << msg;
  expect_error("f -1 -2 -3\nv 0 0 0\n", ErrorCode::BadIndex, 1);
}

TEST(ObjErrors, IndexOverflow) {
  expect_error(kTriangle + "f 1 2 99999999999\n", ErrorCode::IndexOverflow, 4);
  expect_error(kTriangle + "f 1 2 2147483648\n", ErrorCode::IndexOverflow, 4);
  expect_error(kTriangle + "f 1 2 -99999999999\n", ErrorCode::IndexOverflow, 4);
  expect_error(kTriangle + "f 1 2 99999999999999999999999/1\n", ErrorCode::IndexOverflow, 4);
  // 2147483647 fits: it is merely out of range here.
  expect_error(kTriangle + "f 1 2 2147483647\n", ErrorCode::BadIndex, 4);
}

TEST(ObjErrors, FewerThanThreeCorners) {
  const std::string msg = expect_error(kTriangle + "f 1 2\n", ErrorCode::FewIndices, 4);
  EXPECT_NE(msg.find("has 2"), std::string::npos) << msg;
  expect_error(kTriangle + "f\n", ErrorCode::FewIndices, 4);
  expect_error(kTriangle + "f 1 2 # 3\n", ErrorCode::FewIndices, 4);
}

TEST(ObjErrors, GarbageIndex) {
  const std::string msg = expect_error(kTriangle + "f 1 x 3\n", ErrorCode::BadNumber, 4);
  EXPECT_NE(msg.find("'x'"), std::string::npos) << msg;
  expect_error(kTriangle + "f 1 2 3.0\n", ErrorCode::BadNumber, 4);
  expect_error(kTriangle + "f 1 /2 3\n", ErrorCode::BadNumber, 4);
  expect_error(kTriangle + "f 1 2 3 \\ 4\n", ErrorCode::BadNumber, 4);
}

TEST(ObjErrors, OverEachConfiguredLimit) {
  ReadOptions vertices;
  vertices.max_vertices = 3;
  EXPECT_EQ(parse(kTriangle + "f 1 2 3\n", vertices).face_count(), 1);
  std::string msg =
      expect_error(kTriangle + "v 1 1 0\nf 1 2 3\n", ErrorCode::TooLarge, 4, vertices);
  EXPECT_NE(msg.find("3 vertices"), std::string::npos) << msg;

  ReadOptions faces;
  faces.max_faces = 2;
  EXPECT_EQ(parse(kTriangle + "f 1 2 3\nf 3 2 1\n", faces).face_count(), 2);
  msg = expect_error(kTriangle + "f 1 2 3\nf 1 2 3\n\nf 1 2 3\n", ErrorCode::TooLarge, 7, faces);
  EXPECT_NE(msg.find("2 faces"), std::string::npos) << msg;

  ReadOptions corners;
  corners.max_corners = 7;
  EXPECT_EQ(parse(kTriangle + "f 1 2 3\nf 1 2 3 1\n", corners).indices.size(), 7u);
  msg = expect_error(kTriangle + "f 1 2 3\nf 1 2 3\nf 1 2 3\n", ErrorCode::TooLarge, 6, corners);
  EXPECT_NE(msg.find("7 face corners"), std::string::npos) << msg;

  ReadOptions polygon;
  polygon.max_face_corners = 4;
  EXPECT_EQ(parse(kTriangle + "f 1 2 3 1\nf 1 2 3 1\n", polygon).face_count(), 2);
  msg = expect_error(kTriangle + "f 1 2 3\nf 1 2 3 1 2\n", ErrorCode::TooLarge, 5, polygon);
  EXPECT_NE(msg.find("more than 4 corners"), std::string::npos) << msg;
  // The default allows 10000 corners in one polygon.
  std::string big = kTriangle + "f";
  for (int i = 0; i < 10000; ++i) big += " 1";
  EXPECT_EQ(parse(big + "\n").face_size(0), 10000);
  expect_error(big + " 1\n", ErrorCode::TooLarge, 4);
}

TEST(ObjErrors, CornerTextureAndNormalPartsMustBeIntegers) {
  std::string msg = expect_error(kTriangle + "f 1 2 3\nf 2/a/b 3/x 1\n", ErrorCode::BadNumber, 5);
  EXPECT_NE(msg.find("'2/a/b'"), std::string::npos) << msg;
  msg = expect_error(kTriangle + "f 1 2/x 3\n", ErrorCode::BadNumber, 4);
  EXPECT_NE(msg.find("'2/x'"), std::string::npos) << msg;
  expect_error(kTriangle + "f 1 2//1.5 3\n", ErrorCode::BadNumber, 4);
  expect_error(kTriangle + "f 1 2/1/2/3 3\n", ErrorCode::BadNumber, 4);  // a fourth part
  expect_error(kTriangle + "f 1 2/1x 3\n", ErrorCode::BadNumber, 4);
  // Empty parts, signs, and values out of any range are fine: 'vt' and 'vn' are ignored.
  const PolygonSoup s =
      parse(kTriangle + "f 1/ 2// 3/+4/-5\nf 1/99999999999999999999 2/0/0 3//7\n");
  ASSERT_EQ(s.face_count(), 2);
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{0, 1, 2}));
}

TEST(ObjErrors, Utf16And32TextIsRefusedByName) {
  struct Case {
    std::string bom;
    const char* encoding;
  };
  const Case cases[] = {{"\xFE\xFF", "UTF-16"},
                        {"\xFF\xFE", "UTF-16"},
                        {std::string("\xFF\xFE\0\0", 4), "UTF-32"},
                        {std::string("\0\0\xFE\xFF", 4), "UTF-32"}};
  for (const Case& c : cases) {
    // "v 0 0 0" ... in the encoding, roughly: the bytes after the mark do not matter.
    std::string text = c.bom;
    for (const char ch : kTriangle + "f 1 2 3\n") text += std::string{'\0', ch};
    const std::string msg = expect_error(text, ErrorCode::BadHeader, 1);
    EXPECT_EQ(msg, std::string("the file is ") + c.encoding + " encoded; save it as ASCII/UTF-8");
  }
  // Read from a file, the extension picks the reader (the content names no format).
  const std::string path = test::write_temp("utf16.obj", std::string("\xFF\xFEv\0 \0", 6));
  try {
    read_soup(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::BadHeader) << e.what();
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.where().byte, 0);
  }
}

TEST(ObjErrors, MessagesShowFileBytesEscapedAndCut) {
  const std::string msg = expect_error(
      kTriangle + "v 0 0 \xC3\xA9\x01" + std::string(500, 'z') + "\n", ErrorCode::BadNumber, 4);
  EXPECT_NE(msg.find("'\\xc3\\xa9\\x01zzz"), std::string::npos) << msg;
  EXPECT_LT(msg.size(), 200u);
  for (const char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << msg;
}

TEST(ObjErrors, EmptyFiles) {
  std::string msg = expect_error("# only a comment\n\n", ErrorCode::Empty, -1);
  EXPECT_NE(msg.find("no vertices"), std::string::npos) << msg;
  msg = expect_error("vt 0 0\ng x\n", ErrorCode::Empty, -1);
  EXPECT_NE(msg.find("no vertices"), std::string::npos) << msg;
  msg = expect_error(kTriangle + "l 1 2 3\n", ErrorCode::Empty, -1);
  EXPECT_NE(msg.find("no faces"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 'l' lines"), std::string::npos) << msg;
}

// Each handwritten corpus file, read through read_soup (content sniffing, then the extension).
TEST(ObjErrors, CorpusFiles) {
  struct Case {
    const char* file;
    ErrorCode code;
    std::int64_t line;
  };
  const Case cases[] = {
      {"obj/bad_number.obj", ErrorCode::BadNumber, 4},
      {"obj/overflow_coordinate.obj", ErrorCode::BadNumber, 3},
      {"obj/comma_decimal.obj", ErrorCode::BadNumber, 2},
      {"obj/missing_coordinate.obj", ErrorCode::BadNumber, 3},
      {"obj/index_zero.obj", ErrorCode::BadIndex, 6},
      {"obj/forward_reference.obj", ErrorCode::BadIndex, 4},
      {"obj/index_out_of_range.obj", ErrorCode::BadIndex, 6},
      {"obj/negative_before_first.obj", ErrorCode::BadIndex, 5},
      {"obj/index_overflow.obj", ErrorCode::IndexOverflow, 5},
      {"obj/two_corners.obj", ErrorCode::FewIndices, 5},
      {"obj/garbage_index.obj", ErrorCode::BadNumber, 5},
      {"obj/no_vertices.obj", ErrorCode::Empty, -1},
      {"obj/no_faces.obj", ErrorCode::Empty, -1},
      {"obj/utf16le.obj", ErrorCode::BadHeader, 1},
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

TEST(ObjRead, CorpusTetrahedronWithEverything) {
  const PolygonSoup s = read_soup(corpus("obj/tetrahedron_mixed.obj"));
  ASSERT_EQ(s.vertex_count(), 4);
  ASSERT_EQ(s.face_count(), 4);
  EXPECT_EQ(s.vertex_source, (std::vector<std::int64_t>{4, 5, 6, 7}));
  EXPECT_EQ(s.face_source, (std::vector<std::int64_t>{13, 14, 15, 16}));
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int32_t>{0, 3, 1}));
  EXPECT_EQ(face(s, 2), (std::vector<std::int32_t>{0, 2, 3}));
  EXPECT_EQ(face(s, 3), (std::vector<std::int32_t>{1, 3, 2}));
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"ignored 1 'o' line (object names)",
                                                  "ignored 2 'vt' lines (texture coordinates)",
                                                  "ignored 1 'vn' line (normals)"}));
}

// ---- real meshes (counts checked with /work/shared/tools/meshcheck.py and grep) ----

TEST(ObjRead, SpotQuads) {
  const PolygonSoup s = read_soup(shared_mesh("spot_quads.obj"));
  EXPECT_EQ(s.vertex_count(), 2930);
  ASSERT_EQ(s.face_count(), 2928);
  for (std::int64_t f = 0; f < s.face_count(); ++f) ASSERT_EQ(s.face_size(f), 4) << f;
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{5, 734, 738, 737}));  // f 6/1 735/2 739/3 738/4
  EXPECT_EQ(s.face_source[0], 6156);
  EXPECT_EQ(s.warnings,
            (std::vector<std::string>{"ignored 3225 'vt' lines (texture coordinates)"}));
}

TEST(ObjRead, Fish) {
  const PolygonSoup s = read_soup(shared_mesh("fish.obj"));
  EXPECT_EQ(s.vertex_count(), 945);
  ASSERT_EQ(s.face_count(), 1886);
  EXPECT_EQ(static_cast<std::int64_t>(s.indices.size()), 3 * 1886);
  EXPECT_EQ(s.positions[0], (std::array<double, 3>{-0.498885, -0.00960683, -0.0437862}));
  EXPECT_EQ(face(s, 1885), (std::vector<std::int32_t>{943, 940, 944}));  // f 944//1886 ...
  EXPECT_EQ(s.face_source[0], 2832);
  EXPECT_EQ(s.warnings, (std::vector<std::string>{"ignored 1886 'vn' lines (normals)"}));
}

TEST(ObjRead, Spot) {
  const PolygonSoup s = read_soup(shared_mesh("spot.obj"));
  EXPECT_EQ(s.vertex_count(), 2930);
  ASSERT_EQ(s.face_count(), 5856);
  EXPECT_EQ(static_cast<std::int64_t>(s.indices.size()), 3 * 5856);
  EXPECT_EQ(face(s, 0), (std::vector<std::int32_t>{738, 734, 735}));  // f 739/1 735/2 736/3
  EXPECT_EQ(s.warnings,
            (std::vector<std::string>{"ignored 3225 'vt' lines (texture coordinates)"}));
}

// ---- the assimp sample files: each parses or throws an Error, as listed ----

struct Expected {
  bool parses;
  std::int64_t vertices_or_line;  // vertex count, or the error line
  std::int64_t faces;             // face count (when it parses)
  ErrorCode code;                 // when it throws
};

#ifdef SPHEREMORPH_ASSIMP_DIR  // defined where Debian's assimp-testmodels is installed
TEST(ObjRead, AssimpSamples) {
  // Counts from meshcheck.py; errors from reading each file.
  const std::map<std::string, Expected> expected = {
      {"OBJ/WusonOBJ.obj", {true, 2117, 3732, ErrorCode::Internal}},
      {"OBJ/box.obj", {true, 8, 6, ErrorCode::Internal}},
      {"OBJ/box_UTF16BE.obj", {false, 1, 0, ErrorCode::BadHeader}},  // UTF-16 encoded
      {"OBJ/box_longline.obj", {true, 8, 6, ErrorCode::Internal}},
      {"OBJ/box_mat_with_spaces.obj", {true, 8, 6, ErrorCode::Internal}},
      {"OBJ/box_without_lineending.obj", {true, 8, 6, ErrorCode::Internal}},
      {"OBJ/concave_polygon.obj", {true, 64, 1, ErrorCode::Internal}},
      {"OBJ/cube_mtllib_after_g.obj", {true, 8, 12, ErrorCode::Internal}},
      {"OBJ/cube_usemtl.obj", {true, 8, 12, ErrorCode::Internal}},
      {"OBJ/cube_with_vertexcolors.obj", {true, 8, 12, ErrorCode::Internal}},
      {"OBJ/cube_with_vertexcolors_uni.obj", {true, 8, 12, ErrorCode::Internal}},
      {"OBJ/empty_mat.obj", {true, 130, 256, ErrorCode::Internal}},
      {"OBJ/multiple_spaces.obj", {true, 4, 1, ErrorCode::Internal}},
      {"OBJ/number_formats.obj", {false, 11, 0, ErrorCode::BadNumber}},  // 3.1+e2
      {"OBJ/point_cloud.obj", {false, -1, 0, ErrorCode::Empty}},
      {"OBJ/regr01.obj", {true, 2108, 2710, ErrorCode::Internal}},
      {"OBJ/regr_3429812.obj", {true, 4, 3, ErrorCode::Internal}},
      {"OBJ/space_in_material_name.obj", {true, 64, 1, ErrorCode::Internal}},
      {"OBJ/spider.obj", {true, 762, 1368, ErrorCode::Internal}},
      {"OBJ/testline.obj", {false, -1, 0, ErrorCode::Empty}},
      {"OBJ/testmixed.obj", {true, 8, 6, ErrorCode::Internal}},
      {"OBJ/testpoints.obj", {false, -1, 0, ErrorCode::Empty}},
      {"invalid/empty.obj", {false, -1, 0, ErrorCode::Empty}},
      {"invalid/malformed.obj", {false, 23, 0, ErrorCode::BadIndex}},     // f 4 12 2 1
      {"invalid/malformed2.obj", {false, 23, 0, ErrorCode::FewIndices}},  // a bare "f"
      {"OFF/Cube.off", {true, 8, 6, ErrorCode::Internal}},
      {"OFF/Wuson.off", {true, 3205, 3732, ErrorCode::Internal}},
      {"OFF/invalid.off", {false, 6, 0, ErrorCode::FewIndices}},        // a face "0"
      {"invalid/OutOfMemory.off", {false, 2, 0, ErrorCode::TooLarge}},  // 353535235358 vertices
      {"invalid/empty.off", {false, -1, 0, ErrorCode::Empty}},
  };
  const std::filesystem::path root = SPHEREMORPH_ASSIMP_DIR;
  int parsed = 0;
  int threw = 0;
  int seen = 0;
  for (const char* dir : {"OBJ", "OFF", "invalid"}) {
    for (const auto& entry : std::filesystem::directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".obj" && ext != ".off") continue;
      const std::string rel = std::string(dir) + "/" + entry.path().filename().string();
      SCOPED_TRACE(rel);
      ++seen;
      const auto it = expected.find(rel);
      ASSERT_NE(it, expected.end()) << "a sample file this test does not know";
      const Expected& want = it->second;
      try {
        const PolygonSoup s = read_soup(entry.path().string());
        ++parsed;
        EXPECT_TRUE(want.parses);
        EXPECT_EQ(s.vertex_count(), want.vertices_or_line);
        EXPECT_EQ(s.face_count(), want.faces);
      } catch (const Error& e) {
        ++threw;
        EXPECT_FALSE(want.parses) << e.what();
        EXPECT_EQ(error_code_name(e.code()), std::string(error_code_name(want.code))) << e.what();
        EXPECT_EQ(e.where().line, want.vertices_or_line) << e.what();
      }
    }
  }
  EXPECT_EQ(seen, static_cast<int>(expected.size()));
  EXPECT_EQ(parsed, 19);
  EXPECT_EQ(threw, 11);
}
#endif

}  // namespace
}  // namespace spheremorph
