// supernodal_llt.cpp: the multifrontal supernodal Cholesky factorisation (supernodal_llt.h).
#include "core/supernodal_llt.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace spheremorph::detail {
namespace {

using Block = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using RowBlock = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

void SupernodalLLT::analyze(const SparseMatrix& A) {
  ok_ = false;
  n_ = A.rows();
  const int n = static_cast<int>(n_);
  // Row k of the lower triangle (the columns i < k where A(k, i) is an entry): A's transpose.
  const SparseMatrix upper = A.triangularView<Eigen::Lower>().transpose();
  // The elimination tree (Liu's algorithm, with path compression through `ancestor`), and the
  // strict column counts of L: row k of L has an entry in every column on the tree paths from
  // the columns of row k of A up to k (each column counted once per row, by `mark`).
  std::vector<int> parent(static_cast<std::size_t>(n), -1),
      ancestor(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    for (SparseMatrix::InnerIterator it(upper, k); it; ++it) {
      int i = static_cast<int>(it.row());
      while (i != -1 && i < k) {
        const int next = ancestor[static_cast<std::size_t>(i)];
        ancestor[static_cast<std::size_t>(i)] = k;
        if (next == -1) parent[static_cast<std::size_t>(i)] = k;
        i = next;
      }
    }
  }
  std::vector<int> count(static_cast<std::size_t>(n), 0), mark(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    mark[static_cast<std::size_t>(k)] = k;
    for (SparseMatrix::InnerIterator it(upper, k); it; ++it) {
      for (int i = static_cast<int>(it.row()); i < k && mark[static_cast<std::size_t>(i)] != k;
           i = parent[static_cast<std::size_t>(i)]) {
        ++count[static_cast<std::size_t>(i)];
        mark[static_cast<std::size_t>(i)] = k;
      }
    }
  }
  std::vector<int> children(static_cast<std::size_t>(n), 0);
  for (int j = 0; j < n; ++j) {
    if (parent[static_cast<std::size_t>(j)] >= 0)
      ++children[static_cast<std::size_t>(parent[static_cast<std::size_t>(j)])];
  }
  // Fundamental supernodes: j + 1 joins j's when it is j's parent, j its only child, and its
  // column has j's structure less j + 1 itself.
  first_.clear();
  std::vector<int> super_of(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const bool joins =
        j > 0 && parent[static_cast<std::size_t>(j - 1)] == j &&
        children[static_cast<std::size_t>(j)] == 1 &&
        count[static_cast<std::size_t>(j)] + 1 == count[static_cast<std::size_t>(j - 1)];
    if (!joins) first_.push_back(j);
    super_of[static_cast<std::size_t>(j)] = static_cast<int>(first_.size()) - 1;
  }
  const int supers = static_cast<int>(first_.size());
  first_.push_back(n);
  // Each supernode's children, ascending: a supernode's parent is the one holding the parent of
  // its last column.
  std::vector<int> super_parent(static_cast<std::size_t>(supers), -1);
  child_start_.assign(static_cast<std::size_t>(supers) + 1, 0);
  for (int s = 0; s < supers; ++s) {
    const int p = parent[static_cast<std::size_t>(first_[static_cast<std::size_t>(s) + 1] - 1)];
    if (p < 0) continue;
    const int sp = super_of[static_cast<std::size_t>(p)];
    super_parent[static_cast<std::size_t>(s)] = sp;
    ++child_start_[static_cast<std::size_t>(sp) + 1];
  }
  for (std::size_t s = 0; s < static_cast<std::size_t>(supers); ++s)
    child_start_[s + 1] += child_start_[s];
  children_.resize(static_cast<std::size_t>(child_start_.back()));
  std::vector<std::int64_t> next_child(child_start_.begin(), child_start_.end() - 1);
  for (int s = 0; s < supers; ++s) {
    const int sp = super_parent[static_cast<std::size_t>(s)];
    if (sp >= 0)
      children_[static_cast<std::size_t>(next_child[static_cast<std::size_t>(sp)]++)] = s;
  }
  // Each supernode's rows: its columns, then the rows below them of A's columns and of its
  // children's structures (children come first: a parent's columns follow its children's).
  row_start_.assign(static_cast<std::size_t>(supers) + 1, 0);
  value_start_.assign(static_cast<std::size_t>(supers) + 1, 0);
  rows_.clear();
  std::fill(mark.begin(), mark.end(), -1);
  std::vector<int> below;
  for (int s = 0; s < supers; ++s) {
    const int f = first_[static_cast<std::size_t>(s)],
              l = first_[static_cast<std::size_t>(s) + 1] - 1;
    below.clear();
    for (int c = f; c <= l; ++c) {
      for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (i > l && mark[static_cast<std::size_t>(i)] != s) {
          mark[static_cast<std::size_t>(i)] = s;
          below.push_back(i);
        }
      }
    }
    for (const int t : children_of(s)) {
      for (std::int64_t k = row_start_[static_cast<std::size_t>(t)];
           k < row_start_[static_cast<std::size_t>(t) + 1]; ++k) {
        const int i = rows_[static_cast<std::size_t>(k)];
        if (i > l && mark[static_cast<std::size_t>(i)] != s) {
          mark[static_cast<std::size_t>(i)] = s;
          below.push_back(i);
        }
      }
    }
    std::sort(below.begin(), below.end());
    for (int c = f; c <= l; ++c) rows_.push_back(c);
    rows_.insert(rows_.end(), below.begin(), below.end());
    const std::int64_t m = (l - f + 1) + static_cast<std::int64_t>(below.size());
    row_start_[static_cast<std::size_t>(s) + 1] = row_start_[static_cast<std::size_t>(s)] + m;
    value_start_[static_cast<std::size_t>(s) + 1] =
        value_start_[static_cast<std::size_t>(s)] + m * (l - f + 1);
  }
  values_.clear();
  values_.shrink_to_fit();
}

std::int64_t SupernodalLLT::factor_nonzeros() const {
  std::int64_t total = 0;
  for (std::size_t s = 0; s + 1 < first_.size(); ++s) {
    const std::int64_t w = first_[s + 1] - first_[s], m = row_start_[s + 1] - row_start_[s];
    total += w * (w + 1) / 2 + (m - w) * w;
  }
  return total;
}

bool SupernodalLLT::factorize(const SparseMatrix& A) {
  ok_ = false;
  if (first_.empty() || A.rows() != n_) return false;
  const int supers = static_cast<int>(first_.size()) - 1;
  values_.assign(static_cast<std::size_t>(value_start_.back()), 0.0);
  std::vector<int> pos(static_cast<std::size_t>(n_), -1);
  std::vector<Eigen::MatrixXd> update(static_cast<std::size_t>(supers));
  Eigen::MatrixXd front;
  for (int s = 0; s < supers; ++s) {
    const int f = first_[static_cast<std::size_t>(s)];
    const int w = first_[static_cast<std::size_t>(s) + 1] - f;
    const std::int64_t r0 = row_start_[static_cast<std::size_t>(s)];
    const int m = static_cast<int>(row_start_[static_cast<std::size_t>(s) + 1] - r0);
    const int* rows = rows_.data() + r0;
    for (int k = 0; k < m; ++k) pos[static_cast<std::size_t>(rows[k])] = k;
    front.setZero(m, m);
    // A's lower triangle in the supernode's columns.
    for (int c = 0; c < w; ++c) {
      for (SparseMatrix::InnerIterator it(A, f + c); it; ++it) {
        if (it.row() < f + c) continue;
        const int p = pos[static_cast<std::size_t>(it.row())];
        if (p < 0) return false;  // an entry outside the analysed pattern
        front(p, c) += it.value();
      }
    }
    // The children's update matrices (lower triangles), added where their rows are.
    for (const int t : children_of(s)) {
      Eigen::MatrixXd& U = update[static_cast<std::size_t>(t)];
      const int wt = first_[static_cast<std::size_t>(t) + 1] - first_[static_cast<std::size_t>(t)];
      const int* rt = rows_.data() + row_start_[static_cast<std::size_t>(t)] + wt;
      const auto u = static_cast<int>(U.rows());
      for (int b = 0; b < u; ++b) {
        const int pb = pos[static_cast<std::size_t>(rt[b])];
        for (int a = b; a < u; ++a) front(pos[static_cast<std::size_t>(rt[a])], pb) += U(a, b);
      }
      U.resize(0, 0);
    }
    for (int k = 0; k < m; ++k) pos[static_cast<std::size_t>(rows[k])] = -1;
    // The dense steps: L11 L11ᵀ = F11, L21 = F21 L11⁻ᵀ, the update F22 − L21 L21ᵀ.
    Eigen::Ref<Eigen::MatrixXd> pivot = front.topLeftCorner(w, w);
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(pivot);
    if (llt.info() != Eigen::Success) return false;
    if (m > w) {
      front.topLeftCorner(w, w)
          .transpose()
          .triangularView<Eigen::Upper>()
          .solveInPlace<Eigen::OnTheRight>(front.bottomLeftCorner(m - w, w));
      Eigen::MatrixXd& U = update[static_cast<std::size_t>(s)];
      U = front.bottomRightCorner(m - w, m - w);
      U.selfadjointView<Eigen::Lower>().rankUpdate(front.bottomLeftCorner(m - w, w), -1.0);
    }
    Eigen::Map<Eigen::MatrixXd>(values_.data() + value_start_[static_cast<std::size_t>(s)], m, w) =
        front.leftCols(w);
  }
  ok_ = true;
  return true;
}

void SupernodalLLT::solve_in_place(double* Y, Eigen::Index cols) const {
  const int supers = static_cast<int>(first_.size()) - 1;
  // Supernode s: its width w, its rows below its columns (m − w of them), its block of L (m × w)
  // and the rows of Y of its columns (w × cols).
  struct View {
    int w, m;
    const int* below;
    Block L;
    RowBlock Ys;
  };
  const auto view = [&](int s) {
    const auto k = static_cast<std::size_t>(s);
    const int f = first_[k], w = first_[k + 1] - f;
    const int m = static_cast<int>(row_start_[k + 1] - row_start_[k]);
    return View{w, m, rows_.data() + row_start_[k] + w,
                Block(values_.data() + value_start_[k], m, w, Eigen::OuterStride<>(m)),
                RowBlock(Y + static_cast<std::int64_t>(f) * cols, w, cols)};
  };
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> T;
  for (int s = 0; s < supers; ++s) {  // L Z = Y
    View v = view(s);
    v.L.topRows(v.w).triangularView<Eigen::Lower>().solveInPlace(v.Ys);
    if (v.m == v.w) continue;
    T.noalias() = v.L.bottomRows(v.m - v.w) * v.Ys;
    for (int i = 0; i < v.m - v.w; ++i) {
      double* y = Y + static_cast<std::int64_t>(v.below[i]) * cols;
      for (Eigen::Index c = 0; c < cols; ++c) y[c] -= T(i, c);
    }
  }
  for (int s = supers - 1; s >= 0; --s) {  // Lᵀ X = Z
    View v = view(s);
    if (v.m > v.w) {
      T.resize(v.m - v.w, cols);
      for (int i = 0; i < v.m - v.w; ++i) {
        const double* y = Y + static_cast<std::int64_t>(v.below[i]) * cols;
        for (Eigen::Index c = 0; c < cols; ++c) T(i, c) = y[c];
      }
      v.Ys.noalias() -= v.L.bottomRows(v.m - v.w).transpose() * T;
    }
    v.L.topRows(v.w).transpose().triangularView<Eigen::Upper>().solveInPlace(v.Ys);
  }
}

}  // namespace spheremorph::detail
