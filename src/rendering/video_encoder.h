// Owns turning rendered frames into an H.264 MP4: the `ffmpeg` program, fed raw RGB frames
// through a pipe (libx264, yuv420p, +faststart so players start before the end), writing to a
// temporary file beside the target that is renamed only when ffmpeg finished cleanly and the
// file has its index, so a video is written whole or not at all. What stops ffmpeg (a full
// disk, a folder it cannot write) is an EnvironmentError with ffmpeg's own message. Why a pipe
// and not libavcodec: docs/DESIGN.md ("Video and pictures").
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "core/exit_cleanup.h"
#include "rendering/png_io.h"

namespace nr {

class VideoEncoder {
 public:
  // "" when an ffmpeg with the libx264 encoder can be run from PATH; else why not, in words.
  static std::string unavailable();

  // Starts ffmpeg; throws EnvironmentError when it cannot. Sizes must be even (H.264's colour
  // planes are half size).
  VideoEncoder(const std::string& path, int width, int height, double fps);
  ~VideoEncoder();  // unfinished: stops ffmpeg and removes the temporary file
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Throws EnvironmentError (with ffmpeg's own message) when ffmpeg has stopped.
  void add(const Image& frame);
  // Ends the stream and waits for ffmpeg; throws EnvironmentError when it failed or the file it
  // left has no index (ffmpeg can exit 0 on a full disk without one). The video is then whole,
  // still under its temporary name.
  void close();
  // Renames the closed video into place (EnvironmentError when the rename fails).
  void commit();
  void finish() {
    close();
    commit();
  }
  int frames() const { return frames_; }

 private:
  std::string ffmpegLog() const;
  void stop();
  std::string path_, temp_, log_;
  std::unique_ptr<ExitCleanup> temp_cleanup_, log_cleanup_;  // removed if a signal ends us
  int width_, height_;
  int pipe_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
  bool closed_ = false, done_ = false;  // ffmpeg finished cleanly; renamed into place
};

// Why an MP4 file is not whole ("" when it is): its top-level boxes must cover the file exactly
// and include the index (moov) and the media data (mdat).
std::string mp4IndexProblem(const std::string& path);

}  // namespace nr
