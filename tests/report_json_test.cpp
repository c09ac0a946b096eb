// validation_json(ValidationReport): the exact key set and order, values, nulls for undefined or
// non-finite numbers, indentation, and bytes that are not UTF-8.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/prepare/validate.h"
#include "spheremorph/report/check_json.h"

namespace {

using nlohmann::ordered_json;
using spheremorph::json_text;
using spheremorph::validate;
using spheremorph::validation_json;
using spheremorph::test::soup_of;
using spheremorph::test::tetrahedron;

ordered_json parsed(const spheremorph::ValidationReport& r) {
  return ordered_json::parse(json_text(validation_json(r)));
}

TEST(ReportJson, KeysInOrder) {
  const auto j = parsed(validate(tetrahedron()));
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  const std::vector<std::string> want{"vertices",
                                      "faces",
                                      "edges",
                                      "faces_by_size",
                                      "nonfinite_vertices",
                                      "unreferenced_vertices",
                                      "duplicate_positions",
                                      "faces_fewer_than_3",
                                      "faces_repeating_index",
                                      "zero_area_faces",
                                      "duplicate_faces",
                                      "polygons_without_fan",
                                      "boundary_edges",
                                      "boundary_loops",
                                      "boundary_loop_lengths",
                                      "boundary_edges_first",
                                      "nonmanifold_edges",
                                      "nonmanifold_edges_first",
                                      "nonmanifold_vertices",
                                      "nonmanifold_vertices_first",
                                      "misoriented_edges",
                                      "misoriented_edges_first",
                                      "components",
                                      "component_faces",
                                      "patches",
                                      "euler_characteristic",
                                      "genus",
                                      "orientable",
                                      "consistently_oriented",
                                      "closed",
                                      "manifold",
                                      "surface_area",
                                      "signed_volume",
                                      "bbox_min",
                                      "bbox_max",
                                      "orientation",
                                      "usable",
                                      "problems",
                                      "warnings"};
  EXPECT_EQ(keys, want);
}

TEST(ReportJson, TetrahedronValues) {
  const auto j = parsed(validate(tetrahedron()));
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["faces"], 4);
  EXPECT_EQ(j["edges"], 6);
  EXPECT_EQ(j["faces_by_size"], ordered_json::parse(R"({"3": 4})"));
  EXPECT_EQ(j["nonfinite_vertices"], ordered_json::parse(R"({"count": 0, "first": []})"));
  EXPECT_EQ(j["boundary_edges"], 0);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["boundary_loop_lengths"], ordered_json::array());
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["component_faces"], ordered_json::parse("[4]"));
  ASSERT_EQ(j["patches"].size(), 1u);
  EXPECT_EQ(j["patches"][0], ordered_json::parse(R"({"faces": 4, "vertices": 4, "edges": 6,
      "boundary_edges": 0, "boundary_loops": 0, "nonmanifold_edges": 0,
      "euler_characteristic": 2, "orientable": true, "genus": 0})"));
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_NEAR(j["signed_volume"].get<double>(), 8.0 / 3.0, 1e-14);
  EXPECT_NEAR(j["surface_area"].get<double>(), 8 * std::sqrt(3.0), 1e-13);
  EXPECT_EQ(j["bbox_min"], ordered_json::parse("[-1.0, -1.0, -1.0]"));
  EXPECT_EQ(j["orientation"], "outward");
  EXPECT_EQ(j["usable"], true);
  EXPECT_EQ(j["problems"], ordered_json::array());
  EXPECT_EQ(j["warnings"], ordered_json::array());
}

TEST(ReportJson, ProblemsSamplesAndNulls) {
  // The octahedron without face (0, 2, 4): one hole, no orientation.
  const auto open =
      soup_of(spheremorph::test::octahedron().positions,
              {{2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  const auto j = parsed(validate(open));
  EXPECT_EQ(j["usable"], false);
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_EQ(j["problems"][0]["code"], "NOT_CLOSED");
  EXPECT_EQ(j["problems"][0]["message"].get<std::string>().rfind("3 boundary edges in 1 loop", 0),
            0u);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["boundary_loop_lengths"], ordered_json::parse("[3]"));
  EXPECT_EQ(j["boundary_edges_first"], ordered_json::parse("[[4, 2], [0, 4], [2, 0]]"));
  EXPECT_TRUE(j["orientation"].is_null());
  EXPECT_EQ(j["closed"], false);

  // Two components: no single genus.
  auto two = tetrahedron();
  const auto t = tetrahedron();
  for (const auto& p : t.positions) two.positions.push_back({p[0] + 5, p[1], p[2]});
  for (std::int64_t f = 0; f < t.face_count(); ++f) {
    std::int32_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = t.face_begin(f)[k] + 4;
    two.add_face(c, 3);
  }
  const auto k = parsed(validate(two));
  EXPECT_TRUE(k["genus"].is_null());
  EXPECT_EQ(k["patches"].size(), 2u);
  EXPECT_EQ(k["problems"][0]["code"], "COMPONENTS");

  // Inward.
  const auto in = parsed(
      validate(soup_of(tetrahedron().positions, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})));
  EXPECT_EQ(in["orientation"], "inward");
  EXPECT_EQ(in["usable"], true);
  EXPECT_EQ(in["warnings"][0], "faces oriented inward (negative signed volume)");
}

TEST(ReportJson, NonFiniteNumbersAreNull) {
  auto s = tetrahedron();
  s.positions[1][0] = std::numeric_limits<double>::infinity();
  const auto r = validate(s);
  const auto j =
      ordered_json::parse(json_text(validation_json(r)));  // strict JSON: no NaN or Infinity tokens
  EXPECT_TRUE(j["bbox_max"][0].is_null());
  EXPECT_EQ(j["bbox_max"][1], 1.0);
  EXPECT_TRUE(j["surface_area"].is_null());
  EXPECT_TRUE(j["signed_volume"].is_null());
  EXPECT_EQ(j["nonfinite_vertices"], ordered_json::parse(R"({"count": 1, "first": [1]})"));
  EXPECT_EQ(j["problems"][0]["code"], "NONFINITE");
}

TEST(ReportJson, IndentAndCompact) {
  const auto r = validate(tetrahedron());
  const std::string compact = json_text(validation_json(r));
  EXPECT_EQ(compact.find('\n'), std::string::npos);
  EXPECT_EQ(compact.rfind("{\"vertices\":4,\"faces\":4,", 0), 0u);
  const std::string pretty = json_text(validation_json(r), 2);
  EXPECT_EQ(pretty.rfind("{\n  \"vertices\": 4,\n  \"faces\": 4,", 0), 0u);
  EXPECT_EQ(ordered_json::parse(pretty), ordered_json::parse(compact));
}

TEST(ReportJson, BytesThatAreNotUtf8AreReplaced) {
  spheremorph::ValidationReport r;
  r.problems.push_back({spheremorph::ErrorCode::NotClosed, "file \xff\xfe.obj: 2 loops"});
  r.warnings.push_back("bad \xc3");
  const std::string text = json_text(validation_json(r));
  const auto j = ordered_json::parse(text);  // valid JSON
  EXPECT_EQ(j["problems"][0]["code"], "NOT_CLOSED");
  EXPECT_EQ(j["problems"][0]["message"], "file \xef\xbf\xbd\xef\xbf\xbd.obj: 2 loops");
  EXPECT_EQ(j["usable"], false);
}

}  // namespace
