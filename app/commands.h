// The subcommands of the spheremorph tool. Each parses nothing itself (main.cpp does), calls the
// library, prints, and returns an exit code from exit_codes.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "log.h"
#include "spheremorph/features/features.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/render/render.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph::cli {

/// The writable format named by an output path's extension, or Unknown after logging why not.
inline Format writable_format(const std::string& path, const Log& log) {
  const Format f = format_from_extension(path);
  if (f == Format::Unknown || f == Format::Gltf) {
    log.error(path +
              ": cannot tell the output format from the extension (use .obj, .off, .ply, "
              ".stl or .glb)");
    return Format::Unknown;
  }
  return f;
}

/// Reads the input of repair or convert into `soup`; on failure logs the error and returns false
/// (the caller exits with kUnreadable).
bool read_input(const std::string& path, const ReadOptions& read, const Log& log,
                PolygonSoup& soup);

/// Writes the prepared mesh to `path`; returns kOk, or the exit code of the failure after logging
/// it: kWriteFailed, also when the format cannot hold the mesh (e.g. NaN into STL).
int write_result(const std::string& path, const PrepareResult& prepared, Format format,
                 const Log& log);

struct CheckArgs {
  std::vector<std::string> files;
  bool json = false;
};
int run_check(const CheckArgs& args, const ReadOptions& read, const Log& log);

struct RepairArgs {
  std::string input, output, report;
  RepairOptions options;
};
int run_repair(const RepairArgs& args, const ReadOptions& read, const Log& log);

struct ConvertArgs {
  std::string input, output;
  bool require_usable = false;
  double scale = 1;  ///< --scale: every coordinate is multiplied by it (finite, > 0)
};
int run_convert(const ConvertArgs& args, const ReadOptions& read, const Log& log);

struct MapArgs {
  std::string input, output, report;
  /// Names as parse_sphere_init / parse_sphere_objective take them; the library's defaults.
  std::string init = sphere_init_name(SphereMapOptions{}.init);
  std::string objective = sphere_objective_name(SphereMapOptions{}.objective);
  int max_iterations = OptimiseOptions{}.max_iterations;  ///< sweeps (0: the initial map only)
};
int run_map(const MapArgs& args, const ReadOptions& read, const Log& log);

struct FeaturesArgs {
  std::string input, output, json;
  FeatureOptions options;
};
int run_features(const FeaturesArgs& args, const ReadOptions& read, const Log& log);

struct MorphArgs {
  std::string input_a, input_b, output, report;
  std::string features = feature_mode_name(MorphOptions{}.features);
  std::string landmarks;  ///< the --landmarks file, "" when none
  bool aligned = false;   ///< export B moved onto A by the feature stage's similarity
  /// auto: at most this many refining remaps (FeatureMapOptions::refine_rounds); 0: not given
  int refine_rounds = 0;
  std::string interpolation = interpolation_name(InterpolationMode::Arap);
  int keyframes = 8;   ///< arap: the .glb's shapes from A to B (K − 1 in-betweens and B)
  bool plain = false;  ///< no custom attributes (_SPHERE, _REGION_A/B) in the .glb
  int frames = 0;      ///< in-between OBJ files (0: none; else >= 2, with frames_dir)
  std::string frames_dir;
  /// The merged mesh's face budget (OverlayOptions::max_faces; 0: none). For morph this is what
  /// --max-faces means, wherever it is written: main.cpp moves a global --max-faces here.
  std::int64_t max_faces = 50'000'000;
  std::string init = sphere_init_name(SphereMapOptions{}.init);
  std::string objective = sphere_objective_name(SphereMapOptions{}.objective);
  int max_iterations = OptimiseOptions{}.max_iterations;
};
int run_morph(const MorphArgs& args, const ReadOptions& read, const Log& log);

struct RenderArgs {
  std::string input, output;
  std::string colours_from;  ///< --colours-from: colour IN's vertices by this mesh's positions
  bool regions = false;      ///< colour by the feature regions (a mesh's own, a morph's of A)
  bool sphere = false;       ///< a morph: its merged mesh on the sphere (the overlay)
  double t = 0.5;            ///< the still picture's t (a morph)
  std::string size = "512x512";
  std::string view = view_name(RenderOptions{}.view);
  bool wire = false, flat = false;
  int frames = 48;  ///< an animation's frames
  double fps = 24;
  bool one_way = false;  ///< the animation plays 0 -> 1 only (default 0 -> 1 -> 0)
  int sheet = 0;         ///< K > 0: K panels side by side at t = 0 ... 1
};
int run_render(const RenderArgs& args, const ReadOptions& read, const Log& log);

struct ViewArgs {
  std::string file;        ///< the morph .glb
  int port = 8123;         ///< 0: any free port
  std::string viewer_dir;  ///< "" : $SPHEREMORPH_VIEWER_DIR, else the source tree's viewer/
};
int run_view(const ViewArgs& args, const Log& log);

}  // namespace spheremorph::cli
