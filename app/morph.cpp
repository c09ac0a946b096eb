// spheremorph morph A B -o OUT.glb [--features off] [--frames N --frames-dir DIR] [--report R]
//                    [--max-faces N] [--init NAME] [--objective NAME] [--max-iterations N]
//
// Read both, the lossless fixes, morph_meshes (map A, map B, overlay, invariant checks), then
// the frames and the .glb. Every output path is checked before any work; the frames, the .glb
// and the report are staged beside their destinations and renamed into place together, so a
// failed run leaves no morph, no frame and no frames folder behind; the report (when asked
// for) is written in every case once both inputs were read, so a failed run leaves its reason
// on disk.
#include "spheremorph/morph/morph.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "landmarks.h"
#include "map_options.h"
#include "numbers.h"
#include "progress.h"
#include "report_file.h"
#include "spheremorph/core/scale_frame.h"
#include "spheremorph/io/float32_range.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"
#include "spheremorph/morph/frame_figures.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/interpolate_arap.h"
#include "spheremorph/morph/morph_export.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/report/morph_json.h"
#include "spheremorph/report/sphere_map_json.h"
#include "stages.h"
#include "timeout.h"

namespace spheremorph::cli {
namespace {

using json = Json;

/// The times the command measured itself; negative = not reached.
struct Seconds {
  double read = -1, validate = -1, export_ = -1, total = -1;
};

/// What the report says about one input.
struct InputPart {
  std::string path;
  std::int64_t vertices = -1, faces = -1;  ///< after the lossless fixes; -1 unknown
  std::vector<FixNote> fixes;
};

/// Everything a report holds, filled as far as the run got.
struct Report {
  const MorphArgs* args = nullptr;
  InputPart a, b;
  Seconds sec;
  json library_part = nullptr;            ///< morph_json of a successful morph
  json map_a = nullptr, map_b = nullptr;  ///< a failed map's sphere_map_failure_json
  std::int64_t max_faces = 0;
  bool written = false;               ///< the .glb was written
  std::vector<std::string> frames;    ///< frame files written
  json interpolation = nullptr;       ///< the interpolation's figures (interpolation_json)
  std::string failure, failure_code;  ///< "" on success
  Stage failed_stage = Stage::None;
  int scale_exponent = 0;  ///< the common power-of-two frame the morph ran in (scale_frame.h)
};

/// The report: inputs and outputs, then the library's part (maps, overlay, merged mesh,
/// invariants) with the command's own times merged into `seconds`, then the failure and fixes.
json report_json(const Report& r) {
  const MorphArgs& args = *r.args;
  const json& lib = r.library_part;
  auto lib_key = [&](const char* k) { return lib.is_null() ? json(nullptr) : lib.at(k); };
  auto lib_second = [&](const char* k) {
    return lib.is_null() ? json(nullptr) : lib.at("seconds").at(k);
  };
  json j;
  j["file_a"] = r.a.path;
  j["file_b"] = r.b.path;
  j["output"] = r.written ? json(args.output) : json(nullptr);
  j["frames"] = args.frames > 0
                    ? json{{"count", args.frames}, {"dir", args.frames_dir}, {"files", r.frames}}
                    : json(nullptr);
  j["features"] = args.features;
  j["interpolation"] = r.interpolation;
  j["max_faces"] = r.max_faces > 0 ? json(r.max_faces) : json(nullptr);
  // Lengths in the report are relative (to a diagonal or a square root of an area) but for
  // those of the feature stage, which are in units of 2^scale_exponent input units.
  j["scale_exponent"] = r.scale_exponent;
  j["vertices_a"] = json_count(r.a.vertices);
  j["faces_a"] = json_count(r.a.faces);
  j["vertices_b"] = json_count(r.b.vertices);
  j["faces_b"] = json_count(r.b.faces);
  j["seconds"] =
      json{{"read", number_or_null(r.sec.read)},  {"validate", number_or_null(r.sec.validate)},
           {"map_a", lib_second("map_a")},        {"map_b", lib_second("map_b")},
           {"features", lib_second("features")},  {"overlay", lib_second("overlay")},
           {"check", lib_second("check")},        {"export", number_or_null(r.sec.export_)},
           {"total", number_or_null(r.sec.total)}};
  j["map_a"] = lib.is_null() ? r.map_a : lib.at("map_a");
  j["map_b"] = lib.is_null() ? r.map_b : lib.at("map_b");
  j["feature_stage"] = lib_key("feature_stage");
  j["landmarks"] = args.landmarks.empty() ? json(nullptr) : json(args.landmarks);
  j["overlay"] = lib_key("overlay");
  j["merged"] = lib_key("merged");
  j["invariants"] = lib_key("invariants");
  j["failure"] = r.failure.empty() ? json(nullptr) : json(r.failure);
  j["failure_code"] = r.failure_code.empty() ? json(nullptr) : json(r.failure_code);
  j["failed_stage"] =
      r.failed_stage != Stage::None ? json(stage_name(r.failed_stage)) : json(nullptr);
  j["fixes_a"] = fixes_json(r.a.fixes);
  j["fixes_b"] = fixes_json(r.b.fixes);
  j["memory"] = stage_memory_json(
      {"read", "validate", "map A", "map B", "features", "overlay", "check", "export"});
  return j;
}

/// Records a failure in the report and writes it (whatever the outcome of that, the failure's
/// own exit code stands).
int fail(Report& r, Stage stage, const Error& e, int code, const Log& log,
         Clock::time_point start) {
  r.failure = e.message();
  r.failure_code = error_code_name(e.code());
  r.failed_stage = stage;
  r.sec.total = seconds_since(start);
  write_report(r.args->report, report_json(r), log);
  return code;
}

/// The exit code of an error thrown by morph_meshes in `stage` (exit_codes.h).
int morph_exit_code(Stage stage, ErrorCode code) {
  if (code == ErrorCode::Internal) return kInternal;
  if (code == ErrorCode::Io) return kWriteFailed;
  if (code == ErrorCode::TooLarge || code == ErrorCode::OverlayFailed) return kOverlayFailed;
  if (stage == Stage::MapA || stage == Stage::MapB) return kMapFailed;
  // The remap of B keeps every face positive; a result that fails its certificate is a map
  // failure like any other.
  if (stage == Stage::Features &&
      (code == ErrorCode::NotCertified || code == ErrorCode::MapFailed)) {
    return kMapFailed;
  }
  // Anything else from the overlay or the check (a size mismatch, a walk that contradicts
  // itself) is a broken invariant of ours, not a property of the inputs.
  return kInternal;
}

/// "A " + path, then the reader's notes, fixes and problems of one input, when there are any.
void print_input(const char* label, const std::string& path, const PolygonSoup& soup,
                 const PrepareResult& p, const Log& log) {
  const bool anything = !soup.warnings.empty() || !p.fixes.empty() || !p.after.warnings.empty() ||
                        !p.usable() || log.verbose;
  if (anything && !log.quiet) log.info(std::string(label) + " " + path + ":");
  print_details(soup.warnings, p, Subject::Result, log.quiet, log.verbose);
}

std::string map_line(const char* label, const SphereMap& m) {
  const SphereCertificate& c = m.certificate;
  return std::string("  map ") + label + ": " + std::to_string(m.stats.vertices) +
         " vertices, init " + init_served(m.stats) + ", " + std::to_string(m.stats.iterations) +
         " iterations, " + (c.certified ? "certified" : "NOT certified") + ", area sum " +
         fixed(c.area_sum_over_4pi, 12) + " x 4pi, min face area ratio " +
         general(c.min_face_area_ratio) + "; " + m.stats.init_detail;
}

void print_details_of(const MorphResult& m, const Log& log) {
  const OverlayStats& s = m.overlay.stats;
  const MergedInvariants& v = m.invariants;
  note_init_failures("A: ", m.map_a.stats, log);
  note_init_failures("B: ", m.map_b.stats, log);
  log.detail(map_line("A", m.map_a));
  log.detail(map_line("B", m.map_b));
  log.detail("  overlay: " + std::to_string(s.actual.crossings) + " crossings (predicted " +
             std::to_string(s.predicted.crossings) + "), " + std::to_string(s.actual.vertices) +
             " vertices (predicted " + std::to_string(s.predicted.vertices) + "), " +
             std::to_string(s.actual.faces) + " faces (predicted " +
             std::to_string(s.predicted.faces) + "); " + std::to_string(s.coincident_vertices) +
             " coincident vertices, " + std::to_string(s.b_on_a_edges) + " B on A edges, " +
             std::to_string(s.a_on_b_edges) + " A on B edges, " +
             std::to_string(s.overlapping_pieces) + " overlapping pieces, " +
             std::to_string(s.cells) + " cells of at most " + std::to_string(s.max_cell_corners) +
             " corners");
  log.detail("  invariants: euler " + std::to_string(v.euler) + ", barycentric min " +
             general(v.bary_min_a) + " (A) " + general(v.bary_min_b) + " (B), sum error " +
             general(v.bary_sum_error) + ", surface distance " + general(v.surface_distance_a) +
             " (A) " + general(v.surface_distance_b) + " (B), sphere area sum " +
             fixed(v.sphere_area_sum_over_4pi, 12) + " x 4pi, " +
             std::to_string(v.negative_sphere_faces) + " negative sphere faces");
  log.detail("  seconds: map A " + fixed(m.seconds.map_a, 3) + ", map B " +
             fixed(m.seconds.map_b, 3) + ", overlay " + fixed(m.seconds.overlay, 3) + " (walk A " +
             fixed(s.seconds_walk_a, 3) + ", walk B " + fixed(s.seconds_walk_b, 3) + ", cells " +
             fixed(s.seconds_cells, 3) + ", attributes " + fixed(s.seconds_attributes, 3) +
             "), check " + fixed(m.seconds.check, 3));
}

/// A warning for each landmark that the remap could not bring within 2 degrees of its partner
/// (a set whose order around the sphere cannot be kept without folding), with the angle left.
void warn_unmet_landmarks(const std::string& path, const std::vector<LandmarkLine>& lines,
                          const FeatureMapResult& f, const Log& log) {
  // The landmarks are the last pairs of the feature stage, in the file's order.
  const std::size_t first = f.pairs.size() - std::min(f.pairs.size(), lines.size());
  for (std::size_t k = 0; k < lines.size() && first + k < f.remap.angle_final.size(); ++k) {
    const double deg = f.remap.angle_final[first + k] * 180 / 3.141592653589793;
    if (deg > 2) {
      log.info("warning: " + path + ":" + std::to_string(lines[k].line) + ": landmark " +
               std::to_string(lines[k].a) + " " + std::to_string(lines[k].b) + " is still " +
               fixed(deg, 1) +
               " degrees from its partner on the sphere (no fold-free map meets "
               "every landmark; see the report's feature_stage.pairs)");
    }
  }
}

/// Refusals that need no reading: the output's extension, the frames, the feature mode.
bool usage_ok(const MorphArgs& args, const Log& log) {
  if (format_from_extension(args.output) != Format::Glb) {
    log.error(args.output + ": morph writes a .glb (glTF 2.0 binary with a morph target)");
    return false;
  }
  if (!parse_feature_mode(args.features)) {
    log.error("unknown --features " + args.features + " (use " + kFeatureModeNames.list() + ")");
    return false;
  }
  if (args.refine_rounds != 0 && *parse_feature_mode(args.features) != FeatureMode::Auto) {
    log.error("--refine-rounds needs --features auto (only auto refines)");
    return false;
  }
  if (args.aligned && *parse_feature_mode(args.features) == FeatureMode::Off) {
    log.error("--aligned needs --features paper or auto (the alignment comes from the features)");
    return false;
  }
  if (args.frames != 0 || !args.frames_dir.empty()) {
    if (args.frames_dir.empty()) {
      log.error("--frames N needs --frames-dir DIR (where the N OBJ files go)");
      return false;
    }
    if (args.frames < 2) {
      log.error("--frames N needs N >= 2 (t = 0 and t = 1 are both written)");
      return false;
    }
    if (args.frames > FramesBudget{}.max_count) {
      log.error("--frames " + std::to_string(args.frames) + ": at most " +
                std::to_string(FramesBudget{}.max_count) + " frames are written");
      return false;
    }
  }
  if (args.max_faces < 0) {
    log.error("--max-faces must be >= 0 (0: no budget)");
    return false;
  }
  if (!kInterpolationNames.parse(args.interpolation)) {
    log.error("unknown --interpolation " + args.interpolation + " (use " +
              kInterpolationNames.list() + ")");
    return false;
  }
  if (args.keyframes < 2) {
    log.error("--keyframes K needs K >= 2 (at least one in-between shape and B)");
    return false;
  }
  return true;
}

/// The interpolation's part of the report: its name, the .glb's shapes, its seconds, and the
/// middle frame's figures (frame_figures.h) beside linear's.
json interpolation_json(const MorphArgs& args, const Interpolator& interpolator,
                        const MergedMesh& m, double seconds_setup, double seconds_frame) {
  const auto figures = [&](const Eigen::MatrixX3d& P) {
    const FrameFigures f = frame_figures(m.F, m.PA, m.PB, P, 0.5);
    return json{{"edge_deviation", f.edge_deviation},
                {"edge_deviation_geometric", f.edge_deviation_geometric},
                {"volume_ratio", f.volume_ratio}};
  };
  const auto* arap = dynamic_cast<const ArapInterpolator*>(&interpolator);
  return json{
      {"mode", interpolator.name()},
      {"keyframes", arap != nullptr ? json(args.keyframes) : json(1)},
      {"solved_on", arap == nullptr         ? json(nullptr)
                    : arap->stats().carried ? json("inputs")
                                            : json("merged")},
      {"solved_vertices", arap != nullptr ? json(arap->stats().solved_vertices) : json(nullptr)},
      {"seconds_setup", seconds_setup},
      {"seconds_factor", arap != nullptr ? arap->stats().seconds_factor : 0.0},
      {"seconds_frame", seconds_frame},
      {"middle", figures(interpolator.positions(0.5))},
      {"middle_linear", figures(LinearInterpolator(m).positions(0.5))}};
}

/// The .glb's options: the viewer's custom attributes (the sphere, and the feature regions when
/// the feature stage found them) unless --plain.
MorphGlbOptions glb_options(const MorphArgs& args, const MorphResult& morph, const Mesh& A,
                            const Mesh& B) {
  MorphGlbOptions o;
  if (args.plain) return o;
  o.sphere = true;
  const MergedMesh& m = morph.overlay.merged;
  const FeatureMapResult& f = morph.features;
  if (f.a.region.size() == A.V.rows() && f.b.region.size() == B.V.rows()) {
    o.region_a = merged_vertex_regions(m.face_a, m.bary_a, A.F, f.a.region);
    o.region_b = merged_vertex_regions(m.face_b, m.bary_b, B.F, f.b.region);
  }
  return o;
}

}  // namespace

int run_morph(const MorphArgs& args, const ReadOptions& read, const Log& log) {
  const Clock::time_point t_start = Clock::now();
  // Everything that can be refused without reading is refused first, before any work.
  if (!usage_ok(args, log)) return kUsage;
  MorphOptions options;
  options.features = *parse_feature_mode(args.features);
  if (args.refine_rounds != 0) options.feature_map.refine_rounds = args.refine_rounds;
  if (!parse_map_options(args.init, args.objective, args.max_iterations, log, options.map)) {
    return kUsage;
  }
  options.overlay.max_faces = args.max_faces;
  std::vector<LandmarkLine> landmark_lines;
  if (!args.landmarks.empty() && !read_landmarks(args.landmarks, log, landmark_lines)) {
    return kUsage;
  }
  if (const int code =
          check_outputs({args.output, args.report}, args.frames > 0 ? args.frames_dir : "", log);
      code != kOk) {
    return code;
  }
  auto printer = std::make_shared<ProgressPrinter>(!log.quiet, "morph");
  options.progress = [printer](const std::string& stage, double fraction, const std::string& note) {
    (*printer)(stage, fraction, note);
  };

  Report report;
  report.args = &args;
  report.a.path = args.input_a;
  report.b.path = args.input_b;
  report.max_faces = args.max_faces;

  Clock::time_point t0 = Clock::now();
  enter_stage("read");
  PolygonSoup soup_a, soup_b;
  if (!read_input(args.input_a, read, log, soup_a)) return kUnreadable;
  if (!read_input(args.input_b, read, log, soup_b)) return kUnreadable;
  report.sec.read = seconds_since(t0);

  t0 = Clock::now();
  enter_stage("validate");
  const PrepareResult prepared_a = prepare(soup_a);
  const PrepareResult prepared_b = prepare(soup_b);
  report.sec.validate = seconds_since(t0);
  report.a.fixes = prepared_a.fixes;
  report.b.fixes = prepared_b.fixes;
  report.a.vertices = prepared_a.after.vertices;
  report.a.faces = prepared_a.after.faces;
  report.b.vertices = prepared_b.after.vertices;
  report.b.faces = prepared_b.after.faces;
  print_input("A", args.input_a, soup_a, prepared_a, log);
  print_input("B", args.input_b, soup_b, prepared_b, log);
  for (const auto* p : {&prepared_a, &prepared_b}) {
    if (p->usable()) continue;
    const std::string& path = p == &prepared_a ? args.input_a : args.input_b;
    const Diagnostic& first = p->after.problems.front();
    log.error(path + ": not usable, so it cannot be morphed (see 'spheremorph check'; " +
              "'spheremorph repair' may fix it); " + args.output + " not written");
    return fail(report, Stage::Validate, Error(first.code, path + ": " + first.message), kNotUsable,
                log, t_start);
  }
  Mesh A = to_mesh(prepared_a.soup);
  Mesh B = to_mesh(prepared_b.soup);
  // The .glb holds float32 positions: inputs it cannot hold are refused now, before any work.
  try {
    const std::string what_to_do =
        "scale both inputs by the same factor first ('spheremorph convert IN OUT --scale S'), "
        "and the morph by its inverse in the 3D tool";
    check_float32_range(A.V, args.input_a + " (A), for the float32 positions of " + args.output,
                        what_to_do, kFloat32MorphLargest);
    check_float32_range(B.V, args.input_b + " (B), for the float32 positions of " + args.output,
                        what_to_do, kFloat32MorphLargest);
  } catch (const Error& e) {
    log.error(e.what() + std::string(" (checked before any work; nothing was written)"));
    return fail(report, Stage::Export, e, kWriteFailed, log, t_start);
  }
  // Everything from here runs in the inputs' common power-of-two frame (core/scale_frame.h), so
  // that meshes of size 1e-150 or 1e150 morph as those of size 1 do: exact, and the identity for
  // meshes of ordinary size. The positions written are scaled back.
  const ScaleFrame frame = common_frame(scale_frame_of(A.V), scale_frame_of(B.V));
  scale_into(A.V, frame);
  scale_into(B.V, frame);
  report.scale_exponent = frame.exponent;
  if (args.frames > 0) {
    // The merged mesh has at least the vertices and faces of each input: frames over the budget
    // at those counts are over it whatever the overlay gives, so they are refused before it.
    try {
      check_frames_size(std::max(A.V.rows(), B.V.rows()), std::max(A.F.rows(), B.F.rows()),
                        args.frames);
    } catch (const Error& e) {
      log.error(e.what() + std::string("; ") + args.output + " not written");
      return fail(report, Stage::Export, e, kUsage, log, t_start);
    }
  }
  if (!landmark_pairs(args.landmarks, landmark_lines, prepared_a.soup, prepared_b.soup,
                      soup_a.vertex_count(), soup_b.vertex_count(), log,
                      options.feature_map.landmarks)) {
    return kUsage;
  }

  MorphResult morph;
  try {
    morph = morph_meshes(A, B, options);
  } catch (const Error& e) {
    const Stage failed = e.stage();
    if (failed == Stage::MapA) {
      report.map_a = sphere_map_failure_json(A.V.rows(), A.F.rows(), options.map, e);
    }
    if (failed == Stage::MapB) {
      report.map_b = sphere_map_failure_json(B.V.rows(), B.F.rows(), options.map, e);
    }
    const std::string which = failed == Stage::MapA   ? args.input_a + ": "
                              : failed == Stage::MapB ? args.input_b + ": "
                                                      : std::string();
    log.error(which + e.what() + "; " + args.output + " not written");
    return fail(report, failed, e, morph_exit_code(failed, e.code()), log, t_start);
  }
  report.library_part = morph_json(morph, options);
  // --aligned: the t = 1 frame is B moved onto A by the similarity of the feature stage.
  if (args.aligned)
    morph.overlay.merged.PB = morph.features.refined_b_to_a.apply(morph.overlay.merged.PB);

  // Everything is made and staged beside its destination first, then renamed into place
  // together: a failed export leaves no frame, no .glb and no frames folder behind.
  t0 = Clock::now();
  StagedOutputs out;
  enter_stage("export");
  try {
    const MergedMesh& merged = morph.overlay.merged;
    const InterpolationMode mode = *kInterpolationNames.parse(args.interpolation);
    const Clock::time_point t_setup = Clock::now();
    std::unique_ptr<Interpolator> interpolator = make_interpolator(mode, merged);
    const double seconds_setup = seconds_since(t_setup);
    // What is written is in the inputs' units.
    std::optional<RescaledInterpolator> written(std::in_place, *interpolator, frame);
    // For a frame other than the identity, a copy of what the writers read (the faces and the
    // positions), scaled back.
    MergedMesh merged_back;
    if (!frame.identity()) {
      merged_back.F = merged.F;
      merged_back.PA = merged.PA;
      merged_back.PB = merged.PB;
      merged_back.S = merged.S;
      scale_back(merged_back.PA, frame);
      scale_back(merged_back.PB, frame);
    }
    const MergedMesh& merged_written = frame.identity() ? merged : merged_back;
    MorphGlbOptions glb = glb_options(args, morph, A, B);
    // arap: the .glb carries the in-between shapes at t = k / K (a glTF target is a linear blend).
    const Clock::time_point t_frames = Clock::now();
    if (mode == InterpolationMode::Arap) {
      for (int k = 1; k < args.keyframes; ++k) {
        const double t = static_cast<double>(k) / args.keyframes;
        glb.inbetween_times.push_back(t);
        glb.inbetweens.push_back(written->positions(t));
      }
    }
    const double seconds_frame =
        glb.inbetweens.empty() ? 0.0 : seconds_since(t_frames) / glb.inbetweens.size();
    report.interpolation =
        interpolation_json(args, *interpolator, merged, seconds_setup, seconds_frame);
    if (args.frames == 0) {
      // The interpolator has served: its factorisations and per-vertex frames (gigabytes at
      // 1M + 1M) go before the .glb is built.
      written.reset();
      interpolator.reset();
    }
    const GlbBytes glb_bytes = encode_morph_glb(merged_written, glb);
    commit_outputs();  // writing begins: a --timeout no longer ends the run
    if (args.frames > 0) {
      report.frames =
          stage_frames_obj(out, args.frames_dir, std::filesystem::path(args.output).stem().string(),
                           merged_written, *written, args.frames);
    }
    out.stage(args.output, glb_bytes.pieces());
    report.written = true;
    report.sec.export_ = seconds_since(t0);
    report.sec.total = seconds_since(t_start);
    if (!args.report.empty()) out.stage(args.report, report_text(report_json(report)));
    out.commit();
  } catch (const Error& e) {
    out.discard();
    report.written = false;
    report.frames.clear();
    report.sec.export_ = -1;
    log.error(e.what() + std::string("; ") + args.output + " not written");
    const int code = e.code() == ErrorCode::Io         ? kWriteFailed
                     : e.code() == ErrorCode::TooLarge ? kUsage
                                                       : kInternal;
    return fail(report, Stage::Export, e, code, log, t_start);
  }

  print_details_of(morph, log);
  warn_unmet_landmarks(args.landmarks, landmark_lines, morph.features, log);
  const OverlayStats& s = morph.overlay.stats;
  if (!report.frames.empty()) {
    log.info("wrote " + std::to_string(report.frames.size()) + " frames: " + report.frames.front() +
             " .. " + report.frames.back());
  }
  log.info("wrote " + args.output + ": merged " +
           std::to_string(morph.overlay.merged.vertex_count()) + " vertices, " +
           std::to_string(morph.overlay.merged.face_count()) + " faces, " +
           std::to_string(s.actual.crossings) + " crossings (predicted " +
           std::to_string(s.predicted.crossings) + "), " + fixed(report.sec.total, 3) +
           " s; invariants ok");
  return kOk;
}

}  // namespace spheremorph::cli
