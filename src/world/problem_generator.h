// Owns making random regrasp problems like the paper's: the start drawn from the start arm's
// joint space, the goal from the goal arm's, chosen so that exactly 1, 2 or 3 handoffs are
// needed (other arm and other sector; same arm and other sector; other arm and same sector),
// both valid and collision-free, both needle positions in the shared workspace.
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

class ProblemGenerator {
 public:
  ProblemGenerator(const World& ctx, unsigned seed, GeneratorParams params = {});
  // A problem whose start and goal need exactly `handoffs` (1, 2 or 3) by Table I.
  Problem generate(int handoffs);

 private:
  StateSpec drawState(int arm, const std::function<bool(int)>& grasp_ok);
  const World& ctx_;
  std::mt19937 rng_;
  GeneratorParams params_;
};

}  // namespace nr
