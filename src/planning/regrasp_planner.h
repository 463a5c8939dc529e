// Owns one regrasp query on OMPL: builds the hybrid space, its checkers and OMPL's own
// RRT-Connect, solves within a time limit from a seed, and returns the hybrid path with what the
// solve cost. Configurations: the paper's settings, and the project's default. It touches no
// global state: OMPL's log level is the tools' to set, once, on their main thread.
#pragma once

#include <atomic>
#include <memory>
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
  // Plan a handoff's free path (home <-> pre-grasp) when the straight one is blocked, once a
  // search has made this many motion checks (most problems are solved before, straight; a
  // count, not a time, so the same seed gives the same plan anywhere).
  bool plan_routes = false;
  long route_after_motion_checks = 0;
  // When the plan spends more handoffs than Table I needs: poses where both end holders hold
  // are tried for a direct way (HybridPathSimplifier::fewestHandoffs), this many at most, in at
  // most this share of the time limit, before the extra handoffs are accepted.
  int fewest_handoff_attempts = 0;
  double fewest_handoff_share = 0.1;
  // Searches run at once on one solve, each on its own thread with its own seed; the first
  // exact solution wins. One search is deterministic given the seed; more are not.
  int planner_threads = 1;
  MotionResolution resolution;
  static PlannerConfig paper();
  static PlannerConfig defaults();
};

struct PlanningResult {
  bool solved = false;
  double time_s = 0;
  int tree_nodes = 0;
  long state_checks = 0, motion_checks = 0;
  long scene_queries = 0;     // counted, over all searches
  long distance_queries = 0;  // of those, with distances (motion checks)
  int searches = 1;
  std::vector<HybridState> path;
  // Per step of the path: the route a handoff takes (straight for transfers and most handoffs).
  std::vector<HandoffRoute> routes;
  long routes_planned = 0;      // free paths planned while solving
  bool fewer_found = false;     // the direct search replaced a path with extra handoffs
  bool finished_first = false;  // of several searches on one solve, this one's plan is kept
  int handoffs() const;
};

class RegraspPlanner {
 public:
  RegraspPlanner(const World& ctx, PlannerConfig config = PlannerConfig::defaults());
  // Ends at the time limit, or early when `stop` becomes true (Ctrl-C in the benchmark). One
  // solve at a time per planner (each thread its own planner).
  PlanningResult solve(const HybridState& start, const HybridState& goal, double time_limit_s,
                       unsigned seed, const std::atomic<bool>* stop = nullptr) const;
  const MotionPrimitives& primitives() const { return primitives_; }
  const PlannerConfig& config() const { return config_; }

 private:
  // One RRT-Connect search and its polish; ends early when `found` is set by another search,
  // and sets it when it finishes first. A `leg` is a search between two states of one holder
  // for the direct search: no direct search of its own, and it only watches `found`.
  PlanningResult search(SceneQuery& query, const HybridState& start, const HybridState& goal,
                        double time_limit_s, unsigned seed, const std::atomic<bool>* stop,
                        std::atomic<bool>* found, bool leg = false) const;
  const World& ctx_;
  PlannerConfig config_;
  MotionPrimitives primitives_;
  // The queries of the searches beyond the first (one solve at a time per planner).
  mutable std::vector<std::unique_ptr<SceneQuery>> helper_queries_;
};

}  // namespace nr
