// What the iterative solver's files share: PETSc's start and the ranks (petsc_session.cpp), rank 0's commands
// to the serving ranks, and the distribution of the matrix's rows over them (petsc_rows.cpp); the solver
// itself is petsc_solver.cpp. Only these files include PETSc or MPI.
#pragma once

#include <petscksp.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

#include "fem/linear_solver.hpp"

namespace orthocast::fem::petsc {

/// @throws std::runtime_error naming `what` when PETSc returned an error code.
void check(PetscErrorCode code, const char* what);
/// Starts PETSc (and MPI) once per process, options from PETSC_OPTIONS only; finalized at exit.
void initialize_petsc();
/// Finalizes PETSc (and MPI) if it was started and is not finalized yet.
void finalize_petsc();
/// This process's rank and the number of ranks in PETSC_COMM_WORLD.
int world_rank();
int world_size();

/// What rank 0 broadcasts to the serving ranks.
enum Op : long long { kSetup = 1, kSolve = 2, kRelease = 3, kQuit = 4 };
struct Command {
  long long op = 0, held = 0;
  long long max_iterations = 0, two_level = 0;
  double relative_tolerance = 0;
};
void broadcast(Command& c);

using Prolongation = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

/// One rank's rows [first, first + rows) of the full symmetric matrix (both triangles, columns sorted; rank 0
/// inserts its rows from the lower triangle it holds and leaves these empty), of the rigid-body modes and of
/// the coarse prolongation.
struct LocalRows {
  long long global_size = 0, block_size = 1, first = 0, rows = 0;
  std::vector<PetscInt> row_start, column;
  std::vector<PetscScalar> value;
  std::vector<double> modes;  // rows x 6, row-major
  // The rows of the coarse prolongation (global coarse columns) and this rank's share of its columns.
  long long coarse_global_size = 0, coarse_block_size = 1, coarse_local_size = 0;
  std::vector<PetscInt> p_row_start, p_column;
  std::vector<PetscScalar> p_value;
};

/// The leading size x size block of K - the system with K's last unknowns held at zero - read in place: K is
/// stored as its lower triangle in compressed columns (column c holds row c's entries right of the diagonal;
/// the left ones are row r's entries in the columns before r), rows sorted, so the block is each of the first
/// `size` columns cut at row `size`.
struct LeadingBlock {
  const SymmetricSparseMatrix& lower;
  int size;
  int begin(int c) const { return lower.column_start[c]; }
  int end(int c) const {
    const int b = lower.column_start[c], e = lower.column_start[c + 1];
    if (e == b || lower.row_index[e - 1] < size) return e;
    return static_cast<int>(std::lower_bound(lower.row_index.begin() + b, lower.row_index.begin() + e, size) -
                            lower.row_index.begin());
  }
  /// f(row, column, value) for every stored entry (row >= column), column by column.
  template <class F>
  void for_each_entry(const F& f) const {
    for (int c = 0; c < size; ++c)
      for (int k = begin(c), e = end(c); k < e; ++k) f(lower.row_index[k], c, lower.value[k]);
  }
};

/// Each local row's nonzeros in the columns of the rank's own rows (PETSc's diagonal block) and outside.
struct RowCounts {
  std::vector<PetscInt> inside, outside;
  explicit RowCounts(long long rows) : inside(rows, 0), outside(rows, 0) {}
  long long total() const {
    return std::accumulate(inside.begin(), inside.end(), 0LL) +
           std::accumulate(outside.begin(), outside.end(), 0LL);
  }
  void add(long long local_row, long long column, long long first, long long last) {
    ++(column >= first && column < last ? inside : outside)[local_row];
  }
};

/// Everything of rows [first, last) but the matrix's entries.
LocalRows local_rows(const UnknownGeometry& geometry, int size, int first, int last);

/// PETSc's indices (PetscInt, 32 bits in Debian's build) address one rank's nonzeros.
void check_share_fits(long long nonzeros);

/// The counts of rows a rank received, and of rows [first, last) of the block.
RowCounts row_counts(const LocalRows& L);
RowCounts row_counts(const LeadingBlock& K, long long first, long long last);

/// Rows [L.first, L.first + L.rows) of the block, for sending to the rank that owns them.
void add_matrix_rows(LocalRows& L, const LeadingBlock& K);

/// Rank 0 sends a serving rank its rows; the serving rank receives them.
void send(const LocalRows& L, int to);
LocalRows receive();

/// Rank r's rows [first, last) of `size`: whole blocks, as evenly as they go.
std::pair<int, int> row_range(long long size, long long block_size, int rank, int ranks);

/// Rows [first, last) of the block into A: row c's entries at and right of the diagonal are column c, the
/// ones left of it come from the columns before, so every row fills in ascending column order (PETSc's fast
/// path, no copy of K).
void insert_rows(Mat A, const LeadingBlock& K, int first, int last);

/// Ranks > 0: serve rank 0's requests until it sends kQuit (petsc_solver.cpp).
void serve_until_quit();

}  // namespace orthocast::fem::petsc
