// Owns the one definition of a valid motion, given as the dense samples that will be executed
// (the executor moves every joint on a straight line between consecutive samples): every
// sample is valid by World::check, and nothing can hide between them. Between two checked
// configurations no point of either instrument or of the needle travels more than half the
// planning clearance c (MotionBound below); where a step between samples would move a point
// further, configurations inside the step are checked too, until every piece is that short.
// Since both ends of a piece keep the clearance c and no point travels more than c/2 along it,
// every pair that may not touch stays at least c/2 apart everywhere on the executed path.
#pragma once

#include <vector>

#include "world/world.h"

namespace nr {

// A bound on the path length of any point of the moving geometry along a straight joint-space
// step from a to b: for each arm, from the jaws inward, a joint that turns by dq carries every
// geom below it (and the needle, when that arm holds it) along arcs no longer than dq times
// their distance from its axis (measured at a, plus the most the joints below can have moved
// them); the insertion slide moves them by its own travel. Needs kinematics at a in `d`.
class MotionBound {
 public:
  explicit MotionBound(const SceneModel& scene) : scene_(scene) {}
  double operator()(const mjData* d, const WorldSample& a, const WorldSample& b) const;

 private:
  double reach(const mjData* d, int joint, const std::vector<int>& geoms, bool needle) const;
  const SceneModel& scene_;
};

// The configuration a fraction f along the straight joint-space step from a to b: joints and
// jaws interpolated; an arm holds inside the step only if it holds at both ends, and its jaws
// may touch the needle only if both ends allow it (stricter than either end, and the same
// whichever way the step is taken); the needle where the holder carries it (exactly a's needle
// when the holder does not move, as in a handoff).
WorldSample between(const World& world, const WorldSample& a, const WorldSample& b, double f);

struct MotionCheck {
  bool ok = true;
  SampleCheck why;      // the first fault found
  size_t step = 0;      // the sample (or the step from it) where it was found
  bool inside = false;  // found inside the step from sample `step`, not at a sample
  long queries = 0;     // scene queries spent
};

// Every sample checked (coarse to fine: the middle first, then quarters, ..., because a motion
// that collides usually does so over a stretch), then every step between samples as above.
MotionCheck checkMotion(const World& world, const std::vector<WorldSample>& samples,
                        bool explain = false);

// The inside of one step only (its ends are checked by the caller). The step is taken from
// its lexicographically smaller end, so a -> b and b -> a check bit-identical configurations.
MotionCheck checkStep(const World& world, const WorldSample& a, const WorldSample& b,
                      bool explain = false);

}  // namespace nr
