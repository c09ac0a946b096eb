// spheremorph convert IN OUT
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "report_file.h"

namespace spheremorph::cli {

int run_convert(const ConvertArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  if (const int code = check_outputs({args.output}, "", log); code != kOk) return code;
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  const PrepareResult prepared = prepare(soup);
  print_details(soup.warnings, prepared, Subject::Result, log.quiet, log.verbose);
  if (!prepared.usable()) {
    if (args.require_usable) {
      log.error(args.input + ": not usable; " + args.output +
                " not written (drop --require-usable to convert anyway)");
      return kNotUsable;
    }
    log.info("note: " + args.input + " is not usable for morphing; converting it anyway");
  }
  return write_result(args.output, prepared, out_format, log);
}

}  // namespace spheremorph::cli
