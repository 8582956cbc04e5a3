// The output folder swapped in whole: a committed run replaces what it wrote and keeps the rest; an
// uncommitted (failed) run changes nothing; stagings of dead runs are cleared.
#include "optimize/pipeline/output_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "test_files.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override { root_ = test::own_test_folder("output_folder_"); }
  void TearDown() override { fs::remove_all(root_); }
  static void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  static std::string read(const fs::path& p) { return test::read_text_file(p); }
  // Folders beside `out` (the stagings a run leaves there while it runs).
  int siblings() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(root_)) n += e.path().filename() != "out";
    return n;
  }
  fs::path root_;
};

TEST_F(OutputFolderTest, ANewFolderAppearsOnlyAtCommit) {
  const fs::path out = root_ / "out";
  {
    OutputFolder folder(out);
    EXPECT_EQ(folder.staging().parent_path(), root_);
    write(folder.staging() / "cast.stl", "new");
    EXPECT_FALSE(fs::exists(out));
    folder.commit();
  }
  EXPECT_EQ(read(out / "cast.stl"), "new");
  EXPECT_EQ(siblings(), 0);
}

TEST_F(OutputFolderTest, ACommitReplacesWhatTheRunWroteAndKeepsTheRest) {
  const fs::path out = root_ / "out";
  write(out / "cast.stl", "old");
  write(out / "best" / "notes.txt", "the user's");
  write(out / "best" / "fea.json", "old");
  {
    OutputFolder folder(out);
    write(folder.staging() / "cast.stl", "new");
    write(folder.staging() / "best" / "fea.json", "new");
    folder.commit();
  }
  EXPECT_EQ(read(out / "cast.stl"), "new");
  EXPECT_EQ(read(out / "best" / "fea.json"), "new");
  EXPECT_EQ(read(out / "best" / "notes.txt"), "the user's");
  EXPECT_EQ(siblings(), 0);  // the old content, swapped out to the staging path, is removed
}

TEST_F(OutputFolderTest, AnUncommittedRunChangesNothing) {
  const fs::path out = root_ / "out";
  write(out / "cast.stl", "old");
  {
    OutputFolder folder(out);
    write(folder.staging() / "cast.stl", "half written");
  }  // a failed run: no commit
  EXPECT_EQ(read(out / "cast.stl"), "old");
  EXPECT_EQ(siblings(), 0);
}

TEST_F(OutputFolderTest, ClearsTheStagingsOfRunsThatAreGoneButNotOfLiveOnes) {
  const fs::path out = root_ / "out";
  // pid 1 is always alive; a pid above the kernel's pid_max never is.
  const fs::path dead = root_ / "out.orthocast-staging-99999999", live = root_ / "out.orthocast-staging-1";
  write(dead / "cast.stl", "killed mid-run");
  write(live / "cast.stl", "still running");
  OutputFolder folder(out);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
}

TEST_F(OutputFolderTest, RefusesAFileWhereTheFolderShouldBe) {
  write(root_ / "out", "a file");
  try {
    OutputFolder folder(root_ / "out");
    ADD_FAILURE() << "accepted a file as the output folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orthocast::optimize
