// Owns the random draws that benchmark problems are made of: valid held states drawn from an
// arm's joint space (the paper draws its problems so), arms, seeds, points and directions on the
// tissue pad, all from one seeded generator, so that a problem depends on its seed alone. Each
// task makes its own problems from them (tasks/*/..._trials).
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
  // The generator seed of trial `trial` of benchmark case `case_number` (a task's own number:
  // the regrasp cases are 1-3, a stitch's 0, a suture's 4), from the run's `seed`: a fixed
  // mix (splitmix-style), so that neighbouring trials get unrelated generators.
  static unsigned trialSeed(unsigned seed, int case_number, int trial);
  // The draws a task's problem is made of, each from the one generator in the order asked.
  // An arm, 1 or 2.
  int drawArm();
  // A valid state held by `arm` with a grasp `grasp_ok` accepts, the needle in the workspace
  // (std::runtime_error after params.max_draws draws).
  StateSpec drawState(int arm, const std::function<bool(int)>& grasp_ok);
  // A problem's seed.
  unsigned drawSeed();
  // Uniform in [lo, hi].
  double drawBetween(double lo, double hi);
  // A point uniform over the disc of radius r about the pad's centre, on its top face.
  Eigen::Vector3d drawOnPad(const TissuePad& pad, double r);
  // A unit direction uniform over the pad's plane.
  Eigen::Vector3d drawDirection(const TissuePad& pad);
  // A problem of a task on the scene's tissue pad (std::invalid_argument, "the scene has no
  // tissue_pad to `verb`", when it has none): its scene and a start held by a random arm with
  // any grasp, as the regrasp's starts are drawn; the pad in `*pad`.
  Problem drawPadStart(const char* verb, const TissuePad** pad);
  const World& world() const { return ctx_; }

 private:
  const World& ctx_;
  SceneQuery query_;  // the generator's own: one generator per thread
  std::mt19937 rng_;
  GeneratorParams params_;
};

}  // namespace nr
