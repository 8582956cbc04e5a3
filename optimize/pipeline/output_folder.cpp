#include "optimize/pipeline/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStagingTag = ".orthocast-staging-";

// Stagings whose process is gone (killed mid-run) are left over beside the folder: remove them.
void remove_stale_stagings(const fs::path& folder) {
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  const std::string prefix = folder.filename().string() + kStagingTag;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

// Every file under `from` that has no counterpart under `to`, linked (or copied) there.
void carry_over(const fs::path& from, const fs::path& to) {
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const fs::path target = to / e.path().filename();
    if (e.is_directory()) {
      if (!fs::exists(target)) fs::create_directory(target);
      if (fs::is_directory(target)) carry_over(e.path(), target);
      continue;
    }
    if (fs::exists(target)) continue;  // written by this run
    std::error_code ec;
    fs::create_hard_link(e.path(), target, ec);
    if (ec) fs::copy_file(e.path(), target);
  }
}

}  // namespace

OutputFolder::OutputFolder(fs::path folder) : folder_(std::move(folder)) {
  if (folder_.filename().empty()) folder_ = folder_.parent_path();  // "out/" -> "out"
  std::error_code ec;
  if (!folder_.parent_path().empty()) fs::create_directories(folder_.parent_path(), ec);
  if (ec)
    throw std::runtime_error("cannot create the output folder's parent '" + folder_.parent_path().string() +
                             "': " + ec.message());
  if (fs::exists(folder_) && !fs::is_directory(folder_))
    throw std::runtime_error("the output '" + folder_.string() +
                             "' exists and is not a folder; choose another");
  remove_stale_stagings(folder_);
  staging_ = folder_;
  staging_ += kStagingTag + std::to_string(::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw std::runtime_error("cannot create a staging folder beside '" + folder_.string() +
                             "': " + ec.message());
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void OutputFolder::commit() {
  if (committed_) return;
  if (fs::is_directory(folder_)) {
    carry_over(folder_, staging_);
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, folder_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error("cannot swap the new outputs into '" + folder_.string() +
                               "': " + std::strerror(errno));
  } else if (::rename(staging_.c_str(), folder_.c_str()) != 0) {
    throw std::runtime_error("cannot move the outputs to '" + folder_.string() +
                             "': " + std::strerror(errno));
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // the previous content, now at the staging path (nothing, after a rename)
}

}  // namespace orthocast::optimize
