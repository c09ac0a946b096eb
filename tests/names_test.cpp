// The name tables (core/names.h) through the umbrella header: every table's names are distinct,
// parse inverts name for every row, unknown names and values are refused, and the lists the CLI
// shows are built from the rows in order.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "spheremorph/spheremorph.h"

namespace {

using namespace spheremorph;

template <class E, std::size_t N>
void expect_round_trip(const NameTable<E, N>& table) {
  std::set<std::string> seen;
  for (const NamedValue<E>& row : table.rows) {
    EXPECT_TRUE(seen.insert(row.name).second) << "repeated name " << row.name;
    const std::optional<E> back = table.parse(row.name);
    ASSERT_TRUE(back.has_value()) << row.name;
    EXPECT_EQ(*back, row.value) << row.name;
    EXPECT_STREQ(table.name(row.value), row.name);
  }
  EXPECT_FALSE(table.parse("no such name").has_value());
  EXPECT_EQ(table.names().size(), N);
}

TEST(NameTables, EveryTableRoundTrips) {
  expect_round_trip(kErrorCodeNames);
  expect_round_trip(kStageNames);
  expect_round_trip(kFormatNames);
  expect_round_trip(kOrientationNames);
  expect_round_trip(kSphereInitNames);
  expect_round_trip(kSphereObjectiveNames);
  expect_round_trip(kMergedOriginNames);
  expect_round_trip(kFeatureModeNames);
}

TEST(NameTables, ErrorCodesAreAllNamedAndStable) {
  // Every code from 1 to the last has a name; the names are part of the public contract.
  for (int c = 1; c <= static_cast<int>(ErrorCode::RenderFailed); ++c) {
    EXPECT_STRNE(error_code_name(static_cast<ErrorCode>(c)), "UNKNOWN") << c;
  }
  EXPECT_STREQ(error_code_name(ErrorCode::NotClosed), "NOT_CLOSED");
  EXPECT_STREQ(error_code_name(ErrorCode::OverlayFailed), "OVERLAY_FAILED");
  EXPECT_STREQ(error_code_name(ErrorCode::RenderFailed), "RENDER_FAILED");
  EXPECT_STREQ(error_code_name(static_cast<ErrorCode>(999)), "UNKNOWN");
}

TEST(NameTables, ListsReadAsProse) {
  EXPECT_EQ(kSphereInitNames.list(), "auto, laplace, thermal, tutte or progressive");
  EXPECT_EQ(kSphereObjectiveNames.list(), "paper, area or equiareal");
  EXPECT_EQ(kFeatureModeNames.list(" and "), "auto, paper and off");
  EXPECT_EQ(kSphereInitNames.names(),
            (std::vector<std::string>{"auto", "laplace", "thermal", "tutte", "progressive"}));
}

TEST(NameTables, StagesNameTheReportsStages) {
  EXPECT_STREQ(stage_name(Stage::MapA), "map A");
  EXPECT_STREQ(stage_name(Stage::Overlay), "overlay");
  EXPECT_STREQ(stage_name(Stage::None), "");
  EXPECT_EQ(kStageNames.parse("export"), Stage::Export);
}

TEST(ErrorStage, InStageKeepsEverythingElse) {
  const Error e(ErrorCode::MapFailed, "collapsed", Location{"a.obj", 3, -1});
  EXPECT_EQ(e.stage(), Stage::None);
  const Error m = e.in_stage(Stage::MapB);
  EXPECT_EQ(m.stage(), Stage::MapB);
  EXPECT_EQ(m.code(), ErrorCode::MapFailed);
  EXPECT_EQ(m.message(), "collapsed");
  EXPECT_STREQ(m.what(), e.what());
}

TEST(Progress, NestedProgressPutsTheInnerStageInTheNote) {
  std::vector<std::string> seen;
  const ProgressFn outer = [&](const std::string& stage, double f, const std::string& note) {
    seen.push_back(stage + "|" + std::to_string(static_cast<int>(f * 100)) + "|" + note);
  };
  const ProgressFn inner = nested_progress(outer, "map A");
  inner("init", 0.5, "simplified");
  inner("walk A", 1.0, "");
  report_progress(inner, "certify", 0.0);
  report_progress(ProgressFn{}, "ignored", 0.0);  // nobody listens: nothing happens
  EXPECT_FALSE(nested_progress(ProgressFn{}, "x"));
  EXPECT_EQ(seen, (std::vector<std::string>{"map A|50|init: simplified", "map A|100|walk A",
                                            "map A|0|certify"}));
}

}  // namespace
