#include "planning/planner_config.h"

namespace nr {

PlannerConfig PlannerConfig::paper() {
  PlannerConfig c;
  c.name = "paper";
  c.space.mu = 100;
  c.space.transfer_probability = 0.4;
  c.space.candidates_must_be_valid = false;
  c.range = 100;
  c.simplify = false;
  return c;
}

PlannerConfig PlannerConfig::defaults() {
  PlannerConfig c;
  c.name = "default";
  c.space.candidates_must_be_valid = true;
  c.space.route_only = true;
  // A problem whose shortest route cannot be driven needs a holder off it: at 0.05 its tree
  // waited for one (1 handoff's three such problems of the benchmark, 24 seeds each: mean
  // 297 ms at 0.05, 127 ms at 0.2); the others do not notice.
  c.space.off_route_probability = 0.2;
  c.space.bridge_probability = 0.5;
  c.simplify = true;
  c.plan_routes = true;
  c.route_after_motion_checks = 300;
  c.fewest_handoff_attempts = 1000;
  return c;
}

}  // namespace nr
