// The iterative solver: PETSc's conjugate gradients preconditioned by a two-level p-multigrid (the linear
// elements' Galerkin system solved directly) or by smoothed-aggregation multigrid (GAMG), both given the
// rigid-body near-null space, the matrix distributed by rows over the MPI ranks. Rank 0 holds the assembled
// system and inserts its own rows into PETSc straight from it; at each factorize() it sends every other rank
// its block of rows and the rigid-body modes on them, and at each solve() the right-hand side
// (fem/parallel.hpp: ranks > 0 serve these requests). The rows' distribution is petsc_rows.cpp, the
// processes' start and end petsc_session.cpp; these three are the only files that include PETSc or MPI
// (petsc_internal.hpp).
#include <petscksp.h>

#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fem/linear_solver.hpp"
#include "fem/petsc_internal.hpp"

namespace orthocast::fem {
namespace petsc {
namespace {

// One distributed system and its preconditioned Krylov solver, the same on every rank.
class System {
 public:
  // `lower`: rank 0's rows come from the lower triangle it holds (L carries no entries); the other ranks'
  // from the entries in L, released once PETSc holds them.
  // `inserted`: called on rank 0 once PETSc holds the matrix, before the preconditioner's setup.
  System(LocalRows L, const Command& c, const LeadingBlock* lower = nullptr,
         const std::function<void()>& inserted = {}) {
    try {
      build(L, c, lower, inserted);
    } catch (...) {
      destroy();
      throw;
    }
  }
  ~System() { destroy(); }
  System(const System&) = delete;
  System& operator=(const System&) = delete;

 private:
  void build(LocalRows& L, const Command& c, const LeadingBlock* lower,
             const std::function<void()>& inserted) {
    const auto rows = static_cast<PetscInt>(L.rows);
    check(MatCreate(PETSC_COMM_WORLD, &A_), "MatCreate");
    check(MatSetSizes(A_, rows, rows, static_cast<PetscInt>(L.global_size),
                      static_cast<PetscInt>(L.global_size)),
          "MatSetSizes");
    check(MatSetType(A_, MATAIJ), "MatSetType");
    check(MatSetBlockSize(A_, static_cast<PetscInt>(L.block_size)), "MatSetBlockSize");
    {
      const RowCounts n = lower ? row_counts(*lower, L.first, L.first + L.rows) : row_counts(L);
      check_share_fits(n.total());
      // The call that does not match the type (one rank: sequential) does nothing.
      check(MatSeqAIJSetPreallocation(A_, 0, n.inside.data()), "MatSeqAIJSetPreallocation");
      check(MatMPIAIJSetPreallocation(A_, 0, n.inside.data(), 0, n.outside.data()),
            "MatMPIAIJSetPreallocation");
    }
    if (lower) {
      insert_rows(A_, *lower, static_cast<int>(L.first), static_cast<int>(L.first + L.rows));
    } else {
      for (PetscInt i = 0; i < rows; ++i) {
        const PetscInt row = static_cast<PetscInt>(L.first) + i;
        check(MatSetValues(A_, 1, &row, L.row_start[i + 1] - L.row_start[i], L.column.data() + L.row_start[i],
                           L.value.data() + L.row_start[i], INSERT_VALUES),
              "MatSetValues");
      }
      std::vector<PetscInt>().swap(L.column);
      std::vector<PetscScalar>().swap(L.value);
    }
    check(MatSetOption(A_, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE), "MatSetOption");
    check(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    if (inserted) inserted();
    check(MatSetOption(A_, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
    check(MatSetOption(A_, MAT_SPD, PETSC_TRUE), "MatSetOption");

    // The rigid-body modes: smoothed aggregation builds its coarse spaces from them (GAMG's elasticity
    // setup; without them it would coarsen as for a scalar problem and converge slowly).
    Vec modes[6];
    for (Vec& v : modes) check(MatCreateVecs(A_, &v, nullptr), "MatCreateVecs");
    for (int j = 0; j < 6; ++j) {
      PetscScalar* a = nullptr;
      check(VecGetArray(modes[j], &a), "VecGetArray");
      for (PetscInt i = 0; i < rows; ++i) a[i] = L.modes[6 * i + j];
      check(VecRestoreArray(modes[j], &a), "VecRestoreArray");
    }
    MatNullSpace near_null = nullptr;
    check(MatNullSpaceCreate(PETSC_COMM_WORLD, PETSC_FALSE, 6, modes, &near_null), "MatNullSpaceCreate");
    check(MatSetNearNullSpace(A_, near_null), "MatSetNearNullSpace");
    MatNullSpaceDestroy(&near_null);
    for (Vec& v : modes) VecDestroy(&v);

    check(MatCreateVecs(A_, &x_, &b_), "MatCreateVecs");
    check(VecDuplicate(b_, &r_), "VecDuplicate");
    check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
    check(KSPSetOperators(ksp_, A_, A_), "KSPSetOperators");
    check(KSPSetType(ksp_, KSPCG), "KSPSetType");
    // The unpreconditioned residual ||f - K u|| / ||f|| (CG's recursively updated one) decides convergence:
    // the measure the direct path reports, recomputed from u after the solve (ElasticSolution).
    check(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    check(KSPSetTolerances(ksp_, c.relative_tolerance, 0.0, PETSC_DEFAULT,
                           static_cast<PetscInt>(c.max_iterations)),
          "KSPSetTolerances");
    PC pc = nullptr;
    check(KSPGetPC(ksp_, &pc), "KSPGetPC");
    if (c.two_level && L.coarse_global_size > 0)
      set_two_level(pc, L);
    else
      check(PCSetType(pc, PCGAMG), "PCSetType");
    check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");  // PETSC_OPTIONS may override any of the above
    check(KSPSetUp(ksp_), "KSPSetUp (the multigrid setup)");
    PetscInt first = 0, last = 0;
    check(MatGetOwnershipRange(A_, &first, &last), "MatGetOwnershipRange");
    rows_ = static_cast<int>(last - first);
  }
  void destroy() {
    KSPDestroy(&ksp_);
    MatDestroy(&P_);
    VecDestroy(&x_);
    VecDestroy(&b_);
    VecDestroy(&r_);
    MatDestroy(&A_);
  }

 public:
  int rows() const { return rows_; }

  // Collective: rank 0 passes the whole right-hand side and gets the whole solution; the others pass and
  // get nothing (their parts travel by MPI).
  SolveStats solve(const double* rhs, double* solution, const std::vector<int>& counts,
                   const std::vector<int>& offsets) {
    PetscScalar* b = nullptr;
    check(VecGetArray(b_, &b), "VecGetArray");
    MPI_Scatterv(rhs, counts.data(), offsets.data(), MPI_DOUBLE, b, rows_, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    check(VecRestoreArray(b_, &b), "VecRestoreArray");
    check(KSPSolve(ksp_, b_, x_), "KSPSolve");
    // The true residual b - A x (CG's recursively updated one drifts from it): the equilibrium check the
    // direct path computes from K, here from PETSc's copy, so that rank 0 need not keep its own.
    SolveStats s;
    check(MatMult(A_, x_, r_), "MatMult");
    check(VecAYPX(r_, -1.0, b_), "VecAYPX");
    check(VecNorm(r_, NORM_2, &s.true_residual_norm), "VecNorm");
    const PetscScalar* x = nullptr;
    check(VecGetArrayRead(x_, &x), "VecGetArrayRead");
    MPI_Gatherv(x, rows_, MPI_DOUBLE, solution, counts.data(), offsets.data(), MPI_DOUBLE, 0,
                PETSC_COMM_WORLD);
    check(VecRestoreArrayRead(x_, &x), "VecRestoreArrayRead");
    PetscInt iterations = 0;
    KSPGetIterationNumber(ksp_, &iterations);
    KSPGetResidualNorm(ksp_, &s.residual_norm);
    s.iterations = static_cast<int>(iterations);
    s.ranks = world_size();
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    check(KSPGetConvergedReason(ksp_, &reason), "KSPGetConvergedReason");
    reason_ = reason;
    return s;
  }
  KSPConvergedReason reason() const { return reason_; }

  // Why the preconditioner failed (and, for the two-level one, its coarse solve), for the error message.
  std::string preconditioner_failure() const {
    PC pc = nullptr;
    PCFailedReason why = PC_NOERROR;
    KSPGetPC(ksp_, &pc);
    PCGetFailedReasonRank(pc, &why);
    std::string text = PCFailedReasons[why];
    if (P_) {
      KSP coarse = nullptr;
      PC coarse_pc = nullptr;
      PCFailedReason coarse_why = PC_NOERROR;
      if (PCMGGetCoarseSolve(pc, &coarse) == 0 && KSPGetPC(coarse, &coarse_pc) == 0 &&
          PCGetFailedReasonRank(coarse_pc, &coarse_why) == 0 && coarse_why != PC_NOERROR)
        text += std::string(", coarse solve ") + PCFailedReasons[coarse_why];
    }
    return text;
  }

 private:
  // p-multigrid: the quadratic system smoothed by Chebyshev-Jacobi, the linear elements' Galerkin system
  // P^T K P solved exactly (MUMPS Cholesky) as the coarse correction.
  void set_two_level(PC pc, const LocalRows& L) {
    check(MatCreate(PETSC_COMM_WORLD, &P_), "MatCreate");
    check(MatSetSizes(P_, static_cast<PetscInt>(L.rows), static_cast<PetscInt>(L.coarse_local_size),
                      static_cast<PetscInt>(L.global_size), static_cast<PetscInt>(L.coarse_global_size)),
          "MatSetSizes");
    check(MatSetType(P_, MATAIJ), "MatSetType");
    check(MatSeqAIJSetPreallocationCSR(P_, L.p_row_start.data(), L.p_column.data(), L.p_value.data()),
          "MatSeqAIJSetPreallocationCSR");
    check(MatMPIAIJSetPreallocationCSR(P_, L.p_row_start.data(), L.p_column.data(), L.p_value.data()),
          "MatMPIAIJSetPreallocationCSR");
    check(PCSetType(pc, PCMG), "PCSetType");
    check(PCMGSetLevels(pc, 2, nullptr), "PCMGSetLevels");
    check(PCMGSetType(pc, PC_MG_MULTIPLICATIVE), "PCMGSetType");
    check(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH), "PCMGSetGalerkin");
    check(PCMGSetInterpolation(pc, 1, P_), "PCMGSetInterpolation");
    KSP smoother = nullptr, coarse = nullptr;
    check(PCMGGetSmoother(pc, 1, &smoother), "PCMGGetSmoother");
    check(KSPSetType(smoother, KSPCHEBYSHEV), "KSPSetType");
    check(KSPChebyshevEstEigSet(smoother, 0, 0.1, 0, 1.1), "KSPChebyshevEstEigSet");
    check(KSPSetTolerances(smoother, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, 3), "KSPSetTolerances");
    PC smoother_pc = nullptr;
    check(KSPGetPC(smoother, &smoother_pc), "KSPGetPC");
    check(PCSetType(smoother_pc, PCJACOBI), "PCSetType");
    check(PCMGGetCoarseSolve(pc, &coarse), "PCMGGetCoarseSolve");
    check(KSPSetType(coarse, KSPPREONLY), "KSPSetType");
    PC coarse_pc = nullptr;
    check(KSPGetPC(coarse, &coarse_pc), "KSPGetPC");
    check(PCSetType(coarse_pc, PCCHOLESKY), "PCSetType");
    check(PCFactorSetMatSolverType(coarse_pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
  }

  Mat A_ = nullptr, P_ = nullptr;
  KSP ksp_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, r_ = nullptr;
  int rows_ = 0;
  KSPConvergedReason reason_ = KSP_CONVERGED_ITERATING;
};

// The serving ranks' side of one request (the same objects as rank 0's, without the data rank 0 holds).
void serve(const Command& c, std::map<long long, std::unique_ptr<System>>& systems) {
  if (c.op == kSetup) {
    systems[c.held] = std::make_unique<System>(receive(), c);
  } else if (c.op == kSolve) {
    systems.at(c.held)->solve(nullptr, nullptr, {}, {});
  } else if (c.op == kRelease) {
    systems.clear();
  }
}

// The prolongation's leading n rows without the coarse unknowns none of them uses (a zero column would make
// the coarse system singular). A held vertex whose free mid-edge neighbours use its column keeps it: the
// coarse space is then slightly larger than the held case's own linear elements, still positive definite.
Prolongation leading_prolongation(const Prolongation& P, int n) {
  if (P.cols() == 0) return Prolongation(n, 0);  // linear elements: no coarse space
  std::vector<int> column(P.cols(), -1);
  int used = 0;
  for (int i = 0; i < n; ++i)
    for (Prolongation::InnerIterator it(P, i); it; ++it)
      if (column[it.col()] < 0) column[it.col()] = 0;
  for (int& c : column)
    if (c == 0) c = used++;
  std::vector<Eigen::Triplet<double, int>> entries;
  for (int i = 0; i < n; ++i)
    for (Prolongation::InnerIterator it(P, i); it; ++it)
      entries.emplace_back(i, column[it.col()], it.value());
  Prolongation Q(n, used);
  Q.setFromTriplets(entries.begin(), entries.end());
  return Q;
}

class PetscSolver final : public LinearSolver {
 public:
  explicit PetscSolver(const IterativeParams& params) : params_(params) {
    if (!(params.relative_tolerance > 0 && params.relative_tolerance < 1) || params.max_iterations < 1)
      throw std::invalid_argument(
          "the iterative solver needs 0 < relative_tolerance < 1 and max_iterations >= 1");
    initialize_petsc();
    if (world_rank() != 0) throw std::logic_error("the iterative solver is driven from rank 0");
  }
  ~PetscSolver() override { release(); }
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  std::string name() const override {
    const bool two_level =
        params_.preconditioner == Preconditioner::two_level && geometry_.coarse_prolongation.cols() > 0;
    return std::string("PETSc CG + ") +
           (two_level ? "two-level p-multigrid (Chebyshev-Jacobi, MUMPS on the linear elements)" : "GAMG") +
           " (" + std::to_string(world_size()) + (world_size() == 1 ? " rank)" : " ranks)");
  }

  bool needs_unknown_geometry() const override { return true; }
  void set_unknown_geometry(UnknownGeometry geometry) override { geometry_ = std::move(geometry); }

  void factorize(const SymmetricSparseMatrix& K, int trailing) override {
    owned_ = SymmetricSparseMatrix{};
    start(K, trailing);
    setup(LeadingBlock{K, K.size}, geometry_, 0);
  }

  void factorize_owning(SymmetricSparseMatrix K, int trailing) override {
    owned_ = std::move(K);
    start(owned_, trailing);
    // Without held levels nothing reads K again once PETSc has its copy: it goes before the multigrid
    // setup (the PtAP product and the coarse factor, where memory peaks).
    std::function<void()> release_K;
    if (trailing == 0) release_K = [this] { owned_ = SymmetricSparseMatrix{}, K_ = nullptr; };
    setup(LeadingBlock{owned_, owned_.size}, geometry_, 0, release_K);
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs, int held) const override {
    if (held < 0 || held > trailing_) throw std::invalid_argument("held unknowns beyond the trailing ones");
    if (!K_ && !systems_.count(held)) throw std::logic_error("solve() before factorize()");
    const int n = size_ - held;
    if (!systems_.count(held)) {
      // A case with more supports: the leading block is its own system (a Krylov method has no factor
      // whose leading block could be reused); its modes are the leading rows of the modes. One system at a
      // time (the cases come in order of their held unknowns, each level once): the previous is released
      // first, so that memory holds one copy of the matrix beside K.
      release();
      if (held == 0) {
        setup(LeadingBlock{*K_, n}, geometry_, held);
      } else {
        UnknownGeometry g;
        g.rigid_body_modes = geometry_.rigid_body_modes.topRows(n);
        orthonormalize_columns(g.rigid_body_modes);  // the leading rows of orthonormal columns are not
        g.block_size = n % 3 == 0 ? geometry_.block_size : 1;
        g.coarse_prolongation = leading_prolongation(geometry_.coarse_prolongation, n);
        g.coarse_block_size = g.coarse_prolongation.cols() % 3 == 0 ? geometry_.coarse_block_size : 1;
        setup(LeadingBlock{*K_, n}, g, held);
      }
    }
    Eigen::VectorXd u = Eigen::VectorXd::Zero(size_);
    on_every_rank([&] {
      Command c = command(kSolve, held);
      if (world_size() > 1) broadcast(c);
      const Layout& layout = layouts_.at(held);
      last_ = systems_.at(held)->solve(rhs.data(), u.data(), layout.counts, layout.offsets);
    });
    const KSPConvergedReason reason = systems_.at(held)->reason();
    if (reason == KSP_DIVERGED_INDEFINITE_PC || reason == KSP_DIVERGED_INDEFINITE_MAT)
      throw std::invalid_argument("the stiffness matrix is not positive definite (too few constraints)");
    if (reason < 0) {
      std::ostringstream why;
      why.precision(3);
      why << "the iterative solver did not converge (" << KSPConvergedReasons[reason];
      if (reason == KSP_DIVERGED_PC_FAILED) why << ": " << systems_.at(held)->preconditioner_failure();
      why << " after " << last_.iterations << " iterations, residual norm " << last_.residual_norm << "); ";
      if (reason == KSP_DIVERGED_PC_FAILED)  // a factor that failed: more iterations cannot help
        why << "give MUMPS more workspace (PETSC_OPTIONS=\"-mg_coarse_mat_mumps_icntl_14 200\") or use "
               "\"solver\": \"direct\"";
      else
        why << "raise the load case's solver_max_iterations or use \"solver\": \"direct\"";
      throw std::runtime_error(why.str());
    }
    u.tail(held).setZero();
    return u;
  }

  SolveStats last_solve() const override { return last_; }
  bool keeps_its_own_matrix() const override { return true; }

 private:
  struct Layout {
    std::vector<int> counts, offsets;
  };

  Command command(Op op, int held) const {
    Command c;
    c.op = op;
    c.held = held;
    c.max_iterations = params_.max_iterations;
    c.relative_tolerance = params_.relative_tolerance;
    c.two_level = params_.preconditioner == Preconditioner::two_level;
    return c;
  }

  // With several ranks, a setup or solve that fails on rank 0 after the request went out would leave the
  // others waiting in a receive or a collective: the whole job stops instead (one line, exit 3).
  template <class Collective>
  static void on_every_rank(const Collective& collective) {
    if (world_size() == 1) return collective();
    try {
      collective();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "\northocast: failed: %s\n", e.what());
      MPI_Abort(PETSC_COMM_WORLD, 3);
    }
  }

  // factorize()'s first steps: the previous systems go, K and its size are noted.
  void start(const SymmetricSparseMatrix& K, int trailing) {
    release();
    if (geometry_.rigid_body_modes.rows() != K.size || geometry_.rigid_body_modes.cols() != 6)
      throw std::logic_error(
          "the iterative solver needs the unknowns' rigid-body modes (set_unknown_geometry)");
    K_ = &K;
    size_ = K.size;
    trailing_ = trailing;
  }

  void setup(const LeadingBlock& K, const UnknownGeometry& g, int held,
             const std::function<void()>& inserted = {}) const {
    on_every_rank([&] { setup_on_every_rank(K, g, held, inserted); });
  }

  void setup_on_every_rank(const LeadingBlock& K, const UnknownGeometry& g, int held,
                           const std::function<void()>& inserted) const {
    const int ranks = world_size();
    Command c = command(kSetup, held);
    if (ranks > 1) broadcast(c);
    // The other ranks' rows first, each built, sent and released in turn: rank 0 never holds a second
    // copy of the matrix beside K and PETSc's share of it.
    Layout layout{std::vector<int>(ranks), std::vector<int>(ranks)};
    LocalRows own;
    const long long coarse = g.coarse_prolongation.cols(), cbs = g.coarse_block_size;
    for (int r = ranks - 1; r >= 0; --r) {
      const auto [first, last] = row_range(K.size, g.block_size, r, ranks);
      layout.offsets[r] = first;
      layout.counts[r] = last - first;
      const auto [coarse_first, coarse_last] = row_range(coarse, cbs, r, ranks);
      LocalRows L = local_rows(g, K.size, first, last);
      L.coarse_local_size = coarse_last - coarse_first;
      if (r > 0) {
        add_matrix_rows(L, K);
        send(L, r);
      } else {
        own = std::move(L);
      }
    }
    systems_[held] = std::make_unique<System>(std::move(own), c, &K, inserted);
    layouts_[held] = std::move(layout);
  }

  void release() const {
    if (systems_.empty()) return;
    Command c = command(kRelease, 0);
    if (world_size() > 1) broadcast(c);
    systems_.clear();
    layouts_.clear();
  }

  IterativeParams params_;
  UnknownGeometry geometry_;
  SymmetricSparseMatrix owned_;               // K when given by factorize_owning() and still needed
  const SymmetricSparseMatrix* K_ = nullptr;  // read again only to set up a system with held unknowns
  int size_ = 0, trailing_ = 0;
  mutable std::map<long long, std::unique_ptr<System>> systems_;
  mutable std::map<long long, Layout> layouts_;
  mutable SolveStats last_;
};

}  // namespace

void serve_until_quit() {
  std::map<long long, std::unique_ptr<System>> systems;
  for (;;) {
    Command c;
    broadcast(c);
    if (c.op == kQuit) return;
    serve(c, systems);
  }
}

}  // namespace petsc

std::unique_ptr<LinearSolver> make_petsc_solver(const IterativeParams& params) {
  return std::make_unique<petsc::PetscSolver>(params);
}

bool have_iterative_solver() { return true; }

}  // namespace orthocast::fem
