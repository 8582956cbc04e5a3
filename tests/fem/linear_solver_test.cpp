// The linear-solver seam: the compressed lower-triangle matrix and the direct solver behind it.
#include "fem/linear_solver.hpp"

#include <gtest/gtest.h>

namespace orthocast::fem {
namespace {

// The 1-D Laplacian tridiag(-1, 2 + shift, -1) of size n, lower triangle.
SymmetricSparseMatrix laplacian(int n, double shift) {
  SymmetricSparseMatrix K;
  K.size = n;
  for (int c = 0; c < n; ++c) {
    K.column_start.push_back(static_cast<int>(K.row_index.size()));
    K.row_index.push_back(c), K.value.push_back(2.0 + shift);
    if (c + 1 < n) K.row_index.push_back(c + 1), K.value.push_back(-1.0);
  }
  K.column_start.push_back(static_cast<int>(K.row_index.size()));
  return K;
}

Eigen::MatrixXd dense(const SymmetricSparseMatrix& K) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.size, K.size);
  for (int c = 0; c < K.size; ++c)
    for (int i = K.column_start[c]; i < K.column_start[c + 1]; ++i)
      D(K.row_index[i], c) = D(c, K.row_index[i]) = K.value[i];
  return D;
}

TEST(SymmetricSparseMatrix, MultipliesAsTheFullMatrixAndFindsItsSlots) {
  const SymmetricSparseMatrix K = laplacian(7, 0.5);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(7, -1.0, 2.0);
  EXPECT_LT((K.multiply(x) - dense(K) * x).norm(), 1e-14);
  EXPECT_EQ(K.value[K.slot(4, 3)], -1.0);
  EXPECT_EQ(K.value[K.slot(3, 3)], 2.5);
  EXPECT_EQ(K.max_diagonal(), 2.5);
}

TEST(DirectSolver, SolvesSeveralRightHandSidesWithOneFactorization) {
  const SymmetricSparseMatrix K = laplacian(50, 0.0);
  const auto solver = make_linear_solver(LinearSolverKind::direct);
  EXPECT_EQ(solver->name(), "CHOLMOD supernodal LLT");
  solver->factorize(K);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd f = Eigen::VectorXd::Random(50);
    const Eigen::VectorXd u = solver->solve(f);
    EXPECT_LT((K.multiply(u) - f).norm(), 1e-10 * f.norm());
  }
}

TEST(DirectSolver, RefusesAMatrixThatIsNotPositiveDefinite) {
  const auto solver = make_linear_solver();
  EXPECT_THROW(solver->factorize(laplacian(10, -3.0)), std::invalid_argument);  // eigenvalues below zero
}

}  // namespace
}  // namespace orthocast::fem
