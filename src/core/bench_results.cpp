#include "core/bench_results.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace nr {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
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
