// Owns regrasp-bench --tracking N (docs/INTERFACES.md, "regrasp-bench --tracking N"): random held
// states, each a grasp of the set moved by a drawn slide and roll, a third of them with the other
// instrument at the needle as at a handoff; both stereo pictures of each, the tracker's estimate
// from them, and its errors at the needle's tip, middle and base, in roll and along the wire.
// One thread: the time per observation (both renders and the estimate) is one core's.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "perception/camera_observer.h"
#include "world/world.h"

namespace nr {

struct TrackingSettings {
  int states = 1000;
  unsigned seed = 1;
  double grasp_mm = 0.5, grasp_deg = 2.5;  // the drawn slide and roll's standard deviations
  CameraSettings camera;
};

// One state and what the tracker made of it. Errors are NaN when it was not seen.
struct TrackedState {
  int index = 0, arm = 1;
  bool occluded = false;  // the other instrument at the needle
  bool seen = false;
  bool decided = false;  // seen, and the pictures decide both the slide and the roll
  std::string why_not;
  double tip_error_mm = 0, middle_error_mm = 0, base_error_mm = 0;
  double slide_error_mm = 0, roll_error_deg = 0;
  double time_s = 0;  // both renders and the estimate
};

// The states of `s` (each from ProblemGenerator::trialSeed(seed, 5, i)), in order; `progress`
// after each.
std::vector<TrackedState> runTracking(const World& world, const TrackingSettings& s,
                                      const std::function<void(int done)>& progress = {});

// The results file, format "needle-regrasp-tracking/1".
std::string trackingResultsJson(const std::vector<TrackedState>& states);
// The error table (all states, and the occluded third), the fraction seen, time per observation.
void printTracking(std::ostream& out, const std::vector<TrackedState>& states);
// The errors' distributions at tip, middle and base (cumulative), as an SVG picture.
std::string trackingSvg(const std::vector<TrackedState>& states);

}  // namespace nr
