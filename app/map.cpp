// spheremorph map IN -o OUT [--init NAME] [--objective NAME] [--max-iterations N] [--report R]
//
// Read, the lossless fixes, map_to_sphere, write OUT = the prepared faces with the unit vectors
// as positions. Both paths are checked before any work. OUT is written only for a certified map,
// together with the report (both or neither); a failed run writes the report alone (when asked
// for, once the input was read), so it leaves its reason on disk.
#include <memory>
#include <string>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "map_options.h"
#include "numbers.h"
#include "progress.h"
#include "report_file.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"
#include "spheremorph/report/sphere_map_json.h"
#include "spheremorph/sphere/sphere_map.h"
#include "timeout.h"

namespace spheremorph::cli {
namespace {

/// The times the command measured itself; negative = not reached.
struct Seconds {
  double read = -1, prepare = -1, write = -1, total = -1;
};

/// The whole report: file and output, the map part (with the command's own times merged into
/// `seconds`), then the lossless fixes.
Json report_object(const std::string& input, const std::string* output, const Json& map_part,
                   const Seconds& sec, const std::vector<FixNote>& fixes) {
  Json r;
  r["file"] = input;
  r["output"] = output ? Json(*output) : Json(nullptr);
  for (const auto& [key, value] : map_part.items()) {
    if (key != "seconds") {
      r[key] = value;
      continue;
    }
    r["seconds"] =
        Json{{"read", number_or_null(sec.read)},   {"prepare", number_or_null(sec.prepare)},
             {"normalise", value["normalise"]},    {"init", value["init"]},
             {"optimise", value["optimise"]},      {"certify", value["certify"]},
             {"write", number_or_null(sec.write)}, {"total", number_or_null(sec.total)}};
  }
  r["fixes"] = fixes_json(fixes);
  return r;
}

}  // namespace

int run_map(const MapArgs& args, const ReadOptions& read, const Log& log) {
  const Clock::time_point t_start = Clock::now();
  // Everything that can be refused without reading is refused first, before any work.
  const Format out_format = format_from_extension(args.output);
  if (out_format != Format::Obj && out_format != Format::Ply) {
    log.error(args.output + ": map writes .obj or .ply (the extension names the format)");
    return kUsage;
  }
  SphereMapOptions options;
  if (!parse_map_options(args.init, args.objective, args.max_iterations, log, options)) {
    return kUsage;
  }
  if (const int code = check_outputs({args.output, args.report}, "", log); code != kOk) return code;
  auto progress = std::make_shared<ProgressPrinter>(!log.quiet, "map");
  options.progress = [progress](const std::string& stage, double fraction,
                                const std::string& note) { (*progress)(stage, fraction, note); };

  Seconds sec;
  Clock::time_point t0 = Clock::now();
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  sec.read = seconds_since(t0);

  t0 = Clock::now();
  const PrepareResult prepared = prepare(soup);
  sec.prepare = seconds_since(t0);
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (!prepared.usable()) {
    const Diagnostic& first = prepared.after.problems.front();
    const Error e(first.code, first.message);
    sec.total = seconds_since(t_start);
    write_report(args.report,
                 report_object(args.input, nullptr,
                               sphere_map_failure_json(prepared.after.vertices,
                                                       prepared.after.faces, options, e),
                               sec, prepared.fixes),
                 log);
    log.error(args.input + ": not usable, so it cannot be mapped (see 'spheremorph check'; " +
              "'spheremorph repair' may fix it); " + args.output + " not written");
    return kNotUsable;
  }
  const Mesh mesh = to_mesh(prepared.soup);

  SphereMap map;
  try {
    map = map_to_sphere(mesh, options);  // certified, or it throws
  } catch (const Error& e) {
    sec.total = seconds_since(t_start);
    write_report(args.report,
                 report_object(args.input, nullptr,
                               sphere_map_failure_json(mesh.V.rows(), mesh.F.rows(), options, e),
                               sec, prepared.fixes),
                 log);
    log.error(args.input + ": " + e.what() + "; " + args.output + " not written");
    const int code = exit_code_for(e.code());
    return code == kNotUsable || code == kUsage ? kMapFailed : code;
  }

  // OUT and the report are staged and renamed into place together: both or neither.
  t0 = Clock::now();
  try {
    commit_outputs();  // writing begins: a --timeout no longer ends the run
    StagedOutputs out;
    stage_mesh(out, args.output, Mesh{map.S, mesh.F}, out_format);
    sec.write = seconds_since(t0);
    sec.total = seconds_since(t_start);
    if (!args.report.empty()) {
      out.stage(args.report,
                report_text(report_object(args.input, &args.output, sphere_map_json(map, options),
                                          sec, prepared.fixes)));
    }
    out.commit();
  } catch (const Error& e) {
    log.error(e.what() + std::string("; ") + args.output + " not written");
    sec.write = -1;
    sec.total = seconds_since(t_start);
    write_report(
        args.report,
        report_object(args.input, nullptr, sphere_map_json(map, options), sec, prepared.fixes),
        log);
    return e.code() == ErrorCode::Internal ? kInternal : kWriteFailed;
  }

  const SphereMapStats& s = map.stats;
  const SphereCertificate& c = map.certificate;
  note_init_failures("", s, log);
  log.detail("  init: " + s.init_detail);
  log.detail("  objective " + std::string(sphere_objective_name(options.objective)) + ": " +
             general(s.objective_initial) + " -> " + general(s.objective_final) +
             (s.converged ? " (converged)" : " (iteration cap)"));
  log.detail("  distortion: face area ratio " + general(map.distortion.area_ratio_min) + " .. " +
             general(map.distortion.area_ratio_max) + ", mean angle error " +
             general(map.distortion.angle_error_mean_deg) + " deg, mean conformal ratio " +
             general(map.distortion.conformal_mean));
  log.info("wrote " + args.output + ": " + std::to_string(s.vertices) +
           " vertices on the sphere (init " + init_served(s) + ", " + std::to_string(s.iterations) +
           " iterations, " + fixed(sec.total, 3) + " s); " + "certified, " +
           std::to_string(c.flipped_faces) + " flipped faces, area sum " +
           fixed(c.area_sum_over_4pi, 12) + " x 4pi, min face area ratio " +
           general(c.min_face_area_ratio));
  return kOk;
}

}  // namespace spheremorph::cli
