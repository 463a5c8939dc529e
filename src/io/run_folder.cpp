#include "io/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/run_errors.h"

namespace nr {
namespace fs = std::filesystem;

namespace {

// Takes the lock file at `path`, or throws naming the PID that holds it. A holder unlinks the
// file as it lets go: a file opened before that is not the lock any more, and is taken again.
int takeLock(const fs::path& path, const std::string& flag, const fs::path& folder) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError(flag, "",
                       folder.string() + " cannot be locked for this run: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = "";
      const ssize_t n = ::pread(fd, pid, sizeof(pid) - 1, 0);
      pid[n > 0 ? n : 0] = '\0';
      ::close(fd);
      throw InputError(flag, "",
                       folder.string() + " is in use by PID " +
                           (pid[0] ? std::string(pid) : "unknown") + " (another run writes it)");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        // The PID is a courtesy to the run refused; the lock holds without it.
      }
      return fd;
    }
    ::close(fd);
  }
  throw InputError(flag, "", folder.string() + " could not be locked (its lock keeps changing)");
}

// Staged folders of runs that were killed (SIGKILL): nobody holds the lock, so none is in use.
void removeStaleStaging(const fs::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string pid = name.substr(prefix.size());
    if (pid.size() > 4 && pid.compare(pid.size() - 4, 4, ".old") == 0) pid.resize(pid.size() - 4);
    if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos)
      fs::remove_all(e.path(), ec);
  }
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
  const fs::path parent = p.parent_path();
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw InputError(flag, "",
                     "the folder " + parent.string() + " cannot be made" +
                         (ec ? ": " + ec.message() : std::string()));
  const std::string name = p.filename().string();
  lock_ = parent / ("." + name + ".lock");
  lock_fd_ = takeLock(lock_, flag, p);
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
    removeStaleStaging(parent, prefix);
    staging_ = parent / (prefix + std::to_string(::getpid()));
    if (::mkdir(staging_.c_str(), 0755) != 0)
      throw InputError(
          flag, "",
          "the folder " + parent.string() + " cannot be written: " + std::strerror(errno));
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
