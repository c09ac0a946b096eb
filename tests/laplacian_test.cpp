// The edge list and the Laplace matrices of core/laplacian.
#include "core/laplacian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "helpers.h"

namespace spheremorph {
namespace {

/// The definition: every face side as (min, max), sorted, each once.
std::vector<std::array<int, 2>> sorted_sides(const Eigen::MatrixX3i& F) {
  std::vector<std::array<int, 2>> e;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      e.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

TEST(UniqueEdges, AreEveryFaceSideOnceInSortedOrder) {
  // A closed mesh, and a soup of random triangles with repeated sides, repeated faces and
  // vertices no face uses.
  EXPECT_EQ(detail::unique_edges(test::icosphere(3).F), sorted_sides(test::icosphere(3).F));
  std::mt19937 random(3);
  std::uniform_int_distribution<int> vertex(0, 60);
  Eigen::MatrixX3i F(400, 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) F(f, k) = vertex(random);
  }
  F.row(7) = F.row(3);
  const auto edges = detail::unique_edges(F);
  EXPECT_EQ(edges, sorted_sides(F));
  EXPECT_GT(edges.size(), 300u);
  EXPECT_TRUE(detail::unique_edges(Eigen::MatrixX3i(0, 3)).empty());
}

TEST(UniformLaplacian, HasTheDegreesOnItsDiagonalAndRowsSummingToZero) {
  const Mesh m = test::icosphere(2);
  const detail::SparseMatrix L = detail::uniform_laplacian(m.F, m.V.rows());
  const Eigen::VectorXd row_sums = L * Eigen::VectorXd::Ones(L.cols());
  EXPECT_EQ(row_sums.cwiseAbs().maxCoeff(), 0.0);
  // An icosphere's vertices have degree 5 (the 12 of the icosahedron) or 6.
  for (Eigen::Index v = 0; v < L.rows(); ++v)
    EXPECT_TRUE(L.coeff(v, v) == 5 || L.coeff(v, v) == 6) << v;
}

}  // namespace
}  // namespace spheremorph
