// spheremorph repair IN -o OUT [repairs...]
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "report_file.h"
#include "spheremorph/report/check_json.h"

namespace spheremorph::cli {

int run_repair(const RepairArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  if (const int code = check_outputs({args.output, args.report}, "", log); code != kOk) return code;
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup, args.options);
  log.info(args.input + ": " + describe_counts(prepared.before));
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  // The report is written alone for a mesh still not usable, else with OUT: both or neither.
  const std::string written = prepared.usable() ? args.output : "";
  const Json report =
      args.report.empty() ? Json(nullptr) : check_json(args.input, soup, prepared, &written);
  if (!prepared.usable()) {
    if (!write_report(args.report, report, log)) return kWriteFailed;
    log.error(args.input + ": still not usable after the repairs; " + args.output + " not written");
    return kNotUsable;
  }
  return write_result_and_report(args.output, prepared, out_format, log, args.report, report);
}

}  // namespace spheremorph::cli
