// Owns filming an execution: one frame every 1/fps of playback (speed x that of simulated
// time), each captioned with the simulated time, the throw under way in a running suture
// (throw K/k), the motion under way (k/n and its type) and who holds the needle, handed to the
// encoder as it is rendered. Rendering at the video's rate, not at every physics step, is what
// keeps a 16 s execution to seconds of rendering.
#pragma once

#include <mujoco/mujoco.h>

#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "core/plan.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/video_encoder.h"

namespace nr {

// The videos' frame rate (frames per second of playback).
inline constexpr double kVideoFps = 30;

class ExecutionVideo {
 public:
  ExecutionVideo(const Plan& plan, OffscreenRenderer& renderer, VideoEncoder& encoder,
                 std::string camera, double speed, double fps = kVideoFps);
  // After every physics step: renders the frames whose instants the step reached. An encoder
  // that fails is not thrown through the executor: the video stops, and failure() holds what
  // it threw (null while it works).
  void step(const mjData* d, const TrajectorySample& planned);
  int frames() const { return frames_; }
  std::exception_ptr failure() const { return failure_; }
  // "t 4.52 s   motion 2/5 handoff   PSM1 and PSM2 hold"
  static std::string caption(const Plan& plan, double t, const TrajectorySample& planned);

 private:
  Plan motions_;  // the plan's motions, their samples' times and types only (for captions)
  OffscreenRenderer& renderer_;
  VideoEncoder& encoder_;
  std::string camera_;
  double sim_per_frame_;
  int frames_ = 0;
  std::exception_ptr failure_;
};

}  // namespace nr
