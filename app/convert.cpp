// spheremorph convert IN OUT
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "numbers.h"
#include "report_file.h"

namespace spheremorph::cli {
namespace {

/// Multiplies every coordinate by `scale`; false (after logging) when that takes a finite
/// coordinate out of the double range.
bool scale_soup(PolygonSoup& soup, double scale, const Log& log) {
  for (std::size_t v = 0; v < soup.positions.size(); ++v) {
    for (double& x : soup.positions[v]) {
      const double y = x * scale;
      if (std::isfinite(x) && !std::isfinite(y)) {
        log.error("--scale " + general(scale) + " takes a coordinate of vertex " +
                  std::to_string(soup.original_vertex(static_cast<std::int64_t>(v))) + " (" +
                  general(x) + ") beyond the double range; nothing was written");
        return false;
      }
      x = y;
    }
  }
  return true;
}

}  // namespace

int run_convert(const ConvertArgs& args, const ReadOptions& read, const Log& log) {
  const Format out_format = writable_format(args.output, log);
  if (out_format == Format::Unknown) return kUsage;
  if (const int code = check_outputs({args.output}, "", log); code != kOk) return code;
  if (!std::isfinite(args.scale) || !(args.scale > 0)) {
    log.error("--scale " + general(args.scale) + ": the scale must be finite and > 0");
    return kUsage;
  }
  PolygonSoup soup;
  if (!read_input(args.input, read, log, soup)) return kUnreadable;
  if (args.scale != 1 && !scale_soup(soup, args.scale, log)) return kUsage;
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
