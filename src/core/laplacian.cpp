// laplacian.cpp: uniform and cotangent Laplacians assembled from triplets.
#include "core/laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace spheremorph::detail {

std::vector<std::array<int, 2>> unique_edges(const Eigen::MatrixX3i& F) {
  // Bucketed by the smaller end (a counting sort), then each bucket's few larger ends sorted:
  // the same sorted list as one sort of all 3 #F pairs, which took 10 s for a merged mesh of
  // 28.6M faces.
  if (F.rows() == 0) return {};
  const int n = F.maxCoeff() + 1;
  std::vector<std::size_t> start(static_cast<std::size_t>(n) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      ++start[static_cast<std::size_t>(std::min(F(f, k), F(f, (k + 1) % 3))) + 1];
    }
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) start[v + 1] += start[v];
  std::vector<int> larger(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      larger[fill[static_cast<std::size_t>(std::min(a, b))]++] = std::max(a, b);
    }
  }
  std::vector<std::array<int, 2>> edges;
  edges.reserve(larger.size() / 2 + 1);
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) {
    const auto first = larger.begin() + static_cast<std::ptrdiff_t>(start[v]),
               last = larger.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    std::sort(first, last);
    for (auto it = first; it != last; ++it) {
      if (it == first || *it != *(it - 1)) edges.push_back({static_cast<int>(v), *it});
    }
  }
  return edges;
}

SparseMatrix uniform_laplacian(const Eigen::MatrixX3i& F, std::int64_t vertex_count) {
  const auto edges = unique_edges(F);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() * 4);
  for (const auto& [a, b] : edges) {
    t.emplace_back(a, b, -1.0);
    t.emplace_back(b, a, -1.0);
    t.emplace_back(a, a, 1.0);
    t.emplace_back(b, b, 1.0);
  }
  SparseMatrix L(vertex_count, vertex_count);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

SparseMatrix cotangent_laplacian(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(F.rows()) * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k is opposite the edge (k+1, k+2).
      const int o = F(f, k), i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
      const Eigen::Vector3d u = V.row(i) - V.row(o), w = V.row(j) - V.row(o);
      const double cross = u.cross(w).norm();
      const double w_ij = 0.5 * u.dot(w) / std::max(cross, 1e-300);
      t.emplace_back(i, j, -w_ij);
      t.emplace_back(j, i, -w_ij);
      t.emplace_back(i, i, w_ij);
      t.emplace_back(j, j, w_ij);
    }
  }
  SparseMatrix L(V.rows(), V.rows());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace spheremorph::detail
