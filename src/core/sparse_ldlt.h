// sparse_ldlt.h: the sparse factorisation every stage solves its Laplace systems with, with the
// fill-reducing ordering and the factor chosen by size. Below kNestedDissectionRows rows it is
// exactly Eigen's SimplicialLDLT with its AMD ordering; from there on the rows are ordered by
// METIS's nested dissection (Apache-2.0, Debian libmetis-dev) and factorised in that order by our
// supernodal Cholesky (core/supernodal_llt.h). On a million-vertex cotangent Laplacian nested
// dissection leaves 47M nonzeros in the factor against AMD's 72M, and the supernodal factor takes
// 2.2 s against the simplicial AMD factor's 20.9 s (the ordering 5.3 s against 1.6 s, and found
// once per graph: the orderings of the last few graphs are kept). Docs/limits.md, "Sparse
// factorisations", has the table.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <limits>

#include "core/laplacian.h"
#include "core/supernodal_llt.h"

namespace spheremorph::detail {

/// From this many rows on, the ordering is nested dissection.
inline constexpr Eigen::Index kNestedDissectionRows = 300000;

/// How many nested-dissection orderings have been computed in this process (not found in the cache
/// of the last few graphs ordered; sparse_ldlt.cpp), and the cache emptied: for the tests.
std::size_t nested_dissection_runs();
void clear_ordering_cache();

/// LDLᵀ (below the threshold) or LLᵀ (from it on) of a symmetric positive definite matrix, of
/// which only the lower triangle is read (as Eigen's SimplicialLDLT). Deterministic: the same
/// matrix gives the same factor, whatever the threads.
class SparseLDLT {
 public:
  /// Ordered by nested dissection from `nested_from_rows` rows on (the tests lower it).
  explicit SparseLDLT(Eigen::Index nested_from_rows = kNestedDissectionRows)
      : nested_from_rows_(nested_from_rows) {}
  /// analyze then factorize.
  explicit SparseLDLT(const SparseMatrix& A) { compute(A); }

  /// The ordering of A's pattern and the symbolic factorisation.
  void analyze(const SparseMatrix& A);
  /// As analyze, with the ordering `same_pattern` found when A has the pattern it analysed (as
  /// far as its size and count of nonzeros tell), which spares a second nested dissection of one
  /// mesh's pattern; otherwise exactly analyze(A).
  void analyze(const SparseMatrix& A, const SparseLDLT& same_pattern);
  /// The numeric factorisation of A, of the pattern analysed. Returns whether it succeeded.
  bool factorize(const SparseMatrix& A);
  bool compute(const SparseMatrix& A) {
    analyze(A);
    return factorize(A);
  }
  Eigen::ComputationInfo info() const {
    if (!nested_) return amd_.info();
    return supernodal_.ok() ? Eigen::Success : Eigen::NumericalIssue;
  }
  /// Whether the ordering is nested dissection (A had that many rows or more).
  bool nested_dissection() const { return nested_; }

  /// The solution X of A X = B, all columns in one pass over the factor (the solves are bound by
  /// reading it; Eigen reads it once per column). Below the threshold every column gets exactly
  /// the arithmetic of Eigen's SimplicialLDLT::solve, to the last bit; from it on the supernodes'
  /// dense kernels carry the columns together (one column and three agree to rounding).
  template <class Rhs>
  Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime> solve(
      const Eigen::MatrixBase<Rhs>& B) const {
    constexpr int kCols = Rhs::ColsAtCompileTime;
    using Result = Eigen::Matrix<double, Eigen::Dynamic, kCols>;
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, kCols,
                               kCols == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
    const auto& P = nested_ ? order_ : amd_.permutationP();
    Rows Y;
    if (P.size() > 0) {
      Y = P * B;
    } else {
      Y = B;
    }
    if (info() != Eigen::Success) {
      Y.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      solve_in_order(Y.data(), Y.cols());
    }
    if (P.size() > 0) return Result(P.transpose() * Y);
    return Result(Y);
  }

 private:
  void analyze_ordered(const SparseMatrix& A);
  /// L D Lᵀ Y = (the ordered right side), in place: `Y` holds `cols` values per row, row after row.
  void solve_in_order(double* Y, Eigen::Index cols) const;

  Eigen::Index nested_from_rows_ = kNestedDissectionRows;
  bool nested_ = false;
  Eigen::Index nonzeros_ = 0;  ///< of the pattern analysed
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> amd_;
  /// Row i of A is row order_.indices()[i] of the matrix factorised.
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order_;
  SupernodalLLT supernodal_;
};

}  // namespace spheremorph::detail
