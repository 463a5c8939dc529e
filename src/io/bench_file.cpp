#include "io/bench_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/json_fields.h"

namespace nr {

namespace {

using nlohmann::json;

json caseJson(const CaseStats& s, const BenchRunInfo& info) {
  json c{
      {"config", s.config},
      {"handoffs", s.handoffs},
      {"trials", s.trials},
      {"successes", s.successes},
      {"mean_s", finiteOrNull(s.mean_s)},
      {"std_s", finiteOrNull(s.std_s)},
      {"min_s", finiteOrNull(s.min_s)},
      {"median_s", finiteOrNull(s.median_s)},
      {"p95_s", finiteOrNull(s.p95_s)},
      {"max_s", finiteOrNull(s.max_s)},
      {"mean_tree_nodes", s.mean_tree_nodes},
      {"mean_validity_checks", s.mean_validity_checks},
      {"mean_scene_queries", s.mean_scene_queries},
      {"mean_distance_queries", s.mean_distance_queries},
      {"cost_floor_s", ((s.mean_scene_queries - s.mean_distance_queries) * info.clearance_query_us +
                        s.mean_distance_queries * info.distance_query_us) *
                           1e-6},
      {"extra_handoff_plans", s.extra_handoff_plans},
      {"extra_infeasible", s.extra_infeasible},
      {"extra_no_direct_motion", s.extra_no_motion},
      {"extra_missed", s.extra_missed},
      {"executed_ok", s.executed_ok}};
  if (s.noisy) {
    c["misses"] = s.misses;
    c["replans"] = s.replans;
    c["drops"] = s.drops;
    c["mean_replan_s"] = s.mean_replan_s;
  }
  return c;
}

}  // namespace

std::string benchJson(const std::vector<CaseStats>& stats, const std::vector<TrialResult>& results,
                      const BenchRunInfo& info) {
  json cases = json::array();
  for (const CaseStats& s : stats) cases.push_back(caseJson(s, info));
  json trials = json::array();
  for (const TrialResult& r : results) {
    if (!r.finished) continue;
    json t{{"config", r.config},
           {"handoffs_needed", r.handoffs_needed},
           {"trial", r.trial},
           {"problem_seed", r.problem_seed},
           {"planner_seed", r.planner_seed},
           {"solved", r.solved},
           {"time_s", r.time_s},
           {"tree_nodes", r.tree_nodes},
           {"state_checks", r.state_checks},
           {"motion_checks", r.motion_checks},
           {"scene_queries", r.scene_queries},
           {"distance_queries", r.distance_queries},
           {"plan_handoffs", r.plan_handoffs},
           {"routes_planned", r.routes_planned}};
    if (r.direct_states >= 0) {
      t["direct_states"] = r.direct_states;
      t["direct_motions"] = r.direct_motions;
    }
    if (!r.problem_file.empty()) t["problem_file"] = r.problem_file;
    if (r.executed) {
      t["executed_ok"] = r.executed_ok;
      if (!r.failure.empty()) t["failure"] = r.failure;
    }
    if (r.noisy) {
      t["misses"] = r.misses;
      t["replans"] = r.replans;
      t["corrections"] = r.corrections;
      t["dropped"] = r.dropped;
      t["replan_s"] = r.replan_s;
    }
    trials.push_back(t);
  }
  json j{{"format", "needle-regrasp-bench/1"},
         {"config", info.configs},
         {"seed", info.seed},
         {"machine", info.machine},
         {"scene_query_us", info.scene_query_us},
         {"clearance_query_us", info.clearance_query_us},
         {"distance_query_us", info.distance_query_us},
         {"distance_query_share", info.distance_query_share},
         {"full_query_us", info.full_query_us},
         {"planner_threads", info.planner_threads},
         {"cases", cases},
         {"trials", trials}};
  if (!info.problems_dir.empty()) j["problems"] = info.problems_dir;
  return j.dump(2) + "\n";
}

std::string noiseSweepJson(const std::vector<NoiseSweepEntry>& sweep, double observe_mm,
                           double observe_deg, const BenchRunInfo& info) {
  json levels = json::array();
  for (const NoiseSweepEntry& e : sweep) {
    json cases = json::array();
    for (const CaseStats& s : e.stats) cases.push_back(caseJson(s, info));
    levels.push_back({{"level", e.level},
                      {"mode", e.closed_loop ? "closed" : "open"},
                      {"grasp_noise", {e.level, 5 * e.level}},
                      {"observe_noise", {observe_mm, observe_deg}},
                      {"cases", cases}});
  }
  json j{{"format", "needle-regrasp-noise-sweep/1"},
         {"config", info.configs},
         {"seed", info.seed},
         {"machine", info.machine},
         {"levels", levels}};
  if (!info.problems_dir.empty()) j["problems"] = info.problems_dir;
  return j.dump(2) + "\n";
}

std::string stitchBenchJson(const std::vector<StitchTrialResult>& results, unsigned seed,
                            const std::string& machine) {
  using nlohmann::json;
  json trials = json::array();
  int verified = 0, infeasible = 0, n = 0;
  for (const StitchTrialResult& r : results) {
    if (!r.finished) continue;
    ++n;
    verified += r.verified;
    infeasible += r.infeasible;
    json t{{"trial", r.trial},
           {"problem_seed", r.problem_seed},
           {"bite_mm", r.bite_mm},
           {"infeasible", r.infeasible},
           {"holders_feasible", r.holders_feasible}};
    if (!r.infeasible) {
      t["arm"] = r.arm;
      t["grasp"] = r.grasp;
      t["drive_margin"] = r.drive_margin;
      t["solved"] = r.solved;
      t["handoffs"] = r.handoffs;
      t["handoffs_needed"] = r.handoffs_needed;
      t["choice_s"] = r.choice_s;
      t["regrasp_s"] = r.regrasp_s;
      t["drive_s"] = r.drive_s;
      t["time_s"] = r.time_s;
    }
    if (r.executed) {
      t["verified"] = r.verified;
      t["entry_error_mm"] = finiteOrNull(r.entry_error_mm);
      t["exit_error_mm"] = finiteOrNull(r.exit_error_mm);
      t["max_off_circle_mm"] = finiteOrNull(r.max_off_circle_mm);
    }
    if (!r.failure.empty()) t["failure"] = r.failure;
    trials.push_back(t);
  }
  const json j{{"format", "needle-regrasp-stitch-bench/1"},
               {"seed", seed},
               {"machine", machine},
               {"trials_run", n},
               {"infeasible", infeasible},
               {"verified", verified},
               {"trials", trials}};
  return j.dump(2) + "\n";
}

std::string sutureBenchJson(const std::vector<SutureTrialResult>& results, unsigned seed,
                            const std::string& machine) {
  using nlohmann::json;
  json trials = json::array();
  int verified = 0, infeasible = 0, n = 0;
  for (const SutureTrialResult& r : results) {
    if (!r.finished) continue;
    ++n;
    verified += r.verified;
    infeasible += r.infeasible;
    json t{{"trial", r.trial},
           {"throws", r.throws},
           {"bite_mm", r.bite_mm},
           {"spacing_mm", r.spacing_mm},
           {"infeasible", r.infeasible}};
    if (r.problem.empty())
      t["problem_seed"] = r.problem_seed;
    else
      t["problem"] = r.problem;
    if (r.infeasible) t["infeasible_throw"] = r.infeasible_throw;
    if (!r.infeasible) {
      t["solved"] = r.solved;
      t["psi_out"] = r.psi_out;
      t["handoffs"] = r.handoffs;
      t["throw_time_s"] = r.throw_time_s;
      t["choice_s"] = r.choice_s;
      t["regrasp_s"] = r.regrasp_s;
      t["drive_s"] = r.drive_s;
      t["pull_s"] = r.pull_s;
      t["time_s"] = r.time_s;
    }
    if (r.executed) {
      t["verified"] = r.verified;
      t["throws_verified"] = r.throws_verified;
      t["entry_error_mm"] = finiteOrNull(r.entry_error_mm);
      t["exit_error_mm"] = finiteOrNull(r.exit_error_mm);
      t["max_off_circle_mm"] = finiteOrNull(r.max_off_circle_mm);
      t["pull_max_off_circle_mm"] = finiteOrNull(r.pull_off_circle_mm);
      t["pulled_height_mm"] = finiteOrNull(r.pulled_height_mm);
    }
    if (!r.failure.empty()) t["failure"] = r.failure;
    trials.push_back(t);
  }
  const json j{{"format", "needle-regrasp-suture-bench/1"},
               {"seed", seed},
               {"machine", machine},
               {"trials_run", n},
               {"infeasible", infeasible},
               {"verified", verified},
               {"trials", trials}};
  return j.dump(2) + "\n";
}

}  // namespace nr
