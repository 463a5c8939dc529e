#include "tasks/regrasp/regrasp_results.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/stats.h"

namespace nr {

namespace {

bool never(const TrialResult&) { return false; }

}  // namespace

const FieldTable<TrialResult>& TrialResult::fields() {
  using T = TrialResult;
  auto noisy = [](const T& r) { return r.noisy; };
  static const FieldTable<T> t =
      FieldTable<T>()
          .add({{"config", &T::config}, {"handoffs_needed", &T::handoffs_needed}})
          .add({{"trial", &T::trial}, {"problem_seed", &T::problem_seed}})
          .add("planner_seed", &T::planner_seed)
          .add("problem_file", &T::problem_file)
          .when([](const T& r) { return !r.problem_file.empty(); })
          .add("finished", &T::finished)
          .when(never)
          .add({{"solved", &T::solved}, {"time_s", &T::time_s}, {"tree_nodes", &T::tree_nodes}})
          .add({{"state_checks", &T::state_checks}, {"motion_checks", &T::motion_checks}})
          .add({{"scene_queries", &T::scene_queries}, {"distance_queries", &T::distance_queries}})
          .add({{"plan_handoffs", &T::plan_handoffs}, {"routes_planned", &T::routes_planned}})
          .add("direct_states", &T::direct_states)
          .when([](const T& r) { return r.direct_states >= 0; })
          .add("direct_motions", &T::direct_motions)
          .when([](const T& r) { return r.direct_states >= 0; })
          .add("executed", &T::executed)
          .when(never)
          .add("executed_ok", &T::executed_ok)
          .when([](const T& r) { return r.executed; })
          .add("failure", &T::failure)
          .when([](const T& r) { return r.executed && !r.failure.empty(); })
          .add("noisy", &T::noisy)
          .when(never)
          .when(noisy, {{"misses", &T::misses}, {"replans", &T::replans}})
          .when(noisy, {{"corrections", &T::corrections}, {"dropped", &T::dropped}})
          .add("replan_s", &T::replan_s)
          .when(noisy);
  return t;
}

const FieldTable<CaseStats>& CaseStats::fields() {
  using C = CaseStats;
  auto noisy = [](const C& s) { return s.noisy; };
  static const FieldTable<C> t =
      FieldTable<C>()
          .add({{"config", &C::config}, {"handoffs", &C::handoffs}, {"trials", &C::trials}})
          .add({{"successes", &C::successes}, {"mean_s", &C::mean_s}, {"std_s", &C::std_s}})
          .add({{"min_s", &C::min_s}, {"median_s", &C::median_s}, {"p95_s", &C::p95_s}})
          .add({{"max_s", &C::max_s}, {"mean_tree_nodes", &C::mean_tree_nodes}})
          .add("mean_validity_checks", &C::mean_validity_checks)
          .add("mean_scene_queries", &C::mean_scene_queries)
          .add("mean_distance_queries", &C::mean_distance_queries)
          .add({{"cost_floor_s", &C::cost_floor_s}, {"overhead_share", &C::overhead_share}})
          .add("extra_handoff_plans", &C::extra_handoff_plans)
          .add("extra_infeasible", &C::extra_infeasible)
          .add("extra_no_direct_motion", &C::extra_no_motion)
          .add({{"extra_missed", &C::extra_missed}, {"executed_ok", &C::executed_ok}})
          .when(noisy, {{"misses", &C::misses}, {"replans", &C::replans}, {"drops", &C::drops}})
          .add("mean_replan_s", &C::mean_replan_s)
          .when(noisy);
  return t;
}

std::vector<CaseStats> summarize(const std::vector<TrialResult>& results) {
  std::vector<CaseStats> out;
  std::map<std::pair<std::string, int>, size_t> index;
  std::vector<std::vector<double>> times;
  for (const TrialResult& r : results) {
    if (!r.finished) continue;
    const auto key = std::make_pair(r.config, r.handoffs_needed);
    if (!index.count(key)) {
      index[key] = out.size();
      CaseStats s;
      s.config = r.config;
      s.handoffs = r.handoffs_needed;
      out.push_back(s);
      times.emplace_back();
    }
    const size_t i = index[key];
    CaseStats& s = out[i];
    ++s.trials;
    s.mean_tree_nodes += r.tree_nodes;
    s.mean_validity_checks += static_cast<double>(r.state_checks + r.motion_checks);
    s.mean_scene_queries += static_cast<double>(r.scene_queries);
    s.mean_distance_queries += static_cast<double>(r.distance_queries);
    if (r.solved) {
      ++s.successes;
      times[i].push_back(r.time_s);
      if (r.plan_handoffs > r.handoffs_needed) {
        ++s.extra_handoff_plans;
        if (r.direct_states == 0)
          ++s.extra_infeasible;
        else if (r.direct_motions == 0)
          ++s.extra_no_motion;
        else if (r.direct_motions > 0)
          ++s.extra_missed;
      }
    }
    if (r.executed) ++s.executed;
    if (r.executed_ok) ++s.executed_ok;
    if (r.noisy) {
      s.noisy = true;
      s.misses += r.misses;
      s.replans += r.replans;
      s.drops += r.dropped;
      s.mean_replan_s += r.replan_s;
    }
  }
  for (size_t i = 0; i < out.size(); ++i) {
    CaseStats& s = out[i];
    const std::vector<double>& t = times[i];
    if (s.trials > 0) {
      s.mean_tree_nodes /= s.trials;
      s.mean_validity_checks /= s.trials;
      s.mean_scene_queries /= s.trials;
      s.mean_distance_queries /= s.trials;
      s.mean_replan_s /= s.trials;
    }
    if (t.empty()) {
      s.mean_s = s.std_s = s.min_s = s.median_s = s.p95_s = s.max_s = std::nan("");
      continue;
    }
    double sum = 0;
    for (double x : t) sum += x;
    s.mean_s = sum / static_cast<double>(t.size());
    double var = 0;
    for (double x : t) var += (x - s.mean_s) * (x - s.mean_s);
    s.std_s = t.size() > 1 ? std::sqrt(var / static_cast<double>(t.size() - 1)) : 0.0;
    s.min_s = *std::min_element(t.begin(), t.end());
    s.max_s = *std::max_element(t.begin(), t.end());
    s.median_s = quantile(t, 0.5);
    s.p95_s = quantile(t, 0.95);
  }
  return out;
}

}  // namespace nr
