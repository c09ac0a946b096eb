// supernodal_llt.h: a multifrontal supernodal Cholesky factorisation L Lᵀ of a sparse symmetric
// positive definite matrix, in the order its rows come in (the caller orders them; SparseLDLT
// hands it METIS's nested dissection).
//
// Why: Eigen's SimplicialLDLT eliminates one column at a time, reading and writing the factor
// entry by entry, about 2 GFlop/s here. Columns whose structures nest (a supernode: the
// separators of a nested dissection are whole blocks of them) can instead be eliminated as dense
// blocks, with Eigen's dense Cholesky, triangular solve and rank update, which run at the speed
// of a matrix product. Each supernode's frontal matrix gathers A's columns and its children's
// update matrices (the extend-add of the multifrontal method), is factorised, and hands its own
// update matrix to its parent in the elimination tree.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/laplacian.h"

namespace spheremorph::detail {

class SupernodalLLT {
 public:
  /// The elimination tree, the column counts, the supernodes and their row structures of the
  /// lower triangle of A (the upper one is not read).
  void analyze(const SparseMatrix& A);
  /// The numeric factorisation of A, of the pattern analysed (A may carry explicit zeros where
  /// the analysed pattern had entries, but no entry outside it). False when A is not positive
  /// definite (a pivot not positive) or when nothing was analysed.
  bool factorize(const SparseMatrix& A);
  bool ok() const { return ok_; }
  Eigen::Index rows() const { return n_; }
  /// Nonzeros of L, the diagonal included.
  std::int64_t factor_nonzeros() const;
  Eigen::Index supernodes() const { return static_cast<Eigen::Index>(first_.size()) - 1; }

  /// Y ← A⁻¹ Y, in place: `Y` holds `cols` values per row, row after row (#rows × cols).
  void solve_in_place(double* Y, Eigen::Index cols) const;

 private:
  /// The children of supernode s in the supernodal elimination tree, ascending.
  std::span<const int> children_of(int s) const {
    return {children_.data() + child_start_[static_cast<std::size_t>(s)],
            children_.data() + child_start_[static_cast<std::size_t>(s) + 1]};
  }

  Eigen::Index n_ = 0;
  bool ok_ = false;
  std::vector<int> first_;                 ///< first column of each supernode, then n
  std::vector<std::int64_t> child_start_;  ///< into children_, per supernode, then the end
  std::vector<int> children_;              ///< each supernode's children, ascending
  std::vector<std::int64_t> row_start_;    ///< into rows_, per supernode, then the end
  std::vector<int> rows_;                  ///< each supernode's rows, ascending, its columns first
  std::vector<std::int64_t> value_start_;  ///< into values_, per supernode, then the end
  std::vector<double> values_;             ///< each supernode's m × w block of L, column-major
};

}  // namespace spheremorph::detail
