// frames_obj.cpp: the in-between shapes of a morph as numbered OBJ files.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"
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

std::uint64_t frames_obj_bytes(std::int64_t vertices, std::int64_t faces, int count) {
  const std::uint64_t one = obj_bytes_bound(vertices, faces);
  const auto n = static_cast<std::uint64_t>(std::max(count, 0));
  return n != 0 && one > UINT64_MAX / n ? UINT64_MAX : one * n;
}

void check_frame_count(int count, const FramesBudget& budget) {
  if (count < 2) {
    throw Error(ErrorCode::InvalidArgument,
                "frames: " + std::to_string(count) +
                    " frames asked for; at least 2 are needed (t = 0 and t = 1)");
  }
  if (count > budget.max_count) {
    throw Error(ErrorCode::TooLarge, "frames: " + std::to_string(count) +
                                         " frames asked for, over the cap of " +
                                         std::to_string(budget.max_count));
  }
}

void check_frames_size(std::int64_t vertices, std::int64_t faces, int count,
                       const FramesBudget& budget) {
  check_frame_count(count, budget);
  const std::uint64_t total = frames_obj_bytes(vertices, faces, count);
  if (total > budget.max_bytes) {
    throw Error(ErrorCode::TooLarge,
                "frames: " + std::to_string(count) + " frames of up to " +
                    std::to_string(obj_bytes_bound(vertices, faces)) + " bytes each (" +
                    std::to_string(vertices) + " vertices, " + std::to_string(faces) +
                    " faces) would take up to " + std::to_string(total) +
                    " bytes, over the budget of " + std::to_string(budget.max_bytes) +
                    " bytes; ask for fewer frames");
  }
}

std::vector<std::string> stage_frames_obj(StagedOutputs& out, const std::string& dir,
                                          const std::string& stem, const MergedMesh& merged,
                                          const Interpolator& interpolator, int count,
                                          const FramesBudget& budget) {
  check_frame_count(count, budget);
  if (stem.empty() || stem.find('/') != std::string::npos) {
    throw Error(ErrorCode::InvalidArgument,
                "frames: the file stem '" + stem + "' must be a non-empty name without '/'");
  }
  check_frames_size(merged.vertex_count(), merged.face_count(), count, budget);
  out.create_folder(dir);
  const std::vector<double> times = frame_times(count);
  const int width = digit_count(count - 1);
  std::vector<std::string> paths;
  paths.reserve(times.size());
  Mesh frame;
  frame.F = merged.F;
  for (int i = 0; i < count; ++i) {
    frame.V = interpolator.positions(times[static_cast<std::size_t>(i)]);
    const std::string path = (std::filesystem::path(dir) / frame_name(stem, i, width)).string();
    stage_mesh(out, path, frame, Format::Obj);
    paths.push_back(path);
  }
  return paths;
}

std::vector<std::string> write_frames_obj(const std::string& dir, const std::string& stem,
                                          const MergedMesh& merged,
                                          const Interpolator& interpolator, int count,
                                          const FramesBudget& budget) {
  StagedOutputs out;
  std::vector<std::string> paths =
      stage_frames_obj(out, dir, stem, merged, interpolator, count, budget);
  out.commit();
  return paths;
}

}  // namespace spheremorph
