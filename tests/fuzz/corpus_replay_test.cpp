// Every input of the committed fuzz corpus (tests/fuzz/corpus/<target>/) through its fuzzer's entry point:
// in the sanitized build this is where a reader's memory error would show. Findings of a fuzzing run are
// added to the corpus, so each becomes a test here.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_entries.hpp"

namespace orthocast::fuzz {
namespace {

namespace fs = std::filesystem;

int replay(const char* target, int (*entry)(const std::uint8_t*, std::size_t)) {
  const fs::path dir = fs::path(ORTHOCAST_SOURCE_DIR) / "tests/fuzz/corpus" / target;
  int count = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++count;
  }
  return count;
}

TEST(FuzzCorpus, ScanReaderInputs) { EXPECT_GT(replay("scan_reader", &scan_reader), 5); }
TEST(FuzzCorpus, DesignConfigInputs) { EXPECT_GT(replay("design_config", &design_config), 2); }
TEST(FuzzCorpus, LoadCaseInputs) { EXPECT_GT(replay("load_cases", &load_cases), 2); }

}  // namespace
}  // namespace orthocast::fuzz
