#include "io/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/run_errors.h"
#include "io/atomic_file.h"

namespace nr {
namespace fs = std::filesystem;

namespace {

// What a run writes into its lock: the first line proves the file is a run's, the second names
// the run, whose staged folder is ".<name>.new.<pid>".
constexpr char kLockMark[] = "needle-regrasp run lock\n";

// The PID a run's lock names, or -1 when the file is not a run's lock (a user's file of the same
// name, or one whose run died before it wrote it).
long lockOwner(int fd) {
  char text[96] = "";
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  text[n > 0 ? n : 0] = '\0';
  const std::string t(text);
  const std::string mark(kLockMark);
  if (t.rfind(mark, 0) != 0) return -1;
  const std::string pid = t.substr(mark.size());
  if (pid.empty() || pid.size() > 12 || !std::isdigit(static_cast<unsigned char>(pid[0])) ||
      pid.find_first_not_of("0123456789\n") != std::string::npos)
    return -1;
  return std::stol(pid);
}

// Takes the lock file at `path`, or throws naming the PID that holds it, or the file when it is
// not a run's lock. `*stale` receives the PID of a run that held it and died (-1: none), whose
// staged folders are then removed. A holder unlinks the file as it lets go: a file opened before
// that is not the lock any more, and is taken again.
int takeLock(const fs::path& path, const std::string& flag, const fs::path& folder, long* stale) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    const bool made = fd >= 0;
    if (!made && errno == EEXIST) fd = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 && systemRefused(errno)) throw EnvironmentError::writing(path.string(), errno);
    if (fd < 0)
      throw InputError(flag, "",
                       folder.string() + " cannot be locked for this run: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const long pid = lockOwner(fd);
      ::close(fd);
      throw InputError(flag, "",
                       folder.string() + " is in use by PID " +
                           (pid > 0 ? std::to_string(pid) : "unknown") +
                           " (another run writes it)");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0 ||
        held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    *stale = made ? -1 : lockOwner(fd);
    struct stat st {};
    if (!made && *stale < 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0 &&
        attempt + 1 < 8) {
      // Empty: most likely a run that made it a moment ago and has not written it yet.
      ::close(fd);
      ::usleep(20000);
      continue;
    }
    if (!made && *stale < 0) {
      ::close(fd);
      throw InputError(flag, "",
                       path.string() +
                           " exists and is no run's lock; remove it if it is not needed, or name "
                           "another folder");
    }
    const std::string text = kLockMark + std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) < 0) {
      const int error = errno;
      ::close(fd);
      ::unlink(path.c_str());
      throw EnvironmentError::writing(path.string(), error);
    }
    return fd;
  }
  throw InputError(flag, "", folder.string() + " could not be locked (its lock keeps changing)");
}

// The staged folders of the run `pid`, which died holding the lock (SIGKILL): the lock proves
// they were a run's. Nothing else beside the folder is touched.
void removeStaleStaging(const fs::path& parent, const std::string& prefix, long pid) {
  if (pid <= 0) return;
  std::error_code ec;
  const fs::path staged = parent / (prefix + std::to_string(pid));
  fs::remove_all(staged, ec);
  fs::remove_all(staged.string() + ".old", ec);
}

// The ancestor of `p` that a run holds now, when one does: a run there would replace its folder
// whole, and with it this one's. Probed with a shared lock, released at once.
std::optional<fs::path> ancestorInUse(const fs::path& p) {
  for (fs::path a = p.parent_path(); a != a.root_path() && !a.empty(); a = a.parent_path()) {
    const fs::path lock = a.parent_path() / ("." + a.filename().string() + ".lock");
    // Without blocking: a FIFO of that name would otherwise wait forever.
    const int fd = ::open(lock.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) continue;
    struct stat st {};
    const bool busy =
        ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) != 0;
    ::close(fd);
    if (busy) return a;
  }
  return std::nullopt;
}

std::set<std::string> filesListedIn(const fs::path& report) {
  std::set<std::string> listed;
  try {
    const nlohmann::json j = nlohmann::json::parse(readInputFile(report.string()));
    for (const auto& f : j.at("files"))
      listed.insert(fs::path(f.get<std::string>()).begin()->string());
  } catch (const std::exception&) {
    // Not a report of this version: only the fixed names are a run's.
  }
  return listed;
}

bool holdsOnlyPngs(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!e.is_regular_file() || e.path().extension() != ".png") return false;
  return !ec;
}

}  // namespace

std::vector<std::string> foreignEntries(const fs::path& dir) {
  const std::set<std::string> listed = filesListedIn(dir / "report.json");
  std::vector<std::string> foreign;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool ours = listed.count(name) ||
                      ((name == "plan.json" || name == "report.json") && e.is_regular_file()) ||
                      (name == "frames" && e.is_directory() && holdsOnlyPngs(e.path()));
    if (!ours) foreign.push_back(name);
  }
  if (ec) foreign.push_back("(unreadable: " + ec.message() + ")");
  return foreign;
}

RunFolder::RunFolder(const std::string& path, const std::string& flag) {
  if (path.empty()) throw InputError(flag, "", "must name a folder, not \"\"");
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p == p.root_path()) throw InputError(flag, "", "cannot be the root folder");
  target_ = p;
  // Before anything is made: a folder made inside one in use is what its run would replace.
  if (const std::optional<fs::path> busy = ancestorInUse(p))
    throw InputError(flag, "",
                     p.string() + " lies inside " + busy->string() +
                         ", which another run writes now and will replace whole");
  const fs::path parent = p.parent_path();
  fs::create_directories(parent, ec);
  if (ec && systemRefused(ec.value())) throw EnvironmentError::writing(parent.string(), ec.value());
  if (ec || !fs::is_directory(parent))
    throw InputError(flag, "",
                     "the folder " + parent.string() + " cannot be made" +
                         (ec ? ": " + ec.message() : std::string()));
  const std::string name = p.filename().string();
  lock_ = parent / ("." + name + ".lock");
  long stale = -1;
  lock_fd_ = takeLock(lock_, flag, p, &stale);
  lock_cleanup_ = std::make_unique<ExitCleanup>(lock_.string(), ExitCleanup::Kind::kFile);
  try {
    if (fs::exists(p) && !fs::is_directory(p))
      throw InputError(flag, "", p.string() + " is a file, not a folder");
    if (fs::is_directory(p)) {
      const std::vector<std::string> foreign = foreignEntries(p);
      if (!foreign.empty())
        throw InputError(flag, "",
                         p.string() + " holds files that no run wrote (" + foreign.front() +
                             (foreign.size() > 1 ? ", ..." : "") +
                             "); a run replaces its folder whole: name a new or empty "
                             "folder, or one a run wrote");
    }
    const std::string prefix = "." + name + ".new.";
    removeStaleStaging(parent, prefix, stale);
    staging_ = parent / (prefix + std::to_string(::getpid()));
    if (::mkdir(staging_.c_str(), 0755) != 0) {
      const int error = errno;
      if (systemRefused(error)) throw EnvironmentError::writing(parent.string(), error);
      throw InputError(
          flag, "",
          "the folder " + parent.string() + " cannot be written: " + std::strerror(error));
    }
    staging_cleanup_ = std::make_unique<ExitCleanup>(staging_.string(), ExitCleanup::Kind::kFolder);
  } catch (...) {
    ::unlink(lock_.c_str());
    ::close(lock_fd_);
    throw;
  }
}

RunFolder::~RunFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  ::unlink(lock_.c_str());
  ::close(lock_fd_);
}

std::string RunFolder::asTarget(std::string text) const {
  const std::string from = staging_.string(), to = target_.string();
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

void RunFolder::commit() {
  if (committed_) return;
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
    committed_ = true;
    return;
  }
  if (errno != EEXIST && errno != ENOTEMPTY && errno != EINVAL)
    throw EnvironmentError::writing(target_.string(), errno);
  // What came into the folder while the run wrote (another run's folder inside it) is not
  // replaced.
  const std::vector<std::string> foreign = foreignEntries(target_);
  if (!foreign.empty())
    throw InputError(target_.string(), "",
                     "came to hold files that no run wrote (" + foreign.front() +
                         ") while this run wrote; it is left as it is and this run's outputs "
                         "are not written");
  // The previous run is there: the two trade places in one step, and the previous is removed.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      throw EnvironmentError::writing(target_.string(), errno);
    // A file system without an atomic exchange: the previous run is moved aside first.
    const fs::path aside = staging_.string() + ".old";
    if (std::rename(target_.c_str(), aside.c_str()) != 0)
      throw EnvironmentError::writing(target_.string(), errno);
    if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
      const int error = errno;
      std::rename(aside.c_str(), target_.c_str());
      throw EnvironmentError::writing(target_.string(), error);
    }
    committed_ = true;
    std::error_code ec;
    fs::remove_all(aside, ec);
    return;
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // now the previous run
}

}  // namespace nr
