// The linear-solver seam (linear_solver.cpp) and the direct solver behind it (cholmod_solver.cpp): the compressed
// lower-triangle matrix, CHOLMOD's factorization with held trailing unknowns, its node-graph order, its OpenMP state.
#include "fem/linear_solver.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/SparseCholesky>
#include <array>
#include <vector>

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
  solver->factorize(K, 0);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd f = Eigen::VectorXd::Random(50);
    const Eigen::VectorXd u = solver->solve(f, 0);
    EXPECT_LT((K.multiply(u) - f).norm(), 1e-10 * f.norm());
  }
}

TEST(DirectSolver, HoldsTrailingUnknownsAtZeroFromTheSameFactor) {
  // A 2-D grid Laplacian (a fill-reducing order matters) with a shift, its last 12 unknowns trailing: the
  // solves holding the last 5 or 12 at zero are those of the leading principal submatrices.
  const int side = 12, n = side * side, trailing = 12;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const int a = i * side + j;
      D(a, a) = 4.1;
      if (i + 1 < side) D(a, a + side) = D(a + side, a) = -1;
      if (j + 1 < side) D(a, a + 1) = D(a + 1, a) = -1;
    }
  SymmetricSparseMatrix K;
  K.size = n;
  for (int c = 0; c < n; ++c) {
    K.column_start.push_back(static_cast<int>(K.row_index.size()));
    for (int r = c; r < n; ++r)
      if (D(r, c) != 0) K.row_index.push_back(r), K.value.push_back(D(r, c));
  }
  K.column_start.push_back(static_cast<int>(K.row_index.size()));
  const auto solver = make_linear_solver();
  solver->factorize(K, trailing);
  const Eigen::VectorXd f = Eigen::VectorXd::Random(n);
  EXPECT_LT((K.multiply(solver->solve(f, 0)) - f).norm(), 1e-10 * f.norm());
  for (int held : {5, trailing}) {
    const int m = n - held;
    const Eigen::VectorXd u = solver->solve(f, held);
    const Eigen::VectorXd expected = D.topLeftCorner(m, m).ldlt().solve(f.head(m));
    EXPECT_LT((u.head(m) - expected).norm(), 1e-10 * expected.norm()) << held;
    EXPECT_EQ(u.tail(held).norm(), 0.0) << held;
  }
  EXPECT_THROW(solver->solve(f, trailing + 1), std::invalid_argument);
}

// A 3-D grid of "nodes" with three coupled unknowns each, (L + 0.1 I) (x) B with L the grid's Laplacian and B a
// full SPD 3x3 block, like an elasticity stiffness; one node keeps two unknowns (a roller), the last four
// unknowns trail (one node and part of another). Large enough (> 20,000 unknowns) for the solver's own order
// of the node graph: the solves must be those of K and of its leading principal submatrices.
TEST(DirectSolver, SolvesANodeBlockedSystemLargeEnoughForTheNodeGraphOrder) {
  const int nx = 22, ny = 22, nz = 15, nodes = nx * ny * nz;
  const Eigen::Matrix3d B = (Eigen::Matrix3d() << 2.0, 0.5, 0.2, 0.5, 2.0, 0.3, 0.2, 0.3, 2.0).finished();
  const auto node = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  std::vector<Eigen::Triplet<double>> entries;
  const auto couple = [&](int a, int b, double w) {
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) entries.emplace_back(3 * a + p, 3 * b + q, w * B(p, q));
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int a = node(i, j, k);
        int degree = 0;
        for (const auto& [di, dj, dk] : {std::array{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}) {
          const int ii = i + di, jj = j + dj, kk = k + dk;
          if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny || kk >= nz) continue;
          couple(a, node(ii, jj, kk), -1.0);
          ++degree;
        }
        couple(a, a, degree + 0.1);
      }
  Eigen::SparseMatrix<double> full(3 * nodes, 3 * nodes);
  full.setFromTriplets(entries.begin(), entries.end());
  // Node 1000 loses its second unknown: keep every other row and column.
  std::vector<int> kept;
  for (int d = 0; d < 3 * nodes; ++d)
    if (d != 3 * 1000 + 1) kept.push_back(d);
  const int n = static_cast<int>(kept.size()), trailing = 4;
  Eigen::SparseMatrix<double> S(n, n);
  {
    std::vector<int> index(3 * nodes, -1);
    for (int r = 0; r < n; ++r) index[kept[r]] = r;
    std::vector<Eigen::Triplet<double>> t;
    for (int c = 0; c < full.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(full, c); it; ++it)
        if (index[it.row()] >= 0 && index[c] >= 0) t.emplace_back(index[it.row()], index[c], it.value());
    S.setFromTriplets(t.begin(), t.end());
  }
  ASSERT_GT(n, 20000);
  SymmetricSparseMatrix K;
  K.size = n;
  const Eigen::SparseMatrix<double> lower = S.triangularView<Eigen::Lower>();
  for (int c = 0; c < n; ++c) {
    K.column_start.push_back(static_cast<int>(K.row_index.size()));
    for (Eigen::SparseMatrix<double>::InnerIterator it(lower, c); it; ++it)
      K.row_index.push_back(static_cast<int>(it.row())), K.value.push_back(it.value());
  }
  K.column_start.push_back(static_cast<int>(K.row_index.size()));
  const auto solver = make_linear_solver(LinearSolverKind::direct);
  for (int held_last : {0, trailing}) {
    solver->factorize(K, held_last);
    const Eigen::VectorXd f = Eigen::VectorXd::Random(n);
    EXPECT_LT((K.multiply(solver->solve(f, 0)) - f).norm(), 1e-10 * f.norm()) << held_last;
    if (held_last == 0) continue;
    const int m = n - trailing;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> reference(S.topLeftCorner(m, m));
    const Eigen::VectorXd expected = reference.solve(f.head(m));
    const Eigen::VectorXd u = solver->solve(f, trailing);
    EXPECT_LT((u.head(m) - expected).norm(), 1e-10 * expected.norm());
    EXPECT_EQ(u.tail(trailing).norm(), 0.0);
  }
}

TEST(DirectSolver, RefusesAMatrixThatIsNotPositiveDefinite) {
  const auto solver = make_linear_solver();
  EXPECT_THROW(solver->factorize(laplacian(10, -3.0), 0), std::invalid_argument);  // eigenvalues below zero
}

// CHOLMOD's own OpenMP loops run inactive while it factorizes (cholmod_solver.cpp, SerialOpenMp); the
// process's nesting level is as it was afterwards, after a failed factorization too - else every later OpenMP
// loop of the program would run on one thread.
TEST(DirectSolver, LeavesTheOpenMpNestingLevelAsItFoundIt) {
  const int before = omp_get_max_active_levels();
  omp_set_max_active_levels(2);
  const auto solver = make_linear_solver(LinearSolverKind::direct);
  solver->factorize(laplacian(3000, 0.0), 0);
  EXPECT_EQ(omp_get_max_active_levels(), 2);
  EXPECT_THROW(solver->factorize(laplacian(10, -3.0), 0), std::invalid_argument);
  EXPECT_EQ(omp_get_max_active_levels(), 2);
  omp_set_max_active_levels(before);
}

}  // namespace
}  // namespace orthocast::fem
