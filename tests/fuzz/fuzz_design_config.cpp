// libFuzzer target: orthocast::fuzz::design_config (fuzz_entries.hpp). Built with -DORTHOCAST_FUZZ=ON
// (clang).
#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return orthocast::fuzz::design_config(data, size);
}
