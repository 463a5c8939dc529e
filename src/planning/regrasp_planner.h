// Owns one regrasp query on OMPL: builds the hybrid space, its checkers and OMPL's own
// RRT-Connect, solves within a time limit from a seed, and returns the hybrid path with what the
// solve cost. Configurations: the paper's settings, and the project's default. It touches no
// global state: OMPL's log level is the tools' to set, once, on their main thread.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "planning/hybrid_state_space.h"
#include "world/motion_primitives.h"

namespace nr {

struct PlannerConfig {
  std::string name = "default";
  HybridSpaceParams space;
  double range = 100.0;  // RRT-Connect step, in the units of the hybrid distance
  bool simplify = true;  // drop redundant transfers after solving
  MotionResolution resolution;
  static PlannerConfig paper();
  static PlannerConfig defaults();
};

struct PlanningResult {
  bool solved = false;
  double time_s = 0;
  int tree_nodes = 0;
  long state_checks = 0, motion_checks = 0;
  long scene_queries = 0;  // counted on the solving thread's query
  std::vector<HybridState> path;
  int handoffs() const;
};

class RegraspPlanner {
 public:
  RegraspPlanner(const World& ctx, PlannerConfig config = PlannerConfig::defaults());
  // Ends at the time limit, or early when `stop` becomes true (Ctrl-C in the benchmark).
  PlanningResult solve(const HybridState& start, const HybridState& goal, double time_limit_s,
                       unsigned seed, const std::atomic<bool>* stop = nullptr) const;
  const MotionPrimitives& primitives() const { return primitives_; }
  const PlannerConfig& config() const { return config_; }

 private:
  const World& ctx_;
  PlannerConfig config_;
  MotionPrimitives primitives_;
};

}  // namespace nr
