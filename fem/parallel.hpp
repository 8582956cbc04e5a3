// The processes of one run. Launched by `mpirun -n N`, rank 0 runs the program as it would alone and ranks
// 1..N-1 serve the iterative solver: each holds its block of the matrix's rows and takes part in every
// Krylov iteration, preconditioner setup and solve rank 0 asks for. Meshing, assembly, stress recovery and
// all output stay on rank 0 (they are a small part of a large analysis's time and memory: the matrix and
// its multigrid hierarchy are the part that has to be spread).
#pragma once

namespace orthocast::fem {

class ParallelSession {
 public:
  /// Initializes MPI and PETSc when the process was launched by an MPI launcher (or when `always`);
  /// otherwise the iterative solver initializes them on first use, on this one process. PETSc reads its
  /// options from the PETSC_OPTIONS environment variable, never from the command line.
  explicit ParallelSession(bool always = false);
  /// Rank 0: releases the serving ranks. Every rank: finalizes PETSc and MPI if they were initialized.
  ~ParallelSession();
  ParallelSession(const ParallelSession&) = delete;
  ParallelSession& operator=(const ParallelSession&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  /// Ranks > 0: take part in rank 0's solves until it releases them; returns the process's exit code.
  int serve_solves() const;

 private:
  int rank_ = 0, ranks_ = 1;
};

/// True when this build has the iterative (PETSc) solver.
bool have_iterative_solver();

}  // namespace orthocast::fem
