// Running a program without a shell: arguments as they are, exit status, output redirected.
#include "optimize/pipeline/subprocess.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include "test_files.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) { return test::read_text_file(p); }

fs::path temp_file(const std::string& name) {
  return fs::path(::testing::TempDir()) /
         (std::string("subprocess_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
          name);
}

TEST(Subprocess, PassesArgumentsAsTheyAreAndReturnsTheExitStatus) {
  const fs::path out = temp_file(".out");
  // A shell would split the first argument and expand the second; here each arrives whole.
  EXPECT_EQ(run_program({"printf", "%s|%s\n", "two words", "$HOME;*"}, {out, out}), 0);
  EXPECT_EQ(read(out), "two words|$HOME;*\n");
  EXPECT_EQ(run_program({"sh", "-c", "exit 3"}), 3);
  fs::remove(out);
}

TEST(Subprocess, SendsStdoutAndStderrWhereAsked) {
  const fs::path out = temp_file(".out"), err = temp_file(".err");
  EXPECT_EQ(run_program({"sh", "-c", "echo to-out; echo to-err >&2"}, {out, err}), 0);
  EXPECT_EQ(read(out), "to-out\n");
  EXPECT_EQ(read(err), "to-err\n");
  EXPECT_EQ(run_program({"sh", "-c", "echo to-out; echo to-err >&2"}, {out, out}), 0);
  EXPECT_EQ(read(out), "to-out\nto-err\n");
  fs::remove(out), fs::remove(err);
}

TEST(Subprocess, StandardInputIsEmpty) {
  const fs::path out = temp_file(".out");
  EXPECT_EQ(run_program({"sh", "-c", "read line; echo \"read $?\""}, {out, out}), 0);  // end of file at once
  EXPECT_EQ(read(out), "read 1\n");
  fs::remove(out);
}

TEST(Subprocess, AMissingProgramOrAKilledOneIsMinusOne) {
  EXPECT_EQ(start_program({"orthocast-no-such-program"}), -1);
  EXPECT_EQ(run_program({"orthocast-no-such-program"}), -1);
  EXPECT_EQ(run_program({}), -1);
  const pid_t pid = start_program({"sleep", "30"});
  ASSERT_GT(pid, 0);
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_for_program(pid), -1);
}

}  // namespace
}  // namespace orthocast::optimize
