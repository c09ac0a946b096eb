#include "spheremorph/core/errors.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace spheremorph;

TEST(Errors, MessageCarriesLocationAndCode) {
  Error e(ErrorCode::BadIndex, "index 0 is not allowed", Location{"a.obj", 12, -1});
  EXPECT_STREQ(e.what(), "a.obj:12: BAD_INDEX: index 0 is not allowed");
  EXPECT_EQ(e.code(), ErrorCode::BadIndex);
  EXPECT_EQ(e.where().line, 12);
  EXPECT_EQ(e.message(), "index 0 is not allowed");
}

TEST(Errors, ByteOffsetLocation) {
  EXPECT_EQ(format_location(Location{"b.ply", -1, 4096}), "b.ply (byte 4096)");
  EXPECT_EQ(format_location(Location{"", -1, 7}), "byte 7");
  EXPECT_EQ(format_location(Location{"c.stl"}), "c.stl");
}

TEST(Errors, CodeNamesAreStableAndDistinct) {
  EXPECT_STREQ(error_code_name(ErrorCode::NotClosed), "NOT_CLOSED");
  EXPECT_EQ(static_cast<int>(ErrorCode::NotClosed), 14);
  std::set<std::string> names;
  for (int c = 1; c <= static_cast<int>(ErrorCode::Internal); ++c) {
    names.insert(error_code_name(static_cast<ErrorCode>(c)));
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(ErrorCode::Internal));
  EXPECT_EQ(names.count("UNKNOWN"), 0u);
}

TEST(Errors, FormatIdsTruncates) {
  EXPECT_EQ(format_ids({1, 2, 3}, 3), "1, 2, 3");
  EXPECT_EQ(format_ids({1, 2, 3}, 10, 2), "1, 2, ... (10 in all)");
}
