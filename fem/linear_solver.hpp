// The seam between assembly and the linear algebra: the reduced stiffness system K u = f and the solvers
// that can take it. A new solver (an iterative one, a distributed one) is one new file implementing
// LinearSolver and one line in make_linear_solver.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace orthocast::fem {

/// A system the solver cannot hold (CHOLMOD: a factor beyond its 2^31 entries, or out of memory).
struct SystemTooLarge : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A symmetric matrix stored as its lower triangle in compressed columns (the layout CHOLMOD and Eigen's
/// SparseMatrix<ColMajor> use): column c holds rows row_index[column_start[c] .. column_start[c+1]),
/// sorted, the diagonal first.
struct SymmetricSparseMatrix {
  int size = 0;
  std::vector<int> column_start;  ///< size + 1 offsets
  std::vector<int> row_index;
  std::vector<double> value;

  /// Position of entry (row, col) in `value`; @pre row >= col and the entry is in the pattern.
  std::size_t slot(int row, int col) const;
  /// y = K x with the full symmetric matrix.
  Eigen::VectorXd multiply(const Eigen::VectorXd& x) const;
  double max_diagonal() const;
  /// The leading n x n block (the system without the last size - n unknowns).
  SymmetricSparseMatrix leading_block(int n) const;
};

/// Solves K u = f for a symmetric positive definite K: factorize once, then solve for as many right-hand
/// sides as needed - also for the systems with some of K's last unknowns held at zero. Why: load cases that
/// differ only by more fixed dofs (the paper's case fixes both rims, a bending case only one) share one
/// factor when those dofs are eliminated last: the leading block of a Cholesky factor is the factor of the
/// leading principal submatrix, so  P K Pᵀ = [L₁₁ 0; L₂₁ L₂₂] [..]ᵀ  gives K₁₁ = L₁₁ L₁₁ᵀ for free.

/// What an iterative solver needs beyond K to precondition elasticity: the rigid-body motions restricted to
/// the unknowns (size x 6: three translations, three rotations about the centroid; the near-null space
/// algebraic multigrid builds its coarse spaces from) and whether the unknowns come in whole nodes (3: ux,
/// uy, uz of one node at 3j, 3j+1, 3j+2) or not (1: a roller eliminated one component). A direct solver
/// ignores it.
/// For quadratic elements also the coarse space of the linear ones on the same vertices: the prolongation
/// (size x coarse unknowns) that interpolates a vertex field to every node (a mid-edge node takes the mean of
/// its edge's two vertices; fixed vertex dofs have no column), for the two-level preconditioner.
/// Modified Gram-Schmidt on the columns of M, in place (the near-null space multigrid takes orthonormal).
void orthonormalize_columns(Eigen::MatrixXd& M);

struct UnknownGeometry {
  Eigen::MatrixXd rigid_body_modes;
  int block_size = 1;
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> coarse_prolongation;  ///< 0 columns: none
  int coarse_block_size = 1;
};

/// How the last solve went: for reports.
struct SolveStats {
  int iterations = 0;  ///< Krylov iterations (0 for a direct solve)
  double residual_norm =
      0;  ///< ||f - K u|| as the iteration last updated it (absolute; 0 for a direct solve)
  /// ||f - K u|| recomputed from the solution with the solver's own copy of K (absolute; -1: not computed,
  /// a direct solver keeps only its factor).
  double true_residual_norm = -1;
  int ranks = 1;  ///< processes that shared the solve
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// For reports, e.g. "CHOLMOD supernodal LLT".
  virtual std::string name() const = 0;
  /// Factorizes K, its last `trailing` unknowns eliminated last and in their own order (a fill-reducing
  /// order for the others), so that solve() can hold any number of them at zero.
  /// @throws std::invalid_argument if K is not positive definite (too few constraints, a loose piece);
  ///         std::runtime_error if the system does not fit the solver (naming its size and the fix).
  virtual void factorize(const SymmetricSparseMatrix& K, int trailing) = 0;
  /// The solution of K u = rhs, or with held > 0 of the system without K's last `held` unknowns (those
  /// entries of u are zero, of rhs ignored). @pre factorize() succeeded; 0 <= held <= its trailing.
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& rhs, int held) const = 0;
  /// Whether factorize() needs set_unknown_geometry() first (the assembly computes it only then).
  virtual bool needs_unknown_geometry() const { return false; }
  virtual void set_unknown_geometry(UnknownGeometry) {}
  virtual SolveStats last_solve() const { return {}; }
  /// True when factorize() leaves the solver its own copy of K (the iterative one: PETSc's distributed
  /// matrix). Such a solver is given K by factorize_owning() (it keeps K itself only while a held level
  /// will need it), and last_solve() carries true_residual_norm. Why: on the iterative path the caller's K is
  /// a second copy of the matrix (a fifth of the peak memory); a direct solver keeps only its factor, and the
  /// caller checks the residual with K.
  virtual bool keeps_its_own_matrix() const { return false; }
  /// factorize() taking K: a solver that keeps_its_own_matrix() releases K once its copy is made (before its
  /// preconditioner's setup, where memory peaks) unless a held level will need it (trailing > 0).
  virtual void factorize_owning(SymmetricSparseMatrix K, int trailing) { factorize(K, trailing); }
};

enum class LinearSolverKind {
  direct,     ///< sparse Cholesky (CHOLMOD supernodal on the optimized BLAS)
  iterative,  ///< conjugate gradients, multigrid-preconditioned (PETSc), on every MPI rank
};

/// The iterative solver's preconditioner. two_level: Chebyshev-Jacobi smoothing of the quadratic
/// elements' system and a direct (MUMPS) solve of its Galerkin projection on the linear elements of the same
/// vertices - p-multigrid, robust on thin walls, where aggregation multigrid needs hundreds of iterations;
/// gamg: smoothed aggregation from the rigid-body modes (also for linear elements, which have no coarser
/// element space).
enum class Preconditioner { two_level, gamg };

/// The iterative solver's stopping rule and budget.
struct IterativeParams {
  Preconditioner preconditioner = Preconditioner::two_level;
  /// Stop when the residual ||f - K u|| has fallen below this fraction of ||f||: 1e-10 keeps displacements
  /// and stresses within 1e-7 of the direct solution on our meshes (tests/fem/petsc_solver_test.cpp;
  /// 1e-12 on the bundled cast, validation/README.md).
  double relative_tolerance = 1e-10;
  int max_iterations = 3000;
};

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind = LinearSolverKind::direct,
                                                 const IterativeParams& iterative = {});

/// What a solver predicts a problem of `dofs` unknowns costs it, before any mesh exists: each solver's own model,
/// fitted on this project's casts (validation/README.md, "The size estimate before meshing"); good to about a
/// factor of two either way.
struct SolverCost {
  double peak_memory_gib = 0;  ///< the whole analysis with this solver, all MPI ranks together
  /// The share of the solver's own index range it uses (CHOLMOD's int interface: 2^31 factor entries); 0 where
  /// the solver has no such limit.
  double index_range_used = 0;
};
SolverCost predicted_cost(LinearSolverKind kind, double dofs);

/// Whether this build has the solver (the iterative one needs PETSc).
bool linear_solver_available(LinearSolverKind kind);

/// Its name in configs and messages: "direct", "iterative".
const char* linear_solver_name(LinearSolverKind kind);

/// The implementations (one file each; make_linear_solver picks one).
std::unique_ptr<LinearSolver> make_cholmod_solver();
/// @throws std::runtime_error when this build has no PETSc (naming the fix).
std::unique_ptr<LinearSolver> make_petsc_solver(const IterativeParams& params);
/// The versions of the direct solver's and the iterative solver's libraries ("none" without PETSc), e.g.
/// "CHOLMOD 3.0.14", "PETSc 3.18.4".
std::string direct_solver_version();
std::string iterative_solver_version();
/// (library, version) of every library fem/ computes with: Eigen, TetGen, the solvers'.
std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace orthocast::fem
