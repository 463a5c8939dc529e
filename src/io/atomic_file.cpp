#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/run_errors.h"

namespace nr {
namespace {

std::string uniqueTempPath(const std::string& path, const char* kind) {
  static std::atomic<unsigned> counter{0};
  return path + "." + kind + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

const char* kindOf(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

}  // namespace

bool systemRefused(int error_number) {
  return error_number == EROFS || error_number == ENOSPC || error_number == EDQUOT ||
         error_number == EIO;
}

std::string replaceableProblem(const std::string& path) {
  if (std::string why = pathNameProblem(path); !why.empty()) return why;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "is a folder, not a file";
  return std::string("is ") + kindOf(st.st_mode) +
         ": an output is written whole and renamed into place, which would replace it; name a "
         "regular file or a new one";
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      temp_(uniqueTempPath(path_, "tmp")),
      cleanup_(temp_, ExitCleanup::Kind::kFile) {
  // Before a temp file is made: the system would make it under the name cut at the NUL.
  const std::string why = pathNameProblem(path_);
  if (!why.empty()) throw InputError(path_, "", why);
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  // Checked again here: what was a new name when the run began may be a device or a link now.
  const std::string why = replaceableProblem(path_);
  if (!why.empty()) throw InputError(path_, "", why);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) throw EnvironmentError::writing(path_, errno);
  cleanup_.release();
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
  const std::string why = replaceableProblem(path);
  if (!why.empty()) return why;
  const std::string probe = uniqueTempPath(path, "probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0 && systemRefused(errno)) throw EnvironmentError::writing(path, errno);
  if (fd < 0) return std::string("cannot be written: ") + std::strerror(errno);
  ::close(fd);
  std::remove(probe.c_str());
  return "";
}

std::string unwritableFolderProblem(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec && systemRefused(ec.value())) throw EnvironmentError::writing(dir, ec.value());
  if (ec) return "cannot be made: " + ec.message();
  if (!std::filesystem::is_directory(dir, ec)) return "is not a folder";
  return unwritableFileProblem((std::filesystem::path(dir) / "write_probe").string());
}

MadeFolders::MadeFolders(const std::string& dir) {
  std::error_code ec;
  for (std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
       !p.empty() && p != p.root_path() && !std::filesystem::exists(p, ec); p = p.parent_path())
    missing_.insert(missing_.begin(), p.string());
}

MadeFolders::~MadeFolders() {
  for (auto it = missing_.rbegin(); it != missing_.rend(); ++it) ::rmdir(it->c_str());
}

}  // namespace nr
