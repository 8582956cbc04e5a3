#include "fem/linear_solver.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fem/parallel.hpp"

namespace orthocast::fem {

std::size_t SymmetricSparseMatrix::slot(int row, int col) const {
  const auto begin = row_index.begin() + column_start[col], end = row_index.begin() + column_start[col + 1];
  return static_cast<std::size_t>(std::lower_bound(begin, end, row) - row_index.begin());
}

Eigen::VectorXd SymmetricSparseMatrix::multiply(const Eigen::VectorXd& x) const {
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> K(
      size, size, static_cast<int>(value.size()), column_start.data(), row_index.data(), value.data());
  return K.selfadjointView<Eigen::Lower>() * x;
}

double SymmetricSparseMatrix::max_diagonal() const {
  double d = 0;
  for (int c = 0; c < size; ++c) d = std::max(d, value[column_start[c]]);
  return d;
}

void orthonormalize_columns(Eigen::MatrixXd& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c) {
    for (Eigen::Index prior = 0; prior < c; ++prior) M.col(c) -= M.col(prior).dot(M.col(c)) * M.col(prior);
    M.col(c).normalize();
  }
}

SymmetricSparseMatrix SymmetricSparseMatrix::leading_block(int n) const {
  SymmetricSparseMatrix B;
  B.size = n;
  B.column_start.assign(1, 0);
  for (int c = 0; c < n; ++c) {  // rows are sorted: a column's rows below n come first
    for (int k = column_start[c]; k < column_start[c + 1] && row_index[k] < n; ++k) {
      B.row_index.push_back(row_index[k]);
      B.value.push_back(value[k]);
    }
    B.column_start.push_back(static_cast<int>(B.row_index.size()));
  }
  return B;
}

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind, const IterativeParams& iterative) {
  switch (kind) {
    case LinearSolverKind::direct:
      return make_cholmod_solver();
    case LinearSolverKind::iterative:
      return make_petsc_solver(iterative);
  }
  throw std::invalid_argument("unknown linear solver");
}

SolverCost predicted_cost(LinearSolverKind kind, double dofs) {
  SolverCost cost;
  switch (kind) {
    case LinearSolverKind::direct:
      // The factor dominates: 3.3 GiB at 0.78 M dofs (the bundled cast), growing as dofs^1.4 on thin walls;
      // three quarters of it factor entries of 8 bytes.
      cost.peak_memory_gib = 3.3 * std::pow(dofs / 0.78e6, 1.4);
      cost.index_range_used = 0.75 * cost.peak_memory_gib * double(1ull << 30) / 8.0 / 2.1e9;
      break;
    case LinearSolverKind::iterative:
      // Matrix, multigrid hierarchy and rank 0's assembled system all grow linearly: 3.2-3.3 GiB per M dofs
      // on two ranks at 2.4 M and 5.7 M (2.6 on one rank at 1.7 M).
      cost.peak_memory_gib = 0.5 + 3.2 * dofs / 1e6;
      break;
  }
  return cost;
}

bool linear_solver_available(LinearSolverKind kind) {
  return kind == LinearSolverKind::direct || have_iterative_solver();
}

const char* linear_solver_name(LinearSolverKind kind) {
  return kind == LinearSolverKind::direct ? "direct" : "iterative";
}

std::vector<std::pair<std::string, std::string>> library_versions() {
  return {{"Eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)},
          {"TetGen", "1.5 (Debian libtet1.5)"},
          {"direct solver", direct_solver_version()},
          {"iterative solver", iterative_solver_version()}};
}

}  // namespace orthocast::fem
