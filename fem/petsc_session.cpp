// The processes of one run (fem/parallel.hpp): PETSc's and MPI's start and end, the ranks, and rank 0's
// commands to the serving ranks.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fem/parallel.hpp"
#include "fem/petsc_internal.hpp"

namespace orthocast::fem {
namespace petsc {

void check(PetscErrorCode code, const char* what) {
  if (code != 0)
    throw std::runtime_error(std::string("the iterative solver failed in ") + what + " (PETSc error " +
                             std::to_string(static_cast<int>(code)) + ")");
}

void finalize_petsc() {
  PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
  PetscInitialized(&initialized);
  PetscFinalized(&finalized);
  if (initialized && !finalized) PetscFinalize();
}

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  return size;
}

void initialize_petsc() {
  PetscBool initialized = PETSC_FALSE;
  check(PetscInitialized(&initialized), "PetscInitialized");
  if (initialized) return;
  // Options come from the PETSC_OPTIONS environment variable only (the command line is CLI11's).
  check(PetscInitializeNoArguments(), "PetscInitialize");
  // Errors come back as codes and are reported as one-line exceptions, not as PETSc's traceback.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  // The two-level preconditioner's Galerkin product P^T K P on several ranks: the default ("scalable")
  // algorithm keeps K P for a later numeric reuse that never comes (every system is set up once); the
  // "allatonce" one forms P^T K P without it: 9 % less peak memory at 0.77 M dofs on two ranks, same
  // time (validation/README.md). The sequential product has no such variant; PETSC_OPTIONS still wins.
  PetscBool chosen = PETSC_FALSE;
  check(PetscOptionsHasName(nullptr, nullptr, "-matptap_via", &chosen), "PetscOptionsHasName");
  if (!chosen && world_size() > 1)
    check(PetscOptionsSetValue(nullptr, "-matptap_via", "allatonce"), "PetscOptionsSetValue");
  // MUMPS factors the coarse system in a workspace sized from its analysis plus ICNTL(14) percent (20 by
  // default); the symmetric-indefinite pivoting PETSc asks for can outgrow that (INFOG(1) = -9, "coarse
  // solve FACTOR_OUTMEMORY" at 2.97 M dofs on the bundled cast). Twice the estimate costs little resident
  // memory (the unused part of the workspace is never touched); PETSC_OPTIONS still wins.
  check(PetscOptionsHasName(nullptr, nullptr, "-mg_coarse_mat_mumps_icntl_14", &chosen),
        "PetscOptionsHasName");
  if (!chosen)
    check(PetscOptionsSetValue(nullptr, "-mg_coarse_mat_mumps_icntl_14", "100"), "PetscOptionsSetValue");
  std::atexit(finalize_petsc);
}

void broadcast(Command& c) {
  MPI_Bcast(&c, static_cast<int>(sizeof(Command)), MPI_BYTE, 0, PETSC_COMM_WORLD);
}

}  // namespace petsc

namespace {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

using petsc::broadcast;
using petsc::Command;
using petsc::finalize_petsc;
using petsc::initialize_petsc;
using petsc::kQuit;
using petsc::world_rank;
using petsc::world_size;

ParallelSession::ParallelSession(bool always) {
  if (!always && !launched_by_mpi()) return;
  initialize_petsc();
  rank_ = world_rank();
  ranks_ = world_size();
}

ParallelSession::~ParallelSession() {
  PetscBool initialized = PETSC_FALSE;
  PetscInitialized(&initialized);
  if (initialized && rank_ == 0 && world_size() > 1) {
    Command c;
    c.op = kQuit;
    broadcast(c);
  }
  finalize_petsc();
}

int ParallelSession::serve_solves() const {
  try {
    petsc::serve_until_quit();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orthocast: rank %d: %s\n", rank_, e.what());
    MPI_Abort(PETSC_COMM_WORLD, 4);
    return 4;
  }
}

std::string iterative_solver_version() {
  return "PETSc " + std::to_string(PETSC_VERSION_MAJOR) + "." + std::to_string(PETSC_VERSION_MINOR) + "." +
         std::to_string(PETSC_VERSION_SUBMINOR);
}

}  // namespace orthocast::fem
