#include "core/exit_cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace nr {
namespace {

constexpr int kSlots = 64;
enum State { kFree, kClaimed, kLive };

struct Slot {
  std::atomic<int> state{kFree};
  bool folder = false;
  char path[PATH_MAX] = "";
};

Slot g_slots[kSlots];

// Removes what folder `fd` holds, `depth` levels of folders deep, with system calls only.
void emptyFolder(int fd, int depth) {
  alignas(8) char buf[4096];
  for (;;) {
    const long n = syscall(SYS_getdents64, fd, buf, sizeof(buf));
    if (n <= 0) return;
    for (long at = 0; at < n;) {
      const auto* e = reinterpret_cast<const struct dirent64*>(buf + at);
      at += e->d_reclen;
      const char* name = e->d_name;
      if (std::strcmp(name, ".") == 0 || std::strcmp(name, "..") == 0) continue;
      if (e->d_type == DT_DIR) {
        if (depth <= 0) continue;
        const int child = openat(fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (child >= 0) {
          emptyFolder(child, depth - 1);
          close(child);
        }
        unlinkat(fd, name, AT_REMOVEDIR);
      } else {
        unlinkat(fd, name, 0);
      }
    }
  }
}

}  // namespace

ExitCleanup::ExitCleanup(const std::string& path, Kind kind) {
  if (path.size() >= PATH_MAX) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kClaimed)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].folder = kind == Kind::kFolder;
    g_slots[i].state.store(kLive);
    slot_ = i;
    return;
  }
}

ExitCleanup::~ExitCleanup() { release(); }

void ExitCleanup::release() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree);
  slot_ = -1;
}

void ExitCleanup::removeAll() {
  for (Slot& s : g_slots) {
    if (s.state.load() != kLive) continue;
    if (!s.folder) {
      unlink(s.path);
      continue;
    }
    const int fd = open(s.path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd >= 0) {
      emptyFolder(fd, 3);
      close(fd);
    }
    rmdir(s.path);
  }
}

}  // namespace nr
