// frames_obj.cpp: the in-between shapes of a morph as numbered OBJ files.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph {

namespace {

/// The number of decimal digits of n >= 0.
int digit_count(int n) {
  int digits = 1;
  for (; n >= 10; n /= 10) ++digits;
  return digits;
}

/// "<stem>_<i>.obj" with i padded by zeros to `width` digits, so the files sort in frame order.
std::string frame_name(const std::string& stem, int i, int width) {
  std::string index = std::to_string(i);
  if (static_cast<int>(index.size()) < width)
    index.insert(0, static_cast<std::size_t>(width) - index.size(), '0');
  return stem + "_" + index + ".obj";
}

}  // namespace

std::vector<std::string> write_frames_obj(const std::string& dir, const std::string& stem,
                                          const MergedMesh& merged,
                                          const Interpolator& interpolator, int count) {
  if (count < 2) {
    throw Error(ErrorCode::InvalidArgument,
                "frames: " + std::to_string(count) +
                    " frames asked for; at least 2 are needed (t = 0 and t = 1)");
  }
  if (stem.empty() || stem.find('/') != std::string::npos) {
    throw Error(ErrorCode::InvalidArgument,
                "frames: the file stem '" + stem + "' must be a non-empty name without '/'");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    throw Error(ErrorCode::Io,
                "frames: cannot create the folder '" + dir + "'" +
                    (ec ? ": " + ec.message() : std::string()),
                Location{dir});
  }
  const std::vector<double> times = frame_times(count);
  const int width = digit_count(count - 1);
  std::vector<std::string> paths;
  paths.reserve(times.size());
  Mesh frame;
  frame.F = merged.F;
  for (int i = 0; i < count; ++i) {
    frame.V = interpolator.positions(times[static_cast<std::size_t>(i)]);
    const std::string path = (std::filesystem::path(dir) / frame_name(stem, i, width)).string();
    write_mesh(path, frame, Format::Obj);  // atomic: a failure leaves no partial frame
    paths.push_back(path);
  }
  return paths;
}

}  // namespace spheremorph
