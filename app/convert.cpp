// spheremorph convert IN OUT
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"

namespace spheremorph::cli {

int run_convert(const ConvertArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  PolygonSoup soup;
  PrepareResult prepared;
  try {
    soup = read_soup(args.input, read);
    prepared = prepare(soup);
  } catch (const Error& e) {
    log.error(e.what());
    return exit_code_for(e.code());
  }
  if (!log.quiet) print_details(soup.warnings, prepared, Subject::Result, log.verbose);
  if (!prepared.usable()) {
    if (args.require_usable) {
      log.error(args.input + ": not usable; " + args.output +
                " not written (drop --require-usable to convert anyway)");
      return kNotUsable;
    }
    log.info("note: " + args.input + " is not usable for morphing; converting it anyway");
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
