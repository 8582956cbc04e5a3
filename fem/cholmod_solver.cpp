// The direct solver: CHOLMOD's supernodal Cholesky through Eigen. The only file that includes CHOLMOD.
#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <stdexcept>

#include "fem/linear_solver.hpp"

namespace orthocast::fem {

namespace {

using EigenSparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

Eigen::Map<const EigenSparse> as_eigen(const SymmetricSparseMatrix& K) {
  return {K.size,        K.size, static_cast<int>(K.value.size()), K.column_start.data(), K.row_index.data(),
          K.value.data()};
}

class CholmodSolver final : public LinearSolver {
 public:
  std::string name() const override { return "CHOLMOD supernodal LLT"; }

  void factorize(const SymmetricSparseMatrix& K) override {
    const auto A = as_eigen(K);
    cholesky_.cholmod().print = 0;  // its errors are reported below, in one line
    cholesky_.analyzePattern(A);
    // CHOLMOD's int interface refuses factors with more than 2^31 entries ("problem too large") and leaves no
    // factor, which Eigen's factorize() would then dereference: stop here with the reason instead.
    if (cholesky_.cholmod().status != CHOLMOD_OK)
      throw std::runtime_error(
          "the system (" + std::to_string(K.size) + " free dofs) is too large for the direct solver " +
          (cholesky_.cholmod().status == CHOLMOD_OUT_OF_MEMORY ? "(out of memory)" : "(factor too large)") +
          "; use a larger mesh.max_edge_mm or coarser mesh.local sizes");
    cholesky_.factorize(A);
    if (cholesky_.info() != Eigen::Success)
      throw std::invalid_argument(
          "too few constraints or a disconnected mesh: the stiffness matrix is not positive "
          "definite; fix every separate piece of the solid");
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const override { return cholesky_.solve(rhs); }

 private:
  Eigen::CholmodSupernodalLLT<EigenSparse, Eigen::Lower> cholesky_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver() { return std::make_unique<CholmodSolver>(); }

}  // namespace orthocast::fem
