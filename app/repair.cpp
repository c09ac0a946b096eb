// spheremorph repair IN -o OUT [repairs...]
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "spheremorph/report_json.h"

namespace spheremorph::cli {

int run_repair(const RepairArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  PolygonSoup soup;
  try {
    soup = read_soup(args.input, read);
  } catch (const Error& e) {
    log.error(e.what());
    return exit_code_for(e.code());
  }
  PrepareResult prepared;
  try {
    prepared = prepare(soup, args.options);
  } catch (const Error& e) {
    log.error(e.what());
    return exit_code_for(e.code());
  }
  log.info(args.input + ": " + describe_counts(prepared.before));
  if (!log.quiet) print_details(soup.warnings, prepared, Subject::Result, log.verbose);
  if (!args.report.empty()) {
    nlohmann::ordered_json j = check_json(args.input, soup.format, soup.warnings, prepared);
    j["output"] =
        prepared.usable() ? nlohmann::ordered_json(args.output) : nlohmann::ordered_json(nullptr);
    try {
      write_file_atomically(args.report, j.dump(2) + "\n");
    } catch (const Error& e) {
      log.error(e.what());
      return kWriteFailed;
    }
  }
  if (!prepared.usable()) {
    log.error(args.input + ": still not usable after the repairs; " + args.output + " not written");
    return kNotUsable;
  }
  try {
    write_mesh(args.output, to_mesh(prepared.soup), out_format);
  } catch (const Error& e) {
    log.error(e.what());
    return kWriteFailed;
  }
  log.info("wrote " + args.output + ": " + describe_counts(prepared.after));
  return kOk;
}

}  // namespace spheremorph::cli
