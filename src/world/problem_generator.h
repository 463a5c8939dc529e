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

// Where random running sutures go (docs/INTERFACES.md, "regrasp-bench --suture"): the wound's
// direction uniform over the pad's plane, its midpoint uniform over the disc of `within_m`
// about the pad's centre, the spacing between throws uniform in [min, max], the bite too.
struct SutureDrawParams {
  int throws = 4;
  double min_spacing_m = 0.004, max_spacing_m = 0.008;
  double min_bite_m = 0.008, max_bite_m = 0.012;
  double within_m = 0.015;
};

class ProblemGenerator {
 public:
  ProblemGenerator(const World& ctx, unsigned seed, GeneratorParams params = {});
  // A problem whose start and goal need exactly `handoffs` (1, 2 or 3) by Table I.
  Problem generate(int handoffs);
  // A start held by either arm (as `generate` draws them) and a stitch goal on the scene's tissue
  // pad (std::invalid_argument when it has none); arm and grasp left to the choice.
  Problem generateStitch(const StitchDrawParams& params = {});
  // A start drawn as for a stitch and a suture goal along a random wound on the pad.
  Problem generateSuture(const SutureDrawParams& params = {});

 private:
  StateSpec drawState(int arm, const std::function<bool(int)>& grasp_ok);
  // A point uniform over the disc of radius r about the pad's centre, on its top face.
  Eigen::Vector3d drawOnPad(const TissuePad& pad, double r);
  // A unit direction uniform over the pad's plane.
  Eigen::Vector3d drawDirection(const TissuePad& pad);
  const World& ctx_;
  std::mt19937 rng_;
  GeneratorParams params_;
};

}  // namespace nr
