// spheremorph repair IN -o OUT [repairs...]
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "spheremorph/report/check_json.h"

namespace spheremorph::cli {

int run_repair(const RepairArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup, args.options);
  log.info(args.input + ": " + describe_counts(prepared.before));
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (!args.report.empty()) {
    const std::string written = prepared.usable() ? args.output : "";
    try {
      write_file_atomically(args.report,
                            json_text(check_json(args.input, soup, prepared, &written), 2) + "\n");
    } catch (const Error& e) {
      log.error(e.what());
      return kWriteFailed;
    }
  }
  if (!prepared.usable()) {
    log.error(args.input + ": still not usable after the repairs; " + args.output + " not written");
    return kNotUsable;
  }
  return write_result(args.output, prepared, out_format, log);
}

}  // namespace spheremorph::cli
