// spheremorph check FILE... [--json]
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"

namespace spheremorph::cli {

int run_check(const CheckArgs& args, const ReadOptions& read, const Log& log) {
  int worst = kOk;
  for (const std::string& file : args.files) {
    PolygonSoup soup;
    try {
      soup = read_soup(file, read);
    } catch (const Error& e) {
      worst = std::max(worst, static_cast<int>(kUnreadable));
      if (args.json) {
        std::printf("%s\n", failure_json(file, e, false).dump().c_str());
      } else {
        std::printf("%s: unreadable\n", file.c_str());
        log.error(e.what());
      }
      continue;
    }
    PrepareResult prepared;
    try {
      prepared = prepare(soup);
    } catch (const Error& e) {  // e.g. a polygon that cannot be triangulated
      worst = std::max(worst, static_cast<int>(kNotUsable));
      if (args.json) {
        std::printf("%s\n", failure_json(file, e, true).dump().c_str());
      } else {
        std::printf("%s: NOT usable\n", file.c_str());
        log.error(e.what());
      }
      continue;
    }
    if (!file_usable(prepared)) worst = std::max(worst, static_cast<int>(kNotUsable));
    if (args.json) {
      std::printf("%s\n", check_json(file, soup.format, soup.warnings, prepared).dump().c_str());
    } else {
      std::printf("%s: %s\n  %s\n", file.c_str(), file_usable(prepared) ? "usable" : "NOT usable",
                  describe_counts(prepared.before).c_str());
      std::fflush(stdout);
      if (!log.quiet) print_details(soup.warnings, prepared, Subject::File, log.verbose);
    }
  }
  return worst;
}

}  // namespace spheremorph::cli
