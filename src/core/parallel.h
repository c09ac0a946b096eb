// parallel.h: the sizes below which a parallel loop of the sphere and overlay stages runs on one
// thread.
//
// Each loop named here is written so that its result is the same bits for any number of threads;
// a threshold decides only the time. On the machines this project runs on (2 cores, shared with
// other work) a parallel region costs milliseconds when the cores are busy, so a loop goes parallel
// only above a size where that is repaid. The values differ because the work per item differs;
// each was chosen for its own loop, so keep it unless you measure that loop again.
//
// Not here, on purpose: the block sizes of the blocked loops (core/blocked.h: the certificate, the
// normalisation frame, the merged-mesh check). A block size decides how sums are rounded, so it
// stays beside its loop; those loops run in parallel whenever they have more than one block.
#pragma once

#include <cstddef>
#include <cstdint>

namespace spheremorph::detail {

/// Colour classes of the paper optimisation (optimise_paper.cpp) smaller than this run on one
/// thread.
inline constexpr std::int64_t kParallelPaperClass = 16384;

/// Colour classes of the area optimisation (optimise_area.cpp) smaller than this run on one
/// thread: a vertex step costs about 1 µs, and on cores busy with other work a parallel region
/// costs milliseconds (measured on a shared 2-core machine: armadillo, 300 sweeps, 4.0 s on one
/// thread, 10.2 s on two).
inline constexpr std::int64_t kParallelAreaClass = std::int64_t{1} << 15;

/// Colour classes of the equiareal optimisation (optimise_equiareal.cpp) smaller than this run on
/// one thread. A vertex step costs about 1 µs. Measured on this 2-core machine, quiet, two
/// threads: the horse's map (coarse to fine) 4.86 s with 1 << 14 here (its classes of about 6k
/// vertices ran on one thread), 4.07 s with 1 << 11, 3.94 s with 1 << 9, 5.05 s on one thread;
/// the human pair's `morph --features auto` 6.5 s with 1 << 11 and 5.0 s with 1 << 9 (the
/// remap's classes are about 1k vertices). This low a threshold pays only because the command's
/// idle threads sleep rather than spin (OMP_WAIT_POLICY=passive, app/wait_policy.cpp): with
/// spinning threads two such runs side by side took 33 s each here (1 << 11: 20 s), with
/// sleeping ones 6.9 s, as fast as one thread each.
inline constexpr std::int64_t kParallelEquiarealClass = std::int64_t{1} << 9;

/// Meshes with fewer faces than this run the laplace smoothing (init_laplace.cpp) on one thread.
/// Each pass is memory-bound and short (about 0.6 ms for the horse's 97k faces on one core), so a
/// parallel region pays off only for large meshes, and on cores that are busy with other work it
/// costs far more than it saves: measured on a shared 2-core machine (load 4-7), the horse's
/// smoothing ran 1.35 ms per iteration on one thread and 7-12 ms on two, and the laplace map test
/// of every shared mesh took 24 s with one thread against 137 s with two.
inline constexpr std::size_t kParallelLaplaceFaces = std::size_t{1} << 18;

/// Overlay loops over fewer items than this (vertices of both meshes for the two walk sets, faces
/// of A for the cells, vertices or crossings for the attributes) run on one thread: waking a team
/// costs more than it saves. The walk sets and cells give the same output for 1 or 2 threads.
inline constexpr std::int64_t kParallelOverlay = 32768;

/// Merged meshes with fewer vertices than this compute the arap interpolation's per-vertex
/// transformations of a frame (interpolate_arap.cpp, a few 3 × 3 products each) on one thread.
inline constexpr std::int64_t kParallelArapFrame = 50'000;

/// The feature stage detects the features of A and B side by side when the smaller mesh has at
/// least this many vertices (features/feature_map.cpp): a detection is 0.1 s there, 0.65 s on
/// the 48k horse, 20 s on the 933k armadillo × 3.
inline constexpr std::int64_t kParallelFeatureVertices = 5'000;

/// Two sparse factorisations of one mesh's size are made side by side from this many vertices on:
/// the heat method's two (features/geodesic.cpp) and the bend's stiffnesses in pairs
/// (features/registration.cpp); about 0.05 s each on the 48k horse, 8 s on the 933k armadillo × 3.
inline constexpr std::int64_t kParallelFactorVertices = 40'000;

/// The arap interpolation carried from the inputs (morph/interpolate_arap.cpp) sets up A's and
/// B's sides (local frames, a factorisation each) side by side when the smaller input has this
/// many vertices: a side's set-up is about 0.1 s at 8k vertices, 30 s at 933k.
inline constexpr std::int64_t kParallelArapSide = 5'000;

}  // namespace spheremorph::detail
