#include "core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/input_error.h"

namespace nr {
namespace {

std::string mib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f MiB", bytes / (1 << 20));
  return text;
}

// An open descriptor of a regular file within the size bound, or -1 and the reason. Opened
// non-blocking: opening a FIFO that has no writer would otherwise wait forever.
int openInput(const std::string& path, size_t max_bytes, std::string* why) {
  *why = pathNameProblem(path);
  if (!why->empty()) return -1;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    *why =
        errno == ENOENT ? "no such file" : std::string("cannot be read: ") + std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    *why = std::string("cannot be read: ") + std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    *why = "is a folder, not a file";
  } else if (!S_ISREG(st.st_mode)) {
    *why = "is not a regular file (a device, a pipe or a socket)";
  } else if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    *why = "is " + mib(static_cast<double>(st.st_size)) + "; an input file may be at most " +
           mib(static_cast<double>(max_bytes));
  } else {
    return fd;
  }
  ::close(fd);
  return -1;
}

}  // namespace

std::string pathNameProblem(const std::string& path) {
  if (path.empty()) return "names no file (an empty path)";
  if (path.find('\0') != std::string::npos) return "holds a NUL character, which no file name can";
  return "";
}

std::string inputFileProblem(const std::string& path, size_t max_bytes) {
  std::string why;
  const int fd = openInput(path, max_bytes, &why);
  if (fd >= 0) ::close(fd);
  return why;
}

std::string readInputFile(const std::string& path, size_t max_bytes) {
  std::string why;
  const int fd = openInput(path, max_bytes, &why);
  if (fd < 0) throw InputError(path, "", why);
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) why = std::string("cannot be read: ") + std::strerror(errno);
    if (n <= 0) break;
    text.append(buffer, static_cast<size_t>(n));
    // The file may grow while it is read: the bound holds for what is read, too.
    if (text.size() > max_bytes) {
      why = "grew past " + mib(static_cast<double>(max_bytes)) + " while it was read";
      break;
    }
  }
  ::close(fd);
  if (!why.empty()) throw InputError(path, "", why);
  return text;
}

}  // namespace nr
