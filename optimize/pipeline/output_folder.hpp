// An output folder updated as a whole: a run writes its files into a staging folder beside the output folder
// and commit() swaps the two in one atomic rename, so that a run killed at any moment (SIGKILL, power loss)
// leaves the folder's previous content or the new one, never a mix of the two runs' files.
#pragma once

#include <filesystem>

namespace orthocast::optimize {

class OutputFolder {
 public:
  /// Makes the staging folder "<folder>.orthocast-staging-<pid>" beside `folder` (same file system, so the
  /// swap is a rename), first removing the stagings that killed runs left.
  /// @throws std::runtime_error if the staging folder cannot be created.
  explicit OutputFolder(std::filesystem::path folder);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  /// Removes the staging folder unless committed: a failed run changes nothing.
  ~OutputFolder();

  /// Where this run writes its files (and its subfolders).
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& folder() const { return folder_; }

  /// The files of the current folder that this run did not write are carried over (hard links, copies
  /// where linking fails), then staging and folder are exchanged atomically (renameat2 RENAME_EXCHANGE;
  /// a plain rename when the folder is new) and the old content removed.
  /// @throws std::runtime_error if the swap fails (the folder is then unchanged).
  void commit();

 private:
  std::filesystem::path folder_, staging_;
  bool committed_ = false;
};

}  // namespace orthocast::optimize
