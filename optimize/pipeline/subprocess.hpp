// Running another program (PrusaSlicer, f3d, the CLI under test) without a shell: arguments are passed as
// they are, so paths with spaces or quotes need no escaping, and nothing the user wrote reaches a shell.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace orthocast::optimize {

/// Where the child's standard streams go: a file (created or truncated), or /dev/null when empty. Standard
/// input is always /dev/null, so a program that asks a question cannot hang the run.
struct ProgramOutput {
  std::filesystem::path stdout_to;  ///< empty: /dev/null
  std::filesystem::path stderr_to;  ///< empty: /dev/null; the same path as stdout_to: both into that file
};

/// Starts `args[0]` (looked up on PATH when it has no slash) with `args`; its process id, or -1 when it
/// cannot be started (not installed, not executable).
pid_t start_program(const std::vector<std::string>& args, const ProgramOutput& output = {});

/// Waits for a started program (retrying on EINTR): its exit status, or -1 when it was killed by a signal or
/// the wait failed.
int wait_for_program(pid_t pid);

/// The first executable `name` in a directory of PATH, or none.
std::optional<std::filesystem::path> find_program(const std::string& name);

/// start_program then wait_for_program: the exit status, or -1 when the program did not run to its end.
int run_program(const std::vector<std::string>& args, const ProgramOutput& output = {});

}  // namespace orthocast::optimize
