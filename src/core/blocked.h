// blocked.h: deterministic parallel loops over fixed blocks of items.
//
// The items 0 .. n-1 are cut into blocks of `block` items (the last one may be shorter); each
// block is worked on by one thread into its own partial result, and the partial results are then
// combined on one thread in block order. Since the blocks do not depend on the number of threads,
// neither does any result: a sum of doubles (compensated or not) is rounded the same way whether
// one thread or sixteen ran it.
//
// The block size is part of the result: it decides which items are summed together before the
// partial sums are combined, so changing it changes the last bits of every floating-point sum
// built on it (the certificate's area sums, the normalisation frame and with it every sphere map).
// That is why each caller names its own block size and keeps it (they differ because they were
// chosen for different loops, not for a reason that would let them be unified without changing
// outputs), and why a size must not be changed casually.
//
// The loop runs in parallel only when there is more than one block (`if (blocks > 1)`), so a small
// input never pays for a parallel region.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace spheremorph::detail {

/// The number of blocks of `block` items that cover n items (0 for n = 0).
constexpr std::int64_t block_count(std::int64_t n, std::int64_t block) {
  return (n + block - 1) / block;
}

/// The items [begin, end) of block b of n items in blocks of `block`.
struct BlockRange {
  std::int64_t begin = 0, end = 0;
};
constexpr BlockRange block_range(std::int64_t b, std::int64_t n, std::int64_t block) {
  return {b * block, std::min(n, (b + 1) * block)};
}

/// Calls body(partial, begin, end) for every block of n items, in parallel over the blocks, each
/// with its own default-constructed Partial, and returns the partial results in block order. For
/// callers that combine the partials in more than one way or keep them apart.
template <class Partial, class Body>
std::vector<Partial> blocked_partials(std::int64_t n, std::int64_t block, const Body& body) {
  const std::int64_t blocks = block_count(n, block);
  std::vector<Partial> partial(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const BlockRange r = block_range(b, n, block);
    body(partial[static_cast<std::size_t>(b)], r.begin, r.end);
  }
  return partial;
}

/// blocked_partials, then combine(total, partial) for each partial in block order, starting from
/// a default-constructed Partial: the same result for every number of threads.
template <class Partial, class Body, class Combine>
Partial blocked_reduce(std::int64_t n, std::int64_t block, const Body& body,
                       const Combine& combine) {
  Partial total{};
  for (const Partial& p : blocked_partials<Partial>(n, block, body)) combine(total, p);
  return total;
}

/// blocked_reduce combining with total.add(partial) (CompensatedSum, or any partial result that
/// knows how to take in a later one).
template <class Partial, class Body>
Partial blocked_reduce(std::int64_t n, std::int64_t block, const Body& body) {
  return blocked_reduce<Partial>(n, block, body,
                                 [](Partial& total, const Partial& p) { total.add(p); });
}

}  // namespace spheremorph::detail
