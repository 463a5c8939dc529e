// Owns writing a file whole or not at all: write to a temporary name beside the target, then
// rename over it on commit(); a writer that is destroyed without commit() removes its temp file.
#pragma once

#include <string>

namespace nr {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  const std::string& tempPath() const { return temp_; }
  void commit();  // throws std::runtime_error when the rename fails

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes text whole or not at all. Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace nr
