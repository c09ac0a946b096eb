// spheremorph render IN -o OUT.png|OUT.gif|OUT.mp4 [--t T] [--size WxH] [--view V] [--wire]
//                    [--flat] [--frames N] [--fps F] [--one-way] [--sheet K] [--colours-from MESH]
//
// Reads IN (a morph .glb, or any mesh or sphere map), draws it off-screen (render/render.h) and
// writes one picture (.png), K pictures side by side (.png with --sheet K), or an animation (.gif
// in-process, .mp4 through ffmpeg). OUT's path and the pictures' memory (at most 4 GiB) are
// checked before any work; everything is drawn before anything is written, and each file is
// written atomically, so a failure leaves no file.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "numbers.h"
#include "progress.h"
#include "report_file.h"
#include "spheremorph/features/features.h"
#include "spheremorph/io/io.h"
#include "spheremorph/render/image_files.h"
#include "spheremorph/render/render_input.h"
#include "timeout.h"

namespace spheremorph::cli {
namespace {

enum class Output { Png, Gif, Mp4, Unknown };

/// The most bytes of RGB pictures a run holds before it encodes them: 4 GiB.
constexpr std::uint64_t kPictureBudget = std::uint64_t{4} << 30;

Output output_of(const std::string& path) {
  const auto ends = [&](const char* ext) {
    const std::string e(ext);
    if (path.size() < e.size()) return false;
    std::string tail = path.substr(path.size() - e.size());
    for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return tail == e;
  };
  if (ends(".png")) return Output::Png;
  if (ends(".gif")) return Output::Gif;
  if (ends(".mp4")) return Output::Mp4;
  return Output::Unknown;
}

/// "WxH" with both in [1, 8192]; false when malformed.
bool parse_size(const std::string& s, int& w, int& h) {
  int consumed = 0;
  if (std::sscanf(s.c_str(), "%dx%d%n", &w, &h, &consumed) != 2) return false;
  return consumed == static_cast<int>(s.size()) && w >= 1 && h >= 1 && w <= 8192 && h <= 8192;
}

/// The times of an animation of n frames: 0 → 1, or 0 → 1 → 0 (a loop without a jump: the last
/// frame is the one before the first).
std::vector<double> animation_times(int n, bool one_way) {
  std::vector<double> times;
  for (int i = 0; i < n; ++i) {
    if (one_way) {
      times.push_back(n == 1 ? 0.0 : static_cast<double>(i) / (n - 1));
    } else {
      const double x = 2.0 * i / n;  // 0 ... < 2
      times.push_back(x <= 1 ? x : 2 - x);
    }
  }
  return times;
}

/// The usable mesh of `path` (after the lossless fixes) coloured by its feature regions, or the
/// exit code of the failure after logging it.
int read_regions(const RenderArgs& args, const ReadOptions& read, const Log& log,
                 RenderInput& input) {
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup);
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (!prepared.usable()) {
    log.error(args.input + ": not usable, so it has no feature regions (see 'spheremorph check')");
    return kNotUsable;
  }
  const Mesh mesh = to_mesh(prepared.soup);
  try {
    const Features f = detect_features(mesh, FeatureOptions{});
    input.scene = RenderScene{mesh.F, {mesh.V}, region_colours(f.region).cast<float>() / 255.0f};
  } catch (const Error& e) {
    log.error(args.input + ": " + e.what());
    return exit_code_for(e.code());
  }
  return kOk;
}

}  // namespace

int run_render(const RenderArgs& args, const ReadOptions& read, const Log& log) {
  const Output output = output_of(args.output);
  if (output == Output::Unknown) {
    log.error(args.output + ": render writes .png, .gif or .mp4");
    return kUsage;
  }
  if (const int code = check_outputs({args.output}, "", log); code != kOk) return code;
  RenderOptions options;
  if (!parse_size(args.size, options.width, options.height)) {
    log.error("--size " + args.size + ": expected WxH, each from 1 to 8192 (e.g. 512x512)");
    return kUsage;
  }
  options.view = *kViewNames.parse(args.view);  // CLI11 checked the name
  options.wire = args.wire;
  options.flat = args.flat;
  const bool animation = output != Output::Png;
  if (animation && args.sheet > 0) {
    log.error("--sheet makes one picture: write it to a .png");
    return kUsage;
  }
  // Every picture is held in memory until the file is encoded: bound them before any work.
  const std::uint64_t pictures = animation        ? static_cast<std::uint64_t>(args.frames)
                                 : args.sheet > 0 ? static_cast<std::uint64_t>(args.sheet)
                                                  : 1;
  const std::uint64_t pixel_bytes = pictures * static_cast<std::uint64_t>(options.width) *
                                    static_cast<std::uint64_t>(options.height) * 3;
  if (pixel_bytes > kPictureBudget) {
    log.error(std::to_string(pictures) + " pictures of " + args.size + " take " +
              std::to_string(pixel_bytes) + " bytes in memory before " + args.output +
              " is written, over the budget of " + std::to_string(kPictureBudget) +
              " bytes (4 GiB): ask for fewer frames or panels, or a smaller --size");
    return kUsage;
  }
  const std::string ffmpeg = output == Output::Mp4 ? find_ffmpeg() : std::string();
  if (output == Output::Mp4 && ffmpeg.empty()) {
    log.error(args.output +
              ": writing MP4 needs ffmpeg on PATH, and there is none (Debian: apt-get install "
              "ffmpeg); .gif and .png need nothing else");
    return kWriteFailed;
  }

  const Clock::time_point start = Clock::now();
  RenderInput input;
  const Format format = format_from_extension(args.input);
  const bool glb = format == Format::Glb || format == Format::Gltf;
  if (args.regions && !glb) {
    // A mesh's own regions: found here, as 'features' finds them.
    if (!args.colours_from.empty()) {
      log.error("--regions and --colours-from both colour the surface: give one");
      return kUsage;
    }
    if (const int code = read_regions(args, read, log, input); code != kOk) return code;
  } else {
    try {
      input = read_render_input(
          args.input, RenderInputOptions{args.colours_from, args.sphere, args.regions, read});
    } catch (const Error& e) {
      log.error(e.what());
      return e.code() == ErrorCode::InvalidArgument ? kUsage : kUnreadable;
    }
  }
  if ((animation || args.sheet > 0) && !input.morph) {
    log.error(args.input +
              ": not a morph .glb, so there is nothing to animate (render a still "
              ".png of it, or morph two meshes first)");
    return kUsage;
  }

  std::vector<double> times;
  if (animation) {
    times = animation_times(args.frames, args.one_way);
  } else if (args.sheet > 0) {
    for (int i = 0; i < args.sheet; ++i)
      times.push_back(args.sheet == 1 ? 0.0 : static_cast<double>(i) / (args.sheet - 1));
  } else {
    times = {input.morph ? args.t : 0.0};
  }

  ProgressPrinter progress(!log.quiet, "render");
  std::vector<Image> frames;
  std::string device;
  try {
    Renderer renderer(input.scene, options);
    device = renderer.device();
    for (std::size_t i = 0; i < times.size(); ++i) {
      frames.push_back(renderer.render(times[i]));
      progress("draw", static_cast<double>(i + 1) / static_cast<double>(times.size()),
               "frame " + std::to_string(i + 1) + " of " + std::to_string(times.size()));
    }
    commit_outputs();  // writing begins: a --timeout no longer ends the run
    switch (output) {
      case Output::Png:
        write_file_atomically(args.output,
                              encode_png(args.sheet > 0 ? side_by_side(frames) : frames.front()));
        break;
      case Output::Gif:
        write_file_atomically(args.output, encode_gif(frames, args.fps));
        break;
      case Output::Mp4:
        write_mp4(args.output, frames, args.fps, ffmpeg);
        break;
      case Output::Unknown:
        break;
    }
  } catch (const Error& e) {
    log.error(e.what());
    return exit_code_for(e.code());
  }

  const Image& first = frames.front();
  std::string what;
  if (args.sheet > 0) {
    what = std::to_string(args.sheet) + " panels of " + std::to_string(first.width) + "x" +
           std::to_string(first.height) + " at t = 0 to 1";
  } else if (animation) {
    what = std::to_string(frames.size()) + " frames of " + std::to_string(first.width) + "x" +
           std::to_string(first.height) + " at " + fixed(args.fps, 1) + " fps, t = 0 to 1" +
           (args.one_way ? "" : " and back");
  } else {
    what = std::to_string(first.width) + "x" + std::to_string(first.height) +
           (input.morph ? ", t = " + fixed(times.front(), 3) : std::string());
  }
  std::printf("wrote %s: %s, %lld faces, %s, %s s\n", args.output.c_str(), what.c_str(),
              static_cast<long long>(input.scene.F.rows()), device.c_str(),
              fixed(seconds_since(start), 2).c_str());
  return kOk;
}

}  // namespace spheremorph::cli
