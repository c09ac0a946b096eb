// The one sparse LDLᵀ of the library (core/sparse_ldlt): Eigen's AMD below its threshold, to the
// last bit; METIS's nested dissection and the supernodal factor (core/supernodal_llt) from there
// on, solving the same systems.
#include "core/sparse_ldlt.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <thread>

#include "core/laplacian.h"
#include "core/supernodal_llt.h"
#include "helpers.h"

namespace spheremorph {
namespace {

using detail::SparseLDLT;
using detail::SparseMatrix;
using test::icosphere;

/// The cotangent Laplacian of an icosphere of 10,242 vertices, shifted to be definite, with
/// its diagonal made uneven so that the solutions are not constant.
SparseMatrix system_matrix(double shift) {
  const Mesh m = icosphere(5);
  SparseMatrix L = detail::cotangent_laplacian(m.V, m.F);
  for (Eigen::Index i = 0; i < L.rows(); ++i) L.coeffRef(i, i) += shift * (1 + (i % 7));
  return L;
}

Eigen::MatrixX3d right_side(Eigen::Index rows) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d B(rows, 3);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = u(random);
  return B;
}

double relative_residual(const SparseMatrix& A, const Eigen::MatrixX3d& X,
                         const Eigen::MatrixX3d& B) {
  return (A * X - B).norm() / B.norm();
}

TEST(SparseLDLT, BelowItsThresholdItIsEigensAmdToTheLastBit) {
  const SparseMatrix A = system_matrix(1e-3);
  const Eigen::MatrixX3d B = right_side(A.rows());
  const SparseLDLT ours(A);
  ASSERT_EQ(ours.info(), Eigen::Success);
  EXPECT_FALSE(ours.nested_dissection());
  const Eigen::SimplicialLDLT<SparseMatrix> eigen(A);
  const Eigen::MatrixX3d X = ours.solve(B), Y = eigen.solve(B);
  EXPECT_EQ((X - Y).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SparseLDLT, NestedDissectionSolvesTheSameSystems) {
  const SparseMatrix A = system_matrix(1e-3);
  const Eigen::MatrixX3d B = right_side(A.rows());
  SparseLDLT nested(0);
  ASSERT_TRUE(nested.compute(A));
  EXPECT_TRUE(nested.nested_dissection());
  const Eigen::MatrixX3d X = nested.solve(B);
  const Eigen::MatrixX3d Y = SparseLDLT(A).solve(B);
  const double residual = relative_residual(A, X, B);
  std::printf("relative residual %.2e (AMD %.2e); solutions differ by %.2e of their size\n",
              residual, relative_residual(A, Y, B), (X - Y).norm() / Y.norm());
  EXPECT_LT(residual, 1e-12);
  EXPECT_LT((X - Y).norm() / Y.norm(), 1e-10);
  // A vector right side too (the dense kernels of the supernodes block one column and three
  // differently: the same solution to rounding).
  const Eigen::VectorXd x = nested.solve(B.col(1));
  EXPECT_LT((x - X.col(1)).norm() / X.col(1).norm(), 1e-13);
}

TEST(SparseLDLT, ReadsOnlyTheLowerTriangle) {
  const SparseMatrix A = system_matrix(1e-3);
  const SparseMatrix lower = A.triangularView<Eigen::Lower>();
  const Eigen::MatrixX3d B = right_side(A.rows());
  for (const Eigen::Index from : {Eigen::Index{0}, detail::kNestedDissectionRows}) {
    SparseLDLT solver(from);
    ASSERT_TRUE(solver.compute(lower));
    EXPECT_LT(relative_residual(A, solver.solve(B), B), 1e-12) << "nested from " << from;
  }
}

TEST(SparseLDLT, ASecondMatrixOfThePatternReusesTheOrdering) {
  const SparseMatrix A = system_matrix(1e-3), C = system_matrix(0.5);
  const Eigen::MatrixX3d B = right_side(A.rows());
  SparseLDLT first(0), second(0), alone(0);
  first.analyze(A);
  second.analyze(C, first);
  ASSERT_TRUE(first.factorize(A));
  ASSERT_TRUE(second.factorize(C));
  ASSERT_TRUE(alone.compute(C));
  EXPECT_TRUE(second.nested_dissection());
  EXPECT_LT(relative_residual(C, second.solve(B), B), 1e-12);
  // The same ordering as C's own: the same factor, the same solution to the bit.
  EXPECT_EQ((second.solve(B) - alone.solve(B)).cwiseAbs().maxCoeff(), 0.0);

  // A matrix of another pattern is ordered afresh, not with an ordering that does not fit it.
  const Mesh other = icosphere(4);
  SparseMatrix D = detail::cotangent_laplacian(other.V, other.F);
  for (Eigen::Index i = 0; i < D.rows(); ++i) D.coeffRef(i, i) += 1e-3;
  SparseLDLT third(0);
  third.analyze(D, first);
  ASSERT_TRUE(third.factorize(D));
  const Eigen::MatrixX3d BD = right_side(D.rows());
  EXPECT_LT(relative_residual(D, third.solve(BD), BD), 1e-12);
}

TEST(SparseLDLT, OrderingsAreTheSameWhicheverThreadsRunBeside) {
  const SparseMatrix A = system_matrix(1e-3);
  const Eigen::MatrixX3d B = right_side(A.rows());
  SparseLDLT alone(0);
  ASSERT_TRUE(alone.compute(A));
  const Eigen::MatrixX3d expected = alone.solve(B);
  detail::clear_ordering_cache();  // so that the threads order A again, side by side
  Eigen::MatrixX3d X[4];
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      SparseLDLT solver(0);
      solver.compute(A);
      X[k] = solver.solve(B);
    });
  }
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_EQ((X[k] - expected).cwiseAbs().maxCoeff(), 0.0) << k;
}

TEST(SparseLDLT, ManyColumnsAndSparseColumnsAreEigensToTheLastBit) {
  // One pass over the factor for all columns, each column with Eigen's own operations: the same
  // bits as Eigen's column-by-column solve, for any number of columns (here 5, and a column of
  // zeros but one, which Eigen's forward substitution skips through), on both orderings.
  const SparseMatrix A = system_matrix(1e-3);
  Eigen::MatrixXd B(A.rows(), 5);
  B.leftCols(3) = right_side(A.rows());
  B.col(3).setZero();
  B(17, 3) = 1;
  B.col(4) = -B.col(0);
  const Eigen::SimplicialLDLT<SparseMatrix> eigen(A);
  EXPECT_EQ((SparseLDLT(A).solve(B) - Eigen::MatrixXd(eigen.solve(B))).cwiseAbs().maxCoeff(), 0.0);
  SparseLDLT nested(0);
  ASSERT_TRUE(nested.compute(A));
  const Eigen::MatrixXd X = nested.solve(B);
  EXPECT_LT((A * X - B).norm() / B.norm(), 1e-12);
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    const Eigen::VectorXd x = nested.solve(B.col(c));
    EXPECT_LT((x - X.col(c)).norm(), 1e-13 * X.col(c).norm()) << "column " << c;
  }
}

TEST(SparseLDLT, TheSupernodalFactorIsTheSameOnOneThreadAndOnTwo) {
  // Above the threshold the factor is supernodal (Eigen's dense kernels on its blocks), and the
  // command's results must not depend on the threads it is given.
  const SparseMatrix A = system_matrix(1e-3);
  const Eigen::MatrixX3d B = right_side(A.rows());
  const int threads = omp_get_max_threads();
  Eigen::MatrixX3d X[2];
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    SparseLDLT solver(0);
    ASSERT_TRUE(solver.compute(A));
    X[k] = solver.solve(B);
  }
  omp_set_num_threads(threads);
  EXPECT_EQ((X[0] - X[1]).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SparseLDLT, TheSupernodalFactorRefusesAMatrixThatIsNotPositiveDefinite) {
  SparseMatrix A = system_matrix(1e-3);
  A.coeffRef(A.rows() / 2, A.rows() / 2) = -1;
  SparseLDLT solver(0);
  EXPECT_FALSE(solver.compute(A));
  EXPECT_NE(solver.info(), Eigen::Success);
}

TEST(SparseLDLT, TheSupernodalFactorHasTheFillOfTheEliminationTree) {
  // Its nonzeros are those of the simplicial factor in the same order (the diagonal counted):
  // the supernodes and their structures lose no entry and add none.
  const SparseMatrix A = system_matrix(1e-3);
  detail::SupernodalLLT supernodal;
  supernodal.analyze(A);
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> simplicial(A);
  EXPECT_EQ(supernodal.factor_nonzeros(),
            simplicial.matrixL().nestedExpression().nonZeros() + A.rows());
  EXPECT_LT(supernodal.supernodes(), A.rows());
  ASSERT_TRUE(supernodal.factorize(A));
  Eigen::MatrixX3d X = right_side(A.rows());
  const Eigen::MatrixX3d B = X;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Y = X;
  supernodal.solve_in_place(Y.data(), 3);
  EXPECT_LT(relative_residual(A, Y, B), 1e-12);
}

TEST(SparseLDLT, OneGraphIsOrderedOnceWhateverItsValues) {
  // The cotangent and the uniform Laplacian of one mesh have one graph (its edges): the second
  // finds the first's ordering in the cache, and factorises as it would with a fresh one.
  const Mesh m = icosphere(5);
  SparseMatrix cot = detail::cotangent_laplacian(m.V, m.F);
  SparseMatrix uniform = detail::uniform_laplacian(m.F, m.V.rows());
  for (Eigen::Index i = 0; i < cot.rows(); ++i) {
    cot.coeffRef(i, i) += 1e-3;
    uniform.coeffRef(i, i) += 1e-3;
  }
  const Eigen::MatrixX3d B = right_side(cot.rows());
  detail::clear_ordering_cache();
  const std::size_t before = detail::nested_dissection_runs();
  SparseLDLT first(0), second(0);
  ASSERT_TRUE(first.compute(cot));
  EXPECT_EQ(detail::nested_dissection_runs(), before + 1);
  ASSERT_TRUE(second.compute(uniform));
  EXPECT_EQ(detail::nested_dissection_runs(), before + 1)
      << "the uniform Laplacian was ordered again";
  const Eigen::MatrixX3d cached = second.solve(B);
  detail::clear_ordering_cache();
  SparseLDLT fresh(0);
  ASSERT_TRUE(fresh.compute(uniform));
  EXPECT_EQ(detail::nested_dissection_runs(), before + 2);
  EXPECT_EQ((fresh.solve(B) - cached).cwiseAbs().maxCoeff(), 0.0);
  // Another graph is ordered afresh.
  const Mesh other = icosphere(4);
  SparseMatrix D = detail::cotangent_laplacian(other.V, other.F);
  for (Eigen::Index i = 0; i < D.rows(); ++i) D.coeffRef(i, i) += 1e-3;
  SparseLDLT third(0);
  ASSERT_TRUE(third.compute(D));
  EXPECT_EQ(detail::nested_dissection_runs(), before + 3);
}

}  // namespace
}  // namespace spheremorph
