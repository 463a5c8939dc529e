// Owns turning rendered frames into an H.264 MP4: the `ffmpeg` program, fed raw RGB frames
// through a pipe (libx264, yuv420p, +faststart so players start before the end), writing to a
// temporary file beside the target that is renamed only when ffmpeg finished cleanly, so a
// video is written whole or not at all. Why a pipe and not libavcodec: docs/DESIGN.md
// ("Video and pictures").
#pragma once

#include <sys/types.h>

#include <string>

#include "rendering/png_io.h"

namespace nr {

class VideoEncoder {
 public:
  // "" when an ffmpeg with the libx264 encoder can be run from PATH; else why not, in words.
  static std::string unavailable();

  // Starts ffmpeg; throws std::runtime_error when it cannot. Sizes must be even (H.264's
  // colour planes are half size).
  VideoEncoder(const std::string& path, int width, int height, double fps);
  ~VideoEncoder();  // unfinished: stops ffmpeg and removes the temporary file
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Throws std::runtime_error (with ffmpeg's own message) when ffmpeg has stopped.
  void add(const Image& frame);
  // Ends the stream, waits for ffmpeg and renames the file into place; throws when it failed.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string ffmpegLog() const;
  void stop();
  std::string path_, temp_, log_;
  int width_, height_;
  int pipe_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
  bool done_ = false;  // renamed into place
};

}  // namespace nr
