// sparse_ldlt.cpp: AMD below kNestedDissectionRows, METIS's nested dissection from there on
// (sparse_ldlt.h).
#include "core/sparse_ldlt.h"

#include <metis.h>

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

/// The nested-dissection order of the graph of A's lower triangle (each off-diagonal entry an
/// edge both ways), as Eigen's permutation: row i of A goes to row P.indices()[i]. False when
/// METIS fails (then the caller orders by AMD).
bool nested_dissection_order(const SparseMatrix& A,
                             Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& P) {
  const idx_t n = static_cast<idx_t>(A.rows());
  std::vector<idx_t> xadj(static_cast<std::size_t>(n) + 1, 0);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      if (it.row() <= j) continue;
      ++xadj[static_cast<std::size_t>(it.row()) + 1];
      ++xadj[static_cast<std::size_t>(j) + 1];
    }
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) xadj[i + 1] += xadj[i];
  std::vector<idx_t> adjncy(static_cast<std::size_t>(xadj.back()));
  std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      if (it.row() <= j) continue;
      adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(it.row())]++)] =
          static_cast<idx_t>(j);
      adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(j)]++)] =
          static_cast<idx_t>(it.row());
    }
  }
  std::vector<idx_t> perm(static_cast<std::size_t>(n)), iperm(static_cast<std::size_t>(n));
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  idx_t rows = n;
  int status;
  {
    const std::lock_guard<std::mutex> lock(metis_mutex());
    status = METIS_NodeND(&rows, xadj.data(), adjncy.data(), nullptr, options, perm.data(),
                          iperm.data());
  }
  if (status != METIS_OK) return false;
  P.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    P.indices()[static_cast<Eigen::Index>(i)] = static_cast<int>(iperm[i]);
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

void SparseLDLT::analyze_ordered(const SparseMatrix& A) {
  natural_.analyzePattern(ordered(A, order_));
}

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

bool SparseLDLT::factorize(const SparseMatrix& A) {
  if (!nested_) {
    amd_.factorize(A);
    return amd_.info() == Eigen::Success;
  }
  natural_.factorize(ordered(A, order_));
  return natural_.info() == Eigen::Success;
}

}  // namespace spheremorph::detail
