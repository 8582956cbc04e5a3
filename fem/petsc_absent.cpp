// The iterative solver's place in a build without PETSc (-DORTHOCAST_PETSC=OFF): the direct solver only.
#include <stdexcept>

#include "fem/linear_solver.hpp"
#include "fem/parallel.hpp"

namespace orthocast::fem {

std::unique_ptr<LinearSolver> make_petsc_solver(const IterativeParams&) {
  throw std::runtime_error(
      "this orthocast was built without PETSc, so it has no iterative solver; install libpetsc-real3.18-dev "
      "and rebuild, or use \"solver\": \"direct\"");
}

bool have_iterative_solver() { return false; }

std::string iterative_solver_version() { return "none (built without PETSc)"; }

ParallelSession::ParallelSession(bool) {}
ParallelSession::~ParallelSession() = default;
int ParallelSession::serve_solves() const { return 0; }

}  // namespace orthocast::fem
