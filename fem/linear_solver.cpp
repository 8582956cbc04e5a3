#include "fem/linear_solver.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <stdexcept>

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

}  // namespace orthocast::fem
