// bench_render: what `spheremorph render` costs (issue 12's target: a 512x512 PNG of a
// 100k-face morph in at most 1 s with the software rasteriser).
//
// Each row is a morph GLB written by the library: A a shared mesh (subdivided to reach the face
// count), B the same mesh twisted about its vertical axis and stretched, so that every vertex
// moves. One run per row, in process, timed stage by stage as the command runs them: read the
// GLB, make the context and upload the shapes, draw and read back one frame, encode the PNG and
// write it. The baseline column is the read alone (the part that does not draw), and `total /
// read` its ratio. Then 48 frames (a GIF's worth) of the largest row, per frame.
//
// usage: bench_render [--meshes DIR]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/render/image_files.h"
#include "spheremorph/render/render_input.h"

using namespace spheremorph;
using bench::Clock;
using bench::seconds_since;

namespace {

/// A twisted and stretched copy of V: a turn about y growing to 90° from bottom to top, and y
/// stretched by 1.3.
Eigen::MatrixX3d twisted(const Eigen::MatrixX3d& V) {
  const double lo = V.col(1).minCoeff(), hi = V.col(1).maxCoeff();
  const Eigen::RowVector3d c = V.colwise().mean();
  Eigen::MatrixX3d out = V;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double a = 0.5 * M_PI * (V(i, 1) - lo) / std::max(hi - lo, 1e-300);
    const double x = V(i, 0) - c(0), z = V(i, 2) - c(2);
    out(i, 0) = c(0) + std::cos(a) * x - std::sin(a) * z;
    out(i, 2) = c(2) + std::sin(a) * x + std::cos(a) * z;
    out(i, 1) = c(1) + 1.3 * (V(i, 1) - c(1));
  }
  return out;
}

struct Row {
  std::string name;
  std::int64_t faces = 0;
  double read = 0, setup = 0, frame = 0, png = 0, total = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string meshes = std::string(SPHEREMORPH_SHARED_DIR) + "/meshes";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) {
      meshes = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_render [--meshes DIR]\n");
      return 4;
    }
  }
  bench::print_banner("bench_render", "a 512x512 PNG of a morph GLB, in process, one run each");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "bench_render";
  std::filesystem::create_directories(dir);

  struct Case {
    const char* file;
    int levels;
  };
  const std::vector<Case> cases = {{"spot.obj", 0},
                                   {"armadillo.obj", 0},
                                   {"horse.ply", 0},
                                   {"armadillo.obj", 1},
                                   {"horse.ply", 1}};
  std::vector<Row> rows;
  std::string largest;
  std::string device;
  for (const Case& c : cases) {
    Mesh a = prepare_usable_mesh(read_soup(meshes + "/" + c.file));
    if (c.levels > 0) a = subdivide_midpoint(a, c.levels);
    MergedMesh merged;
    merged.F = a.F;
    merged.PA = a.V;
    merged.PB = twisted(a.V);
    Row row;
    row.name = std::string(c.file) + (c.levels > 0 ? " x" + std::to_string(c.levels) : "");
    row.faces = a.F.rows();
    const std::string glb = (dir / ("morph_" + std::to_string(rows.size()) + ".glb")).string();
    write_morph_glb(glb, merged);
    largest = glb;

    const Clock::time_point t0 = Clock::now();
    const RenderInput input = read_render_input(glb);
    row.read = seconds_since(t0);
    const Clock::time_point t1 = Clock::now();
    Renderer renderer(input.scene, RenderOptions{});
    row.setup = seconds_since(t1);
    const Clock::time_point t2 = Clock::now();
    const Image image = renderer.render(0.5);
    row.frame = seconds_since(t2);
    const Clock::time_point t3 = Clock::now();
    write_file_atomically((dir / "frame.png").string(), encode_png(image));
    row.png = seconds_since(t3);
    row.total = seconds_since(t0);
    device = renderer.device();
    rows.push_back(row);
  }

  std::printf("device: %s\n\n", device.c_str());
  std::printf(
      "| morph | faces | read (baseline) s | context + upload s | draw + read back s | png s "
      "| total s | total / read |\n|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %lld | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n", r.name.c_str(),
                static_cast<long long>(r.faces), r.read, r.setup, r.frame, r.png, r.total,
                r.total / r.read);
  }

  // The target: the row nearest 100k faces.
  const Row* target = &rows.front();
  for (const Row& r : rows)
    if (std::abs(r.faces - 100000) < std::abs(target->faces - 100000)) target = &r;
  std::printf("\ntarget: a 512x512 PNG of a %lld-face morph (%s) in %.3f s: %s (<= 1 s)\n",
              static_cast<long long>(target->faces), target->name.c_str(), target->total,
              target->total <= 1.0 ? "PASS" : "FAIL");

  // An animation's worth of frames of the largest, on one renderer.
  const RenderInput input = read_render_input(largest);
  Renderer renderer(input.scene, RenderOptions{});
  const int frames = 48;
  const Clock::time_point t = Clock::now();
  std::vector<Image> images;
  for (int i = 0; i < frames; ++i) images.push_back(renderer.render(i / double(frames - 1)));
  const double draw = seconds_since(t);
  const Clock::time_point g = Clock::now();
  const std::string gif = encode_gif(images, 24);
  const double encode = seconds_since(g);
  std::printf(
      "%d frames of %s (%lld faces), 512x512: %.3f s a frame; GIF encoding %.3f s (%.1f MB)\n",
      frames, rows.back().name.c_str(), static_cast<long long>(input.scene.F.rows()), draw / frames,
      encode, static_cast<double>(gif.size()) / 1e6);
  std::filesystem::remove_all(dir);
  return 0;
}
