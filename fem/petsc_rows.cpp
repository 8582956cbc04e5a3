// The distribution of the stiffness matrix's rows over the MPI ranks: which rows each rank owns, the rows
// rank 0 sends each serving rank (with the rigid-body modes and the coarse prolongation on them), and rank
// 0's own rows inserted into PETSc straight from the lower triangle it holds.
#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "fem/petsc_internal.hpp"

namespace orthocast::fem::petsc {

// Everything of rows [first, last) but the matrix's entries.
LocalRows local_rows(const UnknownGeometry& geometry, int size, int first, int last) {
  LocalRows L;
  L.global_size = size;
  L.block_size = geometry.block_size;
  L.first = first;
  L.rows = last - first;
  L.modes.resize(static_cast<std::size_t>(L.rows) * 6);
  for (int i = 0; i < L.rows; ++i)
    for (int j = 0; j < 6; ++j) L.modes[6 * i + j] = geometry.rigid_body_modes(first + i, j);
  const auto& P = geometry.coarse_prolongation;
  L.coarse_global_size = P.cols();
  L.coarse_block_size = geometry.coarse_block_size;
  L.p_row_start.push_back(0);
  for (int i = first; i < last && P.cols() > 0; ++i) {
    for (Prolongation::InnerIterator it(P, i); it; ++it)
      L.p_column.push_back(it.col()), L.p_value.push_back(it.value());
    L.p_row_start.push_back(static_cast<PetscInt>(L.p_column.size()));
  }
  return L;
}

// PETSc's indices (PetscInt, 32 bits in Debian's build) address one rank's nonzeros.
void check_share_fits(long long nonzeros) {
  if (nonzeros > static_cast<long long>(PETSC_MAX_INT))
    throw SystemTooLarge("one MPI rank's share of the stiffness matrix (" + std::to_string(nonzeros) +
                         " nonzeros) is beyond PETSc's 32-bit indices; run on more ranks (mpirun -n N)");
}

RowCounts row_counts(const LocalRows& L) {
  RowCounts n(L.rows);
  for (long long i = 0; i < L.rows; ++i)
    for (PetscInt k = L.row_start[i]; k < L.row_start[i + 1]; ++k)
      n.add(i, L.column[k], L.first, L.first + L.rows);
  return n;
}

RowCounts row_counts(const LeadingBlock& K, long long first, long long last) {
  RowCounts n(last - first);
  K.for_each_entry([&](int r, int c, double) {
    if (r >= first && r < last) n.add(r - first, c, first, last);
    if (r != c && c >= first && c < last) n.add(c - first, r, first, last);
  });
  return n;
}

// Rows [L.first, L.first + L.rows) of the block, for sending to the rank that owns them.
void add_matrix_rows(LocalRows& L, const LeadingBlock& K) {
  const long long first = L.first, last = L.first + L.rows;
  const RowCounts n = row_counts(K, first, last);
  check_share_fits(n.total());
  L.row_start.assign(L.rows + 1, 0);
  for (long long i = 0; i < L.rows; ++i) L.row_start[i + 1] = L.row_start[i] + n.inside[i] + n.outside[i];
  L.column.resize(L.row_start[L.rows]);
  L.value.resize(L.row_start[L.rows]);
  std::vector<PetscInt> next(L.row_start.begin(), L.row_start.end() - 1);
  // Columns ascend in each row: row r gets (r, c < r) in column order, then its diagonal and the
  // entries right of it from column r, in row order.
  K.for_each_entry([&](int r, int c, double v) {
    if (r >= first && r < last) L.column[next[r - first]] = c, L.value[next[r - first]++] = v;
    if (r != c && c >= first && c < last) L.column[next[c - first]] = r, L.value[next[c - first]++] = v;
  });
}

void send(const LocalRows& L, int to) {
  long long header[9] = {L.global_size,
                         L.block_size,
                         L.rows,
                         static_cast<long long>(L.column.size()),
                         L.coarse_global_size,
                         L.coarse_block_size,
                         L.coarse_local_size,
                         static_cast<long long>(L.p_column.size()),
                         L.first};
  MPI_Send(header, 9, MPI_LONG_LONG, to, 0, PETSC_COMM_WORLD);
  const auto send_from = [to](const auto& v, MPI_Datatype type, int tag) {
    MPI_Send(v.data(), static_cast<int>(v.size()), type, to, tag, PETSC_COMM_WORLD);
  };
  send_from(L.row_start, MPIU_INT, 1);
  send_from(L.column, MPIU_INT, 2);
  send_from(L.value, MPIU_SCALAR, 3);
  send_from(L.modes, MPI_DOUBLE, 4);
  send_from(L.p_row_start, MPIU_INT, 5);
  send_from(L.p_column, MPIU_INT, 6);
  send_from(L.p_value, MPIU_SCALAR, 7);
}

LocalRows receive() {
  LocalRows L;
  long long header[9];
  MPI_Recv(header, 9, MPI_LONG_LONG, 0, 0, PETSC_COMM_WORLD, MPI_STATUS_IGNORE);
  L.global_size = header[0], L.block_size = header[1], L.rows = header[2], L.first = header[8];
  L.coarse_global_size = header[4], L.coarse_block_size = header[5], L.coarse_local_size = header[6];
  L.p_row_start.resize(header[4] > 0 ? header[2] + 1 : 1);
  L.p_column.resize(header[7]);
  L.p_value.resize(header[7]);
  L.row_start.resize(header[2] + 1);
  L.column.resize(header[3]);
  L.value.resize(header[3]);
  L.modes.resize(header[2] * 6);
  const auto receive_into = [](auto& v, MPI_Datatype type, int tag) {
    MPI_Recv(v.data(), static_cast<int>(v.size()), type, 0, tag, PETSC_COMM_WORLD, MPI_STATUS_IGNORE);
  };
  receive_into(L.row_start, MPIU_INT, 1);
  receive_into(L.column, MPIU_INT, 2);
  receive_into(L.value, MPIU_SCALAR, 3);
  receive_into(L.modes, MPI_DOUBLE, 4);
  receive_into(L.p_row_start, MPIU_INT, 5);
  receive_into(L.p_column, MPIU_INT, 6);
  receive_into(L.p_value, MPIU_SCALAR, 7);
  return L;
}

// Rank r's rows [first, last) of `size`: whole blocks, as evenly as they go.
std::pair<int, int> row_range(long long size, long long block_size, int rank, int ranks) {
  const long long blocks = size / block_size;
  const auto first_of = [&](int r) {
    return r == ranks ? static_cast<int>(size) : static_cast<int>(blocks * r / ranks * block_size);
  };
  return {first_of(rank), first_of(rank + 1)};
}

// Rows [first, last) of the block into A: row c's entries at and right of the diagonal are column c, the ones
// left of it come from the columns before, so every row fills in ascending column order (PETSc's fast path,
// no copy of K).
void insert_rows(Mat A, const LeadingBlock& K, int first, int last) {
  const std::vector<int>& row_index = K.lower.row_index;
  std::vector<PetscInt> index;
  const PetscInt* rows = nullptr;
  if constexpr (std::is_same_v<PetscInt, int>) {
    rows = row_index.data();
  } else {
    index.assign(row_index.begin(), row_index.end());
    rows = index.data();
  }
  const double* values = K.lower.value.data();
  for (int c = 0; c < K.size; ++c) {
    const int begin = K.begin(c), end = K.end(c);
    const PetscInt column = c;
    if (c >= first && c < last)
      check(MatSetValues(A, 1, &column, end - begin, rows + begin, values + begin, INSERT_VALUES),
            "MatSetValues");
    // Row r's entry in column c for the owned rows below the diagonal (a contiguous run: rows are sorted).
    const int lo = static_cast<int>(
        std::lower_bound(row_index.begin() + begin, row_index.begin() + end, std::max(first, c + 1)) -
        row_index.begin());
    const int hi = static_cast<int>(std::lower_bound(row_index.begin() + lo, row_index.begin() + end, last) -
                                    row_index.begin());
    if (hi > lo)
      check(MatSetValues(A, hi - lo, rows + lo, 1, &column, values + lo, INSERT_VALUES), "MatSetValues");
  }
}

}  // namespace orthocast::fem::petsc
