// spheremorph repair IN -o OUT [repairs...]
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "report_file.h"
#include "spheremorph/report/check_json.h"

namespace spheremorph::cli {

namespace {

// What --auto did and could not do, always (with --quiet too: an automatic repair is never
// silent). The fixes themselves are listed by print_details unless --quiet; then here.
void print_auto_summary(const PrepareResult& p, bool quiet) {
  if (quiet) {
    for (const auto& f : p.fixes) std::fprintf(stderr, "  fixed: %s\n", f.message.c_str());
  }
  std::vector<std::string> steps;  // that changed the mesh, once each, in order
  for (const auto& f : p.fixes) {
    if (f.count == 0 || f.step == "weld_left") continue;
    if (std::find(steps.begin(), steps.end(), f.step) == steps.end()) steps.push_back(f.step);
  }
  std::string did;
  for (const auto& s : steps) did += (did.empty() ? "" : ", ") + s;
  std::fprintf(stderr, "  auto: %s\n",
               did.empty() ? "nothing needed changing" : ("changed the mesh by: " + did).c_str());
  if (p.usable()) return;
  std::string codes;
  for (const auto& d : p.after.problems) {
    codes += (codes.empty() ? "" : ", ") + std::string(error_code_name(d.code));
  }
  // The problems that no repair can take away, and why.
  const char* why = "";
  for (const auto& d : p.after.problems) {
    if (d.code == ErrorCode::Genus) {
      why = " (no repair changes the genus: only genus 0 maps onto a sphere)";
    } else if (d.code == ErrorCode::NonOrientable && !*why) {
      why =
          " (a one-sided surface, like a Moebius strip, has no inside: no repair makes it a "
          "sphere)";
    }
  }
  std::fprintf(stderr, "  auto: could not make it usable: %s%s\n", codes.c_str(), why);
}

}  // namespace

int run_repair(const RepairArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  if (const int code = check_outputs({args.output, args.report}, "", log); code != kOk) return code;
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup, args.options);
  log.info(args.input + ": " + describe_counts(prepared.before));
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (args.options.auto_repair) print_auto_summary(prepared, log.quiet);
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
