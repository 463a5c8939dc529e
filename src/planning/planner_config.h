// Owns what the regrasp planner is asked and what it answers, as plain data without OMPL: the
// settings of the hybrid space and of the search and its polish (the paper's, and the project's
// default), and the result of one solve (the hybrid path, the route of each handoff, and what
// the solve cost). Tools and the pipeline include this header only.
#pragma once

#include <string>
#include <vector>

#include "core/plan.h"
#include "grasps/grasp_set.h"
#include "motion/motion_primitives.h"

namespace nr {

struct HybridSpaceParams {
  double mu = 100.0;                  // weight of one handoff in the distance
  double transfer_probability = 0.4;  // Table II
  // How a handoff step picks among the candidate (arm, grasp) pairs: uniformly among all of
  // them (the paper), or uniformly among those the receiving arm can really hold at this pose.
  bool candidates_must_be_valid = false;
  // Goal-directed: prefer holders on a shortest handoff route from the start holder to the goal
  // holder (N(start, h) + N(h, goal) = N(start, goal)). Table I's N is a lower bound, so some
  // samples still use any holder: a problem whose shortest route cannot be driven stays solvable.
  bool route_only = false;
  double off_route_probability = 0.05;
  // Goal-directed: the share of samples drawn where two consecutive holders of the route can
  // both hold the needle, i.e. where a handoff can happen.
  double bridge_probability = 0.0;
};

// A bound a solve may be given on top of the world's rule: the needle's tail (where a thread is
// swaged) stays within `reach_m` of `anchor`. A running suture's thread asks it of every regrasp
// after the first throw, anchored at the last exit, so that no regrasp stretches the thread or
// brings back more slack than the pull and a tighten take up.
struct NeedleTether {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  double reach_m = 0;
  bool holds(const Pose& needle) const { return (needleTail(needle) - anchor).norm() <= reach_m; }
};

struct PlannerConfig {
  std::string name = "default";
  HybridSpaceParams space;
  double range = 100.0;  // RRT-Connect step, in the units of the hybrid distance
  bool simplify = true;  // polish the path after solving (fewer handoffs, merged transfers)
  // Plan a handoff's free path (home <-> pre-grasp) when the straight one is blocked, once a
  // thread of the search has made this many motion checks (most problems are solved before,
  // straight; a count, not a time, so the same seed gives the same plan anywhere).
  bool plan_routes = false;
  long route_after_motion_checks = 0;
  // When the plan spends more handoffs than Table I needs: poses where both end holders hold
  // are tried for a direct way (HybridPathSimplifier::fewestHandoffs), this many at most, in at
  // most this share of the time limit, before the extra handoffs are accepted.
  int fewest_handoff_attempts = 0;
  double fewest_handoff_share = 0.1;
  // And in at most this many times what the search took, or the floor if that is more (the
  // share and the time left still bound it). Where no direct way exists its attempts can cost
  // milliseconds each: one spent 3.9 s of a minute's share after a search of 5 ms. (On the
  // benchmark's 300 problems and 600 others, with one and two planner threads, a way found
  // took at most 3.7 times the search, and 47 ms.)
  double fewest_handoff_search_multiple = 20;
  double fewest_handoff_floor_s = 0.1;
  // A leg of the direct search that the straight transfer cannot make is searched for this long
  // at most: a pose whose leg is hard is one of many.
  double leg_limit_s = 0.1;
  // The polish (reduceHandoffs, then mergeTransfers) takes at most this much of the time left
  // after the search: it is a polish, not a second search. The direct search between them has
  // its own budget, above, and does not spend this one.
  double polish_budget_s = 0.2;
  // Threads on one solve: each grows the same two RRT-Connect trees from its own samples (its
  // own seed), and the first to connect them wins (ParallelRRTConnect). One thread is OMPL's
  // RRT-Connect, deterministic given the seed while none of the budgets in seconds above binds
  // (on a machine slow enough, one does, and the plan is the one that budget allowed); more
  // threads are not.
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
  long scene_queries = 0;     // counted, over all threads
  long distance_queries = 0;  // of those, with distances (motion checks)
  int searches = 1;           // threads that searched
  std::vector<HybridState> path;
  // Per step of the path: the route a handoff takes (straight for transfers and most handoffs).
  std::vector<HandoffRoute> routes;
  long routes_planned = 0;   // free paths planned while solving
  bool fewer_found = false;  // the direct search replaced a path with extra handoffs
  int handoffs() const { return countHandoffs(path); }
};

}  // namespace nr
