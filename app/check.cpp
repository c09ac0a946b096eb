// spheremorph check FILE... [--json]
#include <algorithm>
#include <cstdio>

#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "spheremorph/report/check_json.h"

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
        std::printf("%s\n", json_text(check_failure_json(file, e)).c_str());
      } else {
        std::printf("%s: unreadable\n", file.c_str());
        log.error(e.what());
      }
      std::fflush(stdout);
      continue;
    }
    const PrepareResult prepared = prepare(soup);
    if (!prepared.input_usable()) worst = std::max(worst, static_cast<int>(kNotUsable));
    if (args.json) {
      std::printf("%s\n", json_text(check_json(file, soup, prepared)).c_str());
    } else {
      std::printf("%s: %s\n  %s\n", file.c_str(), prepared.input_usable() ? "usable" : "NOT usable",
                  describe_counts(prepared.before).c_str());
      std::fflush(stdout);
      print_details(soup.warnings, prepared, Subject::File, log.quiet, log.verbose);
    }
    std::fflush(stdout);
  }
  return worst;
}

}  // namespace spheremorph::cli
