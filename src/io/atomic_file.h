// Owns writing a file whole or not at all: write to a temporary name beside the target, then
// rename over it on commit(); a writer that is destroyed without commit() removes its temp file.
// What the system refuses (a full disk, a read-only folder) is an EnvironmentError that names
// the file and gives the system's reason.
#pragma once

#include <string>

namespace nr {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Unique in this process and among processes: "<path>.tmp.<pid>.<n>".
  const std::string& tempPath() const { return temp_; }
  void commit();  // throws EnvironmentError when the rename fails

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes text whole or not at all. Throws EnvironmentError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

// Why a file could not be made at `path` ("" when it can): its folder is missing or not
// writable, or `path` names a folder. Probed with a temporary file of a unique name beside it,
// removed at once: no file of the user's is opened.
std::string unwritableFileProblem(const std::string& path);
// Why files cannot be made in folder `dir` ("" when they can), after making it and its parents.
std::string unwritableFolderProblem(const std::string& dir);

}  // namespace nr
