// libFuzzer target: orthocast::fuzz::scan_reader (fuzz_entries.hpp). Built with -DORTHOCAST_FUZZ=ON (clang).
#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return orthocast::fuzz::scan_reader(data, size);
}
