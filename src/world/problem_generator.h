// Owns making random regrasp problems like the paper's: the start drawn from the start arm's
// joint space, the goal from the goal arm's, chosen so that exactly 1, 2 or 3 handoffs are
// needed (other arm and other sector; same arm and other sector; other arm and same sector),
// both valid and collision-free, both needle positions in the shared workspace. In a suture
// scene also stitches: a random start and a random stitch on the tissue pad.
#pragma once

#include <functional>
#include <random>

#include "core/problem.h"
#include "world/world.h"

namespace nr {

struct GeneratorParams {
  // Both arms reach around the workspace centre; the paper draws needle poses there too.
  double workspace_radius_m = 0.05;
  int max_draws = 200000;  // per state, before giving up (std::runtime_error)
};

// Where random stitches go: the bite drawn uniformly in [min, max], the direction uniformly over
// the pad's plane, and the midpoint uniformly over the disc that keeps both points within
// `within_m` of the pad's centre.
struct StitchDrawParams {
  double min_bite_m = 0.008, max_bite_m = 0.016;
  double within_m = 0.020;
};

class ProblemGenerator {
 public:
  ProblemGenerator(const World& ctx, unsigned seed, GeneratorParams params = {});
  // A problem whose start and goal need exactly `handoffs` (1, 2 or 3) by Table I.
  Problem generate(int handoffs);
  // A start held by either arm (as `generate` draws them) and a stitch goal on the scene's tissue
  // pad (std::invalid_argument when it has none); arm and grasp left to the choice.
  Problem generateStitch(const StitchDrawParams& params = {});

 private:
  StateSpec drawState(int arm, const std::function<bool(int)>& grasp_ok);
  const World& ctx_;
  std::mt19937 rng_;
  GeneratorParams params_;
};

}  // namespace nr
