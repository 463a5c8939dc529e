#include "rendering/video_encoder.h"

#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/atomic_file.h"

extern char** environ;

namespace nr {

namespace {

// Runs `argv` with stdout to `out_fd` (or /dev/null), stdin from `in_fd` (or /dev/null) and
// stderr to `err_path` (or /dev/null); returns the child's pid, or -1 when it could not start.
pid_t spawn(const std::vector<std::string>& args, int in_fd, int out_fd,
            const std::string& err_path, int close_in_child) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (in_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, in_fd, 0);
  else
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (out_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  else
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.empty() ? "/dev/null" : err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (close_in_child >= 0) posix_spawn_file_actions_addclose(&fa, close_in_child);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// One write to the pipe with SIGPIPE blocked on this thread: a dead ffmpeg is an error (EPIPE)
// that is reported, not a signal that ends the process, and no process-wide setting changes.
// The SIGPIPE the write raised is taken off the pending set before it is unblocked.
ssize_t writeWithoutSigpipe(int fd, const void* data, size_t size) {
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  const ssize_t n = ::write(fd, data, size);
  const int error = errno;
  if (n < 0 && error == EPIPE) {
    const timespec now{0, 0};
    sigtimedwait(&pipe_signal, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = error;
  return n;
}

int waitFor(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string VideoEncoder::unavailable() {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    return "cannot start ffmpeg: " + std::string(std::strerror(errno));
  const pid_t pid = spawn({"ffmpeg", "-hide_banner", "-encoders"}, -1, fds[1], "", fds[0]);
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof(buf))) > 0) out.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  if (pid < 0)
    return "the ffmpeg program is not installed or not on PATH (bash scripts/setup.sh "
           "installs it)";
  const int code = waitFor(pid);
  if (code == 127 || (code != 0 && out.empty()))
    return "the ffmpeg program is not installed or not on PATH (bash scripts/setup.sh "
           "installs it)";
  if (out.find("libx264") == std::string::npos) return "this ffmpeg has no libx264 (H.264) encoder";
  return "";
}

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw std::invalid_argument("an H.264 video needs an even width and height");
  temp_ = path_ + ".partial." + std::to_string(getpid());
  log_ = temp_ + ".log";
  temp_cleanup_ = std::make_unique<ExitCleanup>(temp_, ExitCleanup::Kind::kFile);
  log_cleanup_ = std::make_unique<ExitCleanup>(log_, ExitCleanup::Kind::kFile);
  // Close-on-exec: no other child may hold the write end, or ffmpeg would never see the end.
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw EnvironmentError::writing(path_, errno);
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%.6g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  pid_ = spawn(
      {"ffmpeg",    "-hide_banner", "-loglevel", "error",      "-y",   "-f", "rawvideo", "-pix_fmt",
       "rgb24",     "-s",           size,        "-framerate", rate,   "-i", "pipe:0",   "-an",
       "-c:v",      "libx264",      "-preset",   "veryfast",   "-crf", "20", "-pix_fmt", "yuv420p",
       "-movflags", "+faststart",   "-f",        "mp4",        temp_},
      fds[0], -1, log_, fds[1]);
  ::close(fds[0]);
  if (pid_ < 0) {
    ::close(fds[1]);
    std::remove(log_.c_str());
    throw EnvironmentError("could not write " + path_ + ": ffmpeg did not start");
  }
  pipe_ = fds[1];
}

std::string VideoEncoder::ffmpegLog() const {
  std::ifstream in(log_);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? "no message" : s;
}

void VideoEncoder::add(const Image& frame) {
  if (pipe_ < 0) throw std::logic_error("the video is already finished");
  if (frame.width != width_ || frame.height != height_)
    throw std::invalid_argument("a video frame of the wrong size");
  const uint8_t* p = frame.rgb.data();
  size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = writeWithoutSigpipe(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      stop();
      throw EnvironmentError("could not write " + path_ + ": ffmpeg stopped: " + ffmpegLog());
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoEncoder::stop() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) waitFor(pid_);
  pid_ = -1;
}

void VideoEncoder::close() {
  if (pipe_ < 0) throw std::logic_error("the video is already finished or failed");
  ::close(pipe_);
  pipe_ = -1;
  const int code = waitFor(pid_);
  pid_ = -1;
  std::string why;
  if (code != 0)
    why = "ffmpeg failed (exit " + std::to_string(code) + "): " + ffmpegLog();
  else if (const std::string bad = mp4IndexProblem(temp_); !bad.empty())
    why = "ffmpeg exited cleanly but the file is not whole (" + bad + ")";
  std::remove(log_.c_str());
  if (!why.empty()) {
    std::remove(temp_.c_str());
    throw EnvironmentError("could not write " + path_ + ": " + why);
  }
  closed_ = true;
}

void VideoEncoder::commit() {
  if (!closed_) throw std::logic_error("the video is not closed");
  const std::string why = replaceableProblem(path_);
  if (!why.empty()) throw InputError(path_, "--video", why);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) throw EnvironmentError::writing(path_, errno);
  temp_cleanup_->release();
  done_ = true;
}

VideoEncoder::~VideoEncoder() {
  if (done_) return;
  if (closed_) {
    std::remove(temp_.c_str());
    return;
  }
  if (pid_ > 0) kill(pid_, SIGTERM);
  stop();
  std::remove(temp_.c_str());
  std::remove(log_.c_str());
}

}  // namespace nr

namespace nr {

std::string mp4IndexProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be read";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<unsigned long long>(in.tellg());
  bool moov = false, mdat = false;
  unsigned long long at = 0;
  while (at < size) {
    unsigned char head[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(head), 8)) return "a box is cut short";
    auto be = [&](int from, int bytes) {
      unsigned long long v = 0;
      for (int i = 0; i < bytes; ++i) v = v << 8 | head[from + i];
      return v;
    };
    unsigned long long box = be(0, 4);
    const std::string type(reinterpret_cast<const char*>(head) + 4, 4);
    if (box == 1) {  // a 64-bit size follows the type
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(head) + 8, 8))
        return "a box is cut short";
      box = be(8, 8);
    } else if (box == 0) {  // the box runs to the end of the file
      box = size - at;
    }
    if (box < 8 || box > size - at) return "the " + type + " box runs past the end of the file";
    moov |= type == "moov";
    mdat |= type == "mdat";
    at += box;
  }
  if (!moov) return "no moov box (the index)";
  if (!mdat) return "no mdat box (the frames)";
  return "";
}

}  // namespace nr
