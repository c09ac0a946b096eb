// heap_pad.h: a process setting for programs built on the library (the command, the benchmarks):
// the C library's heap grows and shrinks in steps of 64 MiB instead of returning every freed
// block to the system, and large blocks come from the heap too instead of fresh mappings.
//
// Why: the sphere maps build and free arrays of the same sizes many times (each level of the
// coarse-to-fine hierarchy its rings, problem, factorisation and buffers). With glibc's defaults
// every such array of more than 128 KiB is a fresh mapping, and its first touch page-faults:
// 3.7% of the horse's map in the kernel's fault handler (perf, 2026-12-24), and the map command
// took 1.65 s against 1.55 s with the pad (best of 5, this 2-core machine).
//
// Setting the pad also fixes glibc's mmap threshold at 128 KiB (it stops adapting), so at a
// million vertices every vector of 8 MB was still a fresh mapping, page-faulted on first touch
// and unmapped when freed: 17M page faults and 123 s of kernel time in the 408 s of a 1M + 1M
// morph. With no mappings at all (M_MMAP_MAX 0, and up to 512 MiB free at the heap's top kept
// for the next arrays) freed blocks are reused from the heap: the same
// morph took 323 s (maps 69/80 -> 58/68 s, features 145 -> 117 s, export 150 -> 108 s), with a
// peak 7% higher (18.2 -> 19.6 GB: a freed block inside the heap is kept, not returned), and the
// horse's map is unchanged (1.55 s). The library itself never changes process settings; a
// program that links it calls this first in main.
#pragma once

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/resource.h>
#endif

namespace spheremorph {

inline constexpr int kHeapPadBytes = 64 << 20;
/// Free memory at the heap's top is returned to the system once it exceeds this.
inline constexpr int kHeapTrimBytes = 512 << 20;

/// Sets the heap pad (glibc: M_TOP_PAD), serves large blocks from the heap (M_MMAP_MAX 0; glibc
/// still maps memory when the heap cannot grow) and trims the heap's top only past 512 MiB, unless
/// the address space is limited (ulimit -v): the pad is reserved address space, and under a tight
/// limit a heap that must grow by 64 MiB at a time runs out long before the memory does. Does
/// nothing with another C library.
inline void pad_heap() {
#if defined(__GLIBC__)
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur != RLIM_INFINITY) return;
  mallopt(M_TOP_PAD, kHeapPadBytes);
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, kHeapTrimBytes);
#endif
}

}  // namespace spheremorph
