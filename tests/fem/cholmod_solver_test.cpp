// The direct solver (CHOLMOD): it names its version, solves a small SPD system exactly, refuses a matrix that
// is not positive definite (a mesh with too few supports) and a trailing block out of range, naming the fix.
#include <gtest/gtest.h>

#include <regex>

#include "expect_error.hpp"
#include "fem/linear_solver.hpp"

namespace orthocast::fem {
namespace {

// The lower triangle of [[4, 1, 0], [1, 3, 1], [0, 1, d]] in compressed columns.
SymmetricSparseMatrix small(double d) {
  SymmetricSparseMatrix K;
  K.size = 3;
  K.column_start = {0, 2, 4, 5};
  K.row_index = {0, 1, 1, 2, 2};
  K.value = {4, 1, 3, 1, d};
  return K;
}

TEST(CholmodSolver, NamesItsVersionAndSolvesExactly) {
  EXPECT_TRUE(std::regex_match(direct_solver_version(), std::regex(R"(CHOLMOD \d+\.\d+\.\d+)")))
      << direct_solver_version();
  const auto solver = make_cholmod_solver();
  const SymmetricSparseMatrix K = small(2);
  solver->factorize(K, 0);
  const Eigen::Vector3d u(1, -2, 3), f = K.multiply(u);
  EXPECT_LT((solver->solve(f, 0) - u).norm(), 1e-12);
}

TEST(CholmodSolver, RefusesAMatrixThatIsNotPositiveDefinite) {
  const auto solver = make_cholmod_solver();
  test::expect_invalid([&] { solver->factorize(small(-5), 0); }, "not positive");
  test::expect_invalid([&] { solver->factorize(small(2), 4); }, "trailing block out of range");
}

}  // namespace
}  // namespace orthocast::fem
