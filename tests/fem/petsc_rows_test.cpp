// The distribution of the matrix's rows over the ranks, without MPI: whole blocks per rank, the leading block
// of a lower triangle read in place, and a rank's rows of both triangles with ascending columns.
#include <gtest/gtest.h>

#include "fem/petsc_internal.hpp"

namespace orthocast::fem::petsc {
namespace {

// The lower triangle of the symmetric 4 x 4 matrix with K(r, c) = 10 r + c (r >= c), in compressed columns.
SymmetricSparseMatrix lower_4x4() {
  SymmetricSparseMatrix K;
  K.size = 4;
  K.column_start = {0};
  for (int c = 0; c < 4; ++c) {
    for (int r = c; r < 4; ++r) K.row_index.push_back(r), K.value.push_back(10.0 * r + c);
    K.column_start.push_back(static_cast<int>(K.row_index.size()));
  }
  return K;
}

TEST(PetscRows, RanksOwnWholeBlocksCoveringEveryRow) {
  for (const int ranks : {1, 2, 3, 5}) {
    int next = 0;
    for (int r = 0; r < ranks; ++r) {
      const auto [first, last] = row_range(300, 3, r, ranks);
      EXPECT_EQ(first, next);
      EXPECT_EQ(first % 3, 0);
      EXPECT_GE(last, first);
      next = last;
    }
    EXPECT_EQ(next, 300);
  }
}

TEST(PetscRows, ARanksRowsHoldBothTrianglesOfTheLeadingBlock) {
  const SymmetricSparseMatrix K = lower_4x4();
  const LeadingBlock block{K, 3};  // the last unknown held: rows and columns 0..2
  EXPECT_EQ(block.end(0) - block.begin(0), 3);
  EXPECT_EQ(block.end(2) - block.begin(2), 1);
  UnknownGeometry geometry;
  geometry.rigid_body_modes = Eigen::MatrixXd::Zero(3, 6);
  LocalRows L = local_rows(geometry, 3, 1, 3);
  add_matrix_rows(L, block);
  ASSERT_EQ(L.row_start, (std::vector<PetscInt>{0, 3, 6}));
  // Row 1: (1, 0) = 10, (1, 1) = 11, (1, 2) = K(2, 1) = 21; row 2: 20, 21, 22 - columns ascending.
  EXPECT_EQ(L.column, (std::vector<PetscInt>{0, 1, 2, 0, 1, 2}));
  EXPECT_EQ(L.value, (std::vector<PetscScalar>{10, 11, 21, 20, 21, 22}));
  const RowCounts n = row_counts(L);
  EXPECT_EQ(n.inside, (std::vector<PetscInt>{2, 2}));  // columns 1 and 2 are the rank's own
  EXPECT_EQ(n.outside, (std::vector<PetscInt>{1, 1}));
  EXPECT_EQ(n.total(), 6);
}

}  // namespace
}  // namespace orthocast::fem::petsc
