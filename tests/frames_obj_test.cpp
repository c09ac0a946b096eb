// OBJ frames of a morph: count and names (zero-padded, sorting in frame order), the first frame
// is A and the last B exactly as the OBJ writer writes them, the folder is created, nothing but
// the frames is left behind, and fewer than two frames are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "helpers.h"
#include "merged_fixture.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph::test {
namespace {

namespace fs = std::filesystem;

MergedMesh sample_merged() {
  const Mesh a = icosphere(2);
  return merged_of(a, stretched_rotated(a.V));
}

/// The names of the entries of a folder, sorted.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(FramesObj, WritesEveryFrameFromAToB) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  const fs::path dir = temp_dir() / "frames" / "nested";  // neither folder exists yet
  const std::vector<std::string> paths = write_frames_obj(dir.string(), "morph", m, lin, 5);
  ASSERT_EQ(paths.size(), 5u);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"morph_0.obj", "morph_1.obj", "morph_2.obj",
                                                    "morph_3.obj", "morph_4.obj"}));
  for (std::size_t i = 0; i < paths.size(); ++i)
    EXPECT_EQ(fs::path(paths[i]), dir / ("morph_" + std::to_string(i) + ".obj"));
  const std::vector<double> times = frame_times(5);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    // Frame i is the interpolator's shape at t_i, byte for byte as the OBJ writer encodes it.
    const Mesh expected{lin.positions(times[i]), m.F};
    EXPECT_EQ(read_file(paths[i]), encode_mesh(expected, Format::Obj)) << paths[i];
  }
  EXPECT_EQ(read_file(paths.front()), encode_mesh(Mesh{m.PA, m.F}, Format::Obj));
  EXPECT_EQ(read_file(paths.back()), encode_mesh(Mesh{m.PB, m.F}, Format::Obj));
  // The OBJ writer's shortest round-trip numbers read back to PB exactly.
  const Mesh last = to_mesh(read_soup(paths.back()));
  EXPECT_EQ(last.V, m.PB);
  EXPECT_EQ(last.F, m.F);
}

TEST(FramesObj, IndicesArePaddedToTheWidthOfTheLast) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  const fs::path dir = temp_dir() / "frames11";
  const std::vector<std::string> paths = write_frames_obj(dir.string(), "f", m, lin, 11);
  const std::vector<std::string> names = listing(dir);
  ASSERT_EQ(names.size(), 11u);
  EXPECT_EQ(names.front(), "f_00.obj");
  EXPECT_EQ(names[9], "f_09.obj");
  EXPECT_EQ(names.back(), "f_10.obj");
  // Sorted names are frame order.
  for (std::size_t i = 0; i < paths.size(); ++i)
    EXPECT_EQ(fs::path(paths[i]).filename().string(), names[i]);
}

TEST(FramesObj, FewerThanTwoFramesAreRefusedBeforeAnythingIsWritten) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  const fs::path dir = temp_dir() / "frames_refused";
  for (const int count : {1, 0, -2}) {
    const Error e = test::thrown_error([&] { write_frames_obj(dir.string(), "x", m, lin, count); });
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << count;
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(test::thrown_error([&] { write_frames_obj(dir.string(), "", m, lin, 2); }).code(),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(test::thrown_error([&] { write_frames_obj(dir.string(), "a/b", m, lin, 2); }).code(),
            ErrorCode::InvalidArgument);
}

TEST(FramesObj, AFileWhereTheFolderShouldBeIsAnIoError) {
  const MergedMesh m = sample_merged();
  const LinearInterpolator lin(m);
  const std::string file = write_temp("not_a_folder", "x");
  EXPECT_EQ(test::thrown_error([&] { write_frames_obj(file, "x", m, lin, 2); }).code(),
            ErrorCode::Io);
  EXPECT_EQ(read_file(file), "x");
}

}  // namespace
}  // namespace spheremorph::test
