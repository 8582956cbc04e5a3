// The shared limb meshes beside the checkout (../shared/data). A test that needs one skips when it is
// missing on a developer's machine, and fails in CI (CI set), where the data must be there.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace orthocast::test {

inline std::filesystem::path shared_data(const char* name) {
  return std::filesystem::path(ORTHOCAST_SHARED_DATA) / name;
}

inline bool in_ci() { return std::getenv("CI") != nullptr; }

}  // namespace orthocast::test

/// Skips the test (or fails it under CI) when the shared data file `path` is missing.
#define ORTHOCAST_REQUIRE_SHARED_DATA(path)                                              \
  do {                                                                                   \
    if (!std::filesystem::exists(path)) {                                                \
      if (::orthocast::test::in_ci()) FAIL() << "shared data missing in CI: " << (path); \
      GTEST_SKIP() << "shared data missing: " << (path);                                 \
    }                                                                                    \
  } while (0)
