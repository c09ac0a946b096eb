// sparse_ldlt.cpp: AMD below kNestedDissectionRows, METIS's nested dissection from there on
// (sparse_ldlt.h).
#include "core/sparse_ldlt.h"

#include <metis.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

namespace spheremorph::detail {
namespace {

/// METIS keeps its random generator's state in globals, and seeds it at the start of every call:
/// one call at a time keeps each ordering the same whichever threads run beside it.
std::mutex& metis_mutex() {
  static std::mutex m;
  return m;
}

/// The graph of A's lower triangle (each off-diagonal entry an edge both ways), in METIS's
/// compressed form.
struct Graph {
  std::vector<idx_t> xadj, adjncy;
};

Graph graph_of(const SparseMatrix& A) {
  const auto n = static_cast<std::size_t>(A.rows());
  Graph g;
  g.xadj.assign(n + 1, 0);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      if (it.row() <= j) continue;
      ++g.xadj[static_cast<std::size_t>(it.row()) + 1];
      ++g.xadj[static_cast<std::size_t>(j) + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) g.xadj[i + 1] += g.xadj[i];
  g.adjncy.resize(static_cast<std::size_t>(g.xadj.back()));
  std::vector<idx_t> fill(g.xadj.begin(), g.xadj.end() - 1);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      if (it.row() <= j) continue;
      g.adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(it.row())]++)] =
          static_cast<idx_t>(j);
      g.adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(j)]++)] =
          static_cast<idx_t>(it.row());
    }
  }
  return g;
}

/// Two independent 64-bit hashes of the graph (splitmix64's finaliser over every entry, two
/// seeds): the key of the ordering cache.
std::array<std::uint64_t, 2> fingerprint(const Graph& g) {
  std::array<std::uint64_t, 2> h = {0x9e3779b97f4a7c15ULL, 0xd1b54a32d192ed03ULL};
  auto mix = [](std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  auto add = [&](const std::vector<idx_t>& values) {
    for (const idx_t v : values) {
      const auto x = static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
      h[0] = mix(h[0] ^ x);
      h[1] = mix(h[1] + x + 0x632be59bd9b4e019ULL);
    }
  };
  add(g.xadj);
  add(g.adjncy);
  return h;
}

/// The orderings of the last few graphs ordered. One mesh's Laplace matrices share one graph (its
/// edges) across the stages: its map's whole-mesh step, its region graph's geodesics, the bend, the
/// remap. METIS is deterministic (it seeds its generator at every call), so an ordering found
/// here is the one a new call would find, and a morph of two million-vertex meshes orders each
/// graph once instead of four times (about 5 s each). Even a false match (two 64-bit hashes)
/// would only change the fill, never a solution: every ordering of an SPD matrix factorises.
struct OrderingCache {
  struct Entry {
    std::size_t rows = 0, edges = 0;
    std::array<std::uint64_t, 2> key{};
    std::shared_ptr<const std::vector<idx_t>> iperm;
  };
  std::mutex mutex;
  std::deque<Entry> entries;  ///< the most recently used first
  std::size_t runs = 0;       ///< METIS_NodeND calls
};

constexpr std::size_t kCachedOrderings = 4;

OrderingCache& ordering_cache() {
  static OrderingCache cache;
  return cache;
}

/// The nested-dissection order of the graph of A's lower triangle, as Eigen's permutation: row i
/// of A goes to row P.indices()[i]. False when METIS fails (then the caller orders by AMD).
bool nested_dissection_order(const SparseMatrix& A,
                             Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& P) {
  Graph g = graph_of(A);
  const auto n = static_cast<std::size_t>(A.rows());
  const std::array<std::uint64_t, 2> key = fingerprint(g);
  auto matches = [&](const OrderingCache::Entry& e) {
    return e.rows == n && e.edges == g.adjncy.size() && e.key == key;
  };
  OrderingCache& cache = ordering_cache();
  std::shared_ptr<const std::vector<idx_t>> iperm;
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    const auto it = std::find_if(cache.entries.begin(), cache.entries.end(), matches);
    if (it != cache.entries.end()) {
      OrderingCache::Entry e = *it;
      cache.entries.erase(it);
      cache.entries.push_front(e);
      iperm = e.iperm;
    }
  }
  if (!iperm) {
    std::vector<idx_t> perm(n), found(n);
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    idx_t rows = static_cast<idx_t>(n);
    int status;
    {
      const std::lock_guard<std::mutex> lock(metis_mutex());
      status = METIS_NodeND(&rows, g.xadj.data(), g.adjncy.data(), nullptr, options, perm.data(),
                            found.data());
    }
    if (status != METIS_OK) return false;
    iperm = std::make_shared<const std::vector<idx_t>>(std::move(found));
    const std::lock_guard<std::mutex> lock(cache.mutex);
    ++cache.runs;
    if (std::find_if(cache.entries.begin(), cache.entries.end(), matches) == cache.entries.end()) {
      cache.entries.push_front({n, g.adjncy.size(), key, iperm});
      if (cache.entries.size() > kCachedOrderings) cache.entries.pop_back();
    }
  }
  P.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i)
    P.indices()[static_cast<Eigen::Index>(i)] = static_cast<int>((*iperm)[i]);
  return true;
}

/// P A Pᵀ, its lower triangle only (all the factorisation reads).
SparseMatrix ordered(const SparseMatrix& A,
                     const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& P) {
  SparseMatrix PA(A.rows(), A.cols());
  PA.selfadjointView<Eigen::Lower>() = A.selfadjointView<Eigen::Lower>().twistedBy(P);
  return PA;
}

}  // namespace

std::size_t nested_dissection_runs() {
  OrderingCache& cache = ordering_cache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  return cache.runs;
}

void clear_ordering_cache() {
  OrderingCache& cache = ordering_cache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  cache.entries.clear();
}

void SparseLDLT::analyze_ordered(const SparseMatrix& A) { supernodal_.analyze(ordered(A, order_)); }

void SparseLDLT::analyze(const SparseMatrix& A) {
  nonzeros_ = A.nonZeros();
  nested_ = A.rows() >= nested_from_rows_ && nested_dissection_order(A, order_);
  if (nested_) {
    analyze_ordered(A);
  } else {
    amd_.analyzePattern(A);
  }
}

void SparseLDLT::analyze(const SparseMatrix& A, const SparseLDLT& same_pattern) {
  if (!same_pattern.nested_ || same_pattern.order_.size() != A.rows() ||
      same_pattern.nonzeros_ != A.nonZeros()) {
    analyze(A);
    return;
  }
  nested_ = true;
  nonzeros_ = A.nonZeros();
  order_ = same_pattern.order_;
  analyze_ordered(A);
}

namespace {

/// The three steps of SimplicialLDLT::solve (the unit lower triangle forwards, the diagonal, its
/// transpose backwards), each column with exactly Eigen's operations in Eigen's order, `K`
/// columns at a time (0: `cols` at run time).
template <int K>
void solve_rows(const SparseMatrix& L, const Eigen::VectorXd& D, double* Y, Eigen::Index cols) {
  const Eigen::Index k = K > 0 ? K : cols, n = L.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* yi = Y + i * k;
    SparseMatrix::InnerIterator it(L, i);
    while (it && it.index() < i) ++it;
    if (it && it.index() == i) ++it;
    bool any = false;
    for (Eigen::Index c = 0; c < k; ++c) any = any || yi[c] != 0;
    if (!any) continue;
    for (; it; ++it) {
      double* yj = Y + it.index() * k;
      const double v = it.value();
      for (Eigen::Index c = 0; c < k; ++c) {
        if (yi[c] != 0) yj[c] -= yi[c] * v;  // Eigen skips a zero (a sparse right side)
      }
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double inverse = 1.0 / D[i];
    for (Eigen::Index c = 0; c < k; ++c) Y[i * k + c] = inverse * Y[i * k + c];
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double* yi = Y + i * k;
    SparseMatrix::InnerIterator it(L, i);
    while (it && it.index() < i) ++it;
    if (it && it.index() == i) ++it;
    for (; it; ++it) {
      const double v = it.value();
      const double* yj = Y + it.index() * k;
      for (Eigen::Index c = 0; c < k; ++c) yi[c] -= v * yj[c];
    }
  }
}

}  // namespace

void SparseLDLT::solve_in_order(double* Y, Eigen::Index cols) const {
  if (nested_) {
    supernodal_.solve_in_place(Y, cols);
    return;
  }
  const SparseMatrix& L = amd_.matrixL().nestedExpression();
  const Eigen::VectorXd& D = amd_.vectorD();
  if (L.nonZeros() == 0 && D.size() == 0) return;
  switch (cols) {
    case 1:
      solve_rows<1>(L, D, Y, cols);
      break;
    case 2:
      solve_rows<2>(L, D, Y, cols);
      break;
    case 3:
      solve_rows<3>(L, D, Y, cols);
      break;
    default:
      solve_rows<0>(L, D, Y, cols);
  }
}

bool SparseLDLT::factorize(const SparseMatrix& A) {
  if (!nested_) {
    amd_.factorize(A);
    return amd_.info() == Eigen::Success;
  }
  return supernodal_.factorize(ordered(A, order_));
}

}  // namespace spheremorph::detail
