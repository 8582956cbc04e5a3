// The test main of fem_parallel_tests (run as `mpirun -n N fem_parallel_tests`): rank 0 runs the tests, the
// other ranks serve their solves, as in `mpirun -n N orthocast analyze`.
#include <gtest/gtest.h>

#include "fem/parallel.hpp"

int main(int argc, char** argv) {
  const orthocast::fem::ParallelSession session(true);
  if (session.rank() > 0) return session.serve_solves();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
