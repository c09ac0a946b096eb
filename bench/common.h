// common.h: what every benchmark program shares: its clock and the banner line that says on how
// many threads it ran (the figures mean little without it).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/stopwatch.h"

namespace spheremorph::bench {

using detail::Clock;
using detail::seconds_since;

/// Prints "NAME: N hardware threads, OMP_NUM_THREADS=X; WHERE" on stdout.
inline void print_banner(const char* name, const std::string& where) {
  const char* omp = std::getenv("OMP_NUM_THREADS");
  std::printf("%s: %u hardware threads, OMP_NUM_THREADS=%s; %s\n", name,
              std::thread::hardware_concurrency(), omp ? omp : "(unset)", where.c_str());
}

}  // namespace spheremorph::bench
