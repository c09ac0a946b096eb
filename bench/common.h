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

/// Prints "NAME: N hardware threads, OMP_NUM_THREADS=X, OMP_WAIT_POLICY=Y; WHERE" on stdout.
/// (The command sets OMP_WAIT_POLICY=passive when it is unset, app/wait_policy.cpp; a benchmark
/// that calls the library runs with what its environment says.)
inline void print_banner(const char* name, const std::string& where) {
  const char* omp = std::getenv("OMP_NUM_THREADS");
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  std::printf("%s: %u hardware threads, OMP_NUM_THREADS=%s, OMP_WAIT_POLICY=%s; %s\n", name,
              std::thread::hardware_concurrency(), omp ? omp : "(unset)", wait ? wait : "(unset)",
              where.c_str());
}

}  // namespace spheremorph::bench
