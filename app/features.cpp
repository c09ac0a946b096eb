// spheremorph features IN -o OUT.ply [--json F.json] [feature options]
//
// Read, the lossless fixes, detect_features, write OUT.ply: the prepared mesh with, per vertex,
// its concavity intensity (float `concavity`), its region (int `region`) and the region's colour;
// and, when asked, the JSON report (regions, reduced graph, feature points). Both are encoded
// before either is written, so a failure leaves neither.
#include "spheremorph/features/features.h"

#include <cmath>
#include <string>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "numbers.h"
#include "progress.h"
#include "report_file.h"
#include "spheremorph/core/scale_frame.h"
#include "spheremorph/io/io.h"
#include "spheremorph/report/features_json.h"
#include "timeout.h"

namespace spheremorph::cli {

int run_features(const FeaturesArgs& args, const ReadOptions& read, const Log& log) {
  if (format_from_extension(args.output) != Format::Ply) {
    log.error(args.output + ": features writes .ply (per-vertex concavity, region and colour)");
    return kUsage;
  }
  if (const int code = check_outputs({args.output, args.json}, "", log); code != kOk) return code;
  const Clock::time_point t_start = Clock::now();
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup);
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (!prepared.usable()) {
    log.error(args.input + ": not usable (see 'spheremorph check'; 'spheremorph repair' may fix " +
              "it); " + args.output + " not written");
    return kNotUsable;
  }
  const Mesh mesh = to_mesh(prepared.soup);
  // Detected in the mesh's power-of-two frame (core/scale_frame.h), so that a mesh of size 1e-150
  // or 1e150 has the features it has at size 1; the identity for meshes of ordinary size.
  const ScaleFrame frame = scale_frame_of(mesh.V);
  ProgressPrinter progress(!log.quiet, "features");
  Features features;
  std::string ply, json;
  try {
    features =
        detect_features(frame.identity() ? mesh : scaled_into(mesh, frame), args.options,
                        [&progress](const std::string& stage, double fraction,
                                    const std::string& note) { progress(stage, fraction, note); });
    PlyVertexProperties props;
    // The concavity is a distance: in the input's units in the .ply.
    const Eigen::VectorXd concavity = features.concavity.intensity.unaryExpr(
        [e = frame.exponent](double x) { return std::ldexp(x, e); });
    props.floats.emplace_back("concavity", concavity.cast<float>());
    props.ints.emplace_back("region", features.region);
    props.colours = region_colours(features.region);
    ply = encode_ply(mesh, props);
    if (!args.json.empty()) {
      Json report = features_json(features, args.options, mesh.F.rows());
      report["file"] = args.input;
      report["output"] = args.output;
      // The report's lengths and areas are in units of 2^scale_exponent input units.
      report["scale_exponent"] = frame.exponent;
      json = json_text(report, 2) + "\n";
    }
  } catch (const Error& e) {
    log.error(args.input + ": " + e.what() + "; " + args.output + " not written");
    return exit_code_for(e.code());
  }
  try {
    commit_outputs();   // writing begins: a --timeout no longer ends the run
    StagedOutputs out;  // both or neither
    out.stage(args.output, ply);
    if (!args.json.empty()) out.stage(args.json, json);
    out.commit();
  } catch (const Error& e) {
    log.error(e.what());
    return kWriteFailed;
  }
  std::int64_t concave = 0, kept = 0;
  for (const FeatureRegion& r : features.regions) concave += r.concave ? 1 : 0;
  for (const RegionEdge& e : features.edges) kept += e.kept ? 1 : 0;
  log.info("wrote " + args.output + ": " + std::to_string(features.regions.size()) + " regions (" +
           std::to_string(concave) + " concave; the largest " +
           fixed(100 * features.regions.front().area_share, 1) + "% of the area), " +
           std::to_string(kept) + " of " + std::to_string(features.edges.size()) +
           " graph edges kept, " + std::to_string(features.points.size()) + " feature points, " +
           fixed(seconds_since(t_start), 3) + " s");
  return kOk;
}

}  // namespace spheremorph::cli
