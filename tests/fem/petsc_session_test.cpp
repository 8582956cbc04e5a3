// The processes' side of the iterative solver on one process: PETSc starts once (a second start is a no-op),
// this process is rank 0 of 1, and a PETSc error code becomes a one-line error naming the call.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fem/petsc_internal.hpp"

namespace orthocast::fem::petsc {
namespace {

TEST(PetscSession, StartsOnceAsRankZeroOfOne) {
  initialize_petsc();
  initialize_petsc();
  EXPECT_EQ(world_rank(), 0);
  EXPECT_EQ(world_size(), 1);
}

TEST(PetscSession, AnErrorCodeIsAOneLineErrorNamingTheCall) {
  EXPECT_NO_THROW(check(0, "MatSetValues"));
  try {
    check(73, "MatSetValues");
    FAIL() << "a non-zero code must throw";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("MatSetValues"), std::string::npos) << what;
    EXPECT_NE(what.find("PETSc error 73"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace orthocast::fem::petsc
