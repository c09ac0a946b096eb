// common.h: what every benchmark program shares: its clock, the process setting the command
// makes too (the heap pad), the banner line that says on how many threads it ran (the figures
// mean little without it), and the models: a shared mesh, maybe subdivided, and its vertex count.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/stopwatch.h"
#include "spheremorph/core/heap_pad.h"

namespace spheremorph::bench {

using detail::Clock;
using detail::seconds_since;

/// Pads the heap as the command does (spheremorph/core/heap_pad.h), then prints "NAME: N hardware
/// threads, OMP_NUM_THREADS=X, OMP_WAIT_POLICY=Y, heap pad P MiB; WHERE" on stdout. (The command
/// sets OMP_WAIT_POLICY=passive when it is unset, app/wait_policy.cpp; a benchmark that calls the
/// library runs with what its environment says.) Call first in main.
inline void print_banner(const char* name, const std::string& where) {
  pad_heap();
  const char* omp = std::getenv("OMP_NUM_THREADS");
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  std::printf(
      "%s: %u hardware threads, OMP_NUM_THREADS=%s, OMP_WAIT_POLICY=%s, heap pad %d MiB; %s\n",
      name, std::thread::hardware_concurrency(), omp ? omp : "(unset)", wait ? wait : "(unset)",
      kHeapPadBytes >> 20, where.c_str());
}

/// A benchmark's mesh: a shared mesh as it is or subdivided.
struct Model {
  const char* label;  ///< as the table names it (and --model selects it)
  const char* file;   ///< the shared mesh
  int levels;         ///< subdivide_midpoint levels (0: as it is)
};

/// The vertex count of a closed mesh of v vertices and f faces after `levels` 1-to-4 midpoint
/// subdivisions (each adds a vertex per edge, 3f/2 of them, and quadruples the faces).
inline std::int64_t subdivided_vertices(std::int64_t v, std::int64_t f, int levels) {
  for (int l = 0; l < levels; ++l) {
    v += 3 * f / 2;
    f *= 4;
  }
  return v;
}

}  // namespace spheremorph::bench
