// heap_pad.h: a process setting for programs built on the library (the command, the benchmarks):
// the C library's heap grows and shrinks in steps of 64 MiB instead of returning every freed
// block to the system.
//
// Why: the sphere maps build and free arrays of the same sizes many times (each level of the
// coarse-to-fine hierarchy its rings, problem, factorisation and buffers). With glibc's defaults
// every such array of more than 128 KiB is a fresh mapping, and its first touch page-faults:
// 3.7% of the horse's map in the kernel's fault handler (perf, 2026-12-24), and the map command
// took 1.65 s against 1.55 s with the pad (best of 5, this 2-core machine). The library itself
// never changes process settings; a program that links it calls this first in main.
#pragma once

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/resource.h>
#endif

namespace spheremorph {

inline constexpr int kHeapPadBytes = 64 << 20;

/// Sets the heap pad (glibc: M_TOP_PAD), unless the address space is limited (ulimit -v): the pad
/// is reserved address space, and under a tight limit a heap that must grow by 64 MiB at a time
/// runs out long before the memory does. Does nothing with another C library.
inline void pad_heap() {
#if defined(__GLIBC__)
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur != RLIM_INFINITY) return;
  mallopt(M_TOP_PAD, kHeapPadBytes);
#endif
}

}  // namespace spheremorph
