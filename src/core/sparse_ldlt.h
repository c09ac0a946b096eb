// sparse_ldlt.h: the sparse LDLᵀ factorisation every stage solves its Laplace systems with, with
// the fill-reducing ordering chosen by size. Below kNestedDissectionRows rows it is exactly Eigen's
// SimplicialLDLT with its AMD ordering; from there on the rows are ordered by METIS's nested
// dissection (Apache-2.0, Debian libmetis-dev) and factorised in that order. On a million-vertex
// cotangent Laplacian nested dissection leaves 47M nonzeros in the factor against AMD's 72M and
// the factorisation takes 7.4 s against 19.8 s (the ordering 5.1 s against 1.6 s); at 194k rows
// AMD is still the faster (1.2 s in all against 1.5 s), and more so below (docs/limits.md,
// "Sparse factorisations").
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <limits>

#include "core/laplacian.h"

namespace spheremorph::detail {

/// From this many rows on, the ordering is nested dissection.
inline constexpr Eigen::Index kNestedDissectionRows = 300000;

/// How many nested-dissection orderings have been computed in this process (not found in the cache
/// of the last few graphs ordered; sparse_ldlt.cpp), and the cache emptied: for the tests.
std::size_t nested_dissection_runs();
void clear_ordering_cache();

/// LDLᵀ of a symmetric positive definite matrix, of which only the lower triangle is read (as
/// Eigen's SimplicialLDLT). Deterministic: the same matrix gives the same factor, whatever the
/// threads.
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
  Eigen::ComputationInfo info() const { return nested_ ? natural_.info() : amd_.info(); }
  /// Whether the ordering is nested dissection (A had that many rows or more).
  bool nested_dissection() const { return nested_; }

  /// The solution X of A X = B. Every column gets exactly the arithmetic of Eigen's
  /// SimplicialLDLT::solve, to the last bit, but all columns are carried through one pass over
  /// the factor: the solves are bound by reading the factor (at a million rows 47M nonzeros,
  /// about 560 MB a triangle), and Eigen reads it once per column.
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
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> natural_;
};

}  // namespace spheremorph::detail
