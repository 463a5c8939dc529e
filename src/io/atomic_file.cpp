#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/run_errors.h"

namespace nr {
namespace {

std::string uniqueTempPath(const std::string& path, const char* kind) {
  static std::atomic<unsigned> counter{0};
  return path + "." + kind + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(uniqueTempPath(path_, "tmp")) {}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) throw EnvironmentError::writing(path_, errno);
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile out(path);
  const int fd = ::open(out.tempPath().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw EnvironmentError::writing(path, errno);
  const char* p = text.data();
  size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw EnvironmentError::writing(path, error);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw EnvironmentError::writing(path, errno);
  out.commit();
}

std::string unwritableFileProblem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return "is a folder, not a file";
  const std::string probe = uniqueTempPath(path, "probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return std::string("cannot be written: ") + std::strerror(errno);
  ::close(fd);
  std::remove(probe.c_str());
  return "";
}

std::string unwritableFolderProblem(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot be made: " + ec.message();
  if (!std::filesystem::is_directory(dir, ec)) return "is not a folder";
  return unwritableFileProblem((std::filesystem::path(dir) / "write_probe").string());
}

}  // namespace nr
