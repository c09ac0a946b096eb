// How the command talks to people: one line per message on stderr, results on stdout.
#pragma once

#include <cstdio>
#include <string>

namespace spheremorph::cli {

struct Log {
  bool quiet = false;
  bool verbose = false;
  /// Notes and warnings (suppressed by --quiet).
  void info(const std::string& s) const {
    if (!quiet) std::fprintf(stderr, "%s\n", s.c_str());
  }
  /// Details shown with --verbose only.
  void detail(const std::string& s) const {
    if (verbose && !quiet) std::fprintf(stderr, "%s\n", s.c_str());
  }
  /// Errors, always shown.
  void error(const std::string& s) const {
    std::fprintf(stderr, "spheremorph: error: %s\n", s.c_str());
  }
};

}  // namespace spheremorph::cli
