// Owns an output folder as one transaction: a run writes into a fresh folder beside it, which
// takes the folder's place in one rename when the run is complete (commit), so that the folder
// holds either the previous complete run or the new one, never a mix of the two. A run that ends
// otherwise (an error, a signal) removes what it wrote and leaves the folder as it was. While a
// run writes, it holds an exclusive lock beside the folder, so that a second run on the same
// folder is refused at once, naming the first one's PID, as is a run on a folder inside one in
// use; a folder that holds anything a run did not write is never replaced. The lock names its run
// ("needle-regrasp run lock", then the PID): beside the folder, only the lock and the staged
// folders of a run whose lock says so are ever removed, never a user's files of similar names.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/exit_cleanup.h"

namespace nr {

class RunFolder {
 public:
  // `path` is the folder (its parents are made when missing); `flag` names it in errors.
  // Throws InputError when another run holds it or a folder around it, when it holds files that
  // are not a run's, when a file of the lock's name is no run's lock, or when its parent cannot
  // be written; EnvironmentError when the system refuses (a read-only or full file system).
  RunFolder(const std::string& path, const std::string& flag);
  ~RunFolder();  // not committed: removes the staged folder; releases the lock
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // Where the run writes its files: a folder beside the target, empty at first.
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  // `text` with the staged folder's path replaced by the target's: what a message about a staged
  // file says to the user, who never sees the staged folder.
  std::string asTarget(std::string text) const;
  // Puts the staged folder in the target's place in one step and removes the previous run.
  // Throws EnvironmentError when the system refuses.
  void commit();

 private:
  std::filesystem::path target_, staging_, lock_;
  int lock_fd_ = -1;
  // The lock and the staged folder, removed if a signal ends the process at once.
  std::unique_ptr<ExitCleanup> lock_cleanup_, staging_cleanup_;
  bool committed_ = false;
};

// The entries of `dir` that no run wrote (empty when a run may replace it): a run's are
// plan.json, report.json, frames/ holding PNG files only, and whatever its report.json lists
// under "files".
std::vector<std::string> foreignEntries(const std::filesystem::path& dir);

}  // namespace nr
