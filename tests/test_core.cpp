// The plain data and statistics of core: quantiles and the per-case summary of benchmark
// trials, checked against numbers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "core/bench_results.h"
#include "core/plan.h"

namespace nr {
namespace {

TEST(Quantile, InterpolatesBetweenClosestRanks) {
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  EXPECT_DOUBLE_EQ(quantile({3.0}, 0.95), 3.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);  // unsorted input
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 1.0), 4.0);
  // Position 0.95 * 4 = 3.8 between 4 and 5.
  EXPECT_NEAR(quantile({1, 2, 3, 4, 5}, 0.95), 4.8, 1e-12);
}

TrialResult trial(const std::string& config, int n, bool solved, double t, int handoffs = -1) {
  TrialResult r;
  r.config = config;
  r.handoffs_needed = n;
  r.finished = true;
  r.solved = solved;
  r.time_s = t;
  r.plan_handoffs = handoffs < 0 ? n : handoffs;
  r.tree_nodes = 10;
  r.state_checks = 100;
  r.motion_checks = 20;
  r.scene_queries = 1000;
  return r;
}

TEST(Summarize, GroupsByConfigAndCaseAndCountsOnlyFinishedTrials) {
  std::vector<TrialResult> results = {
      trial("default", 1, true, 0.01), trial("default", 1, true, 0.03, 3),
      trial("default", 1, false, 60.0), trial("paper", 1, true, 0.5),
      trial("default", 2, true, 0.02)};
  TrialResult unfinished = trial("default", 1, true, 99.0);
  unfinished.finished = false;
  results.push_back(unfinished);
  results[0].executed = results[1].executed = true;
  results[0].executed_ok = true;

  const std::vector<CaseStats> s = summarize(results);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].config, "default");
  EXPECT_EQ(s[0].handoffs, 1);
  EXPECT_EQ(s[0].trials, 3) << "the unfinished trial is not counted";
  EXPECT_EQ(s[0].successes, 2);
  EXPECT_DOUBLE_EQ(s[0].mean_s, 0.02) << "times of solved trials only";
  EXPECT_NEAR(s[0].std_s, std::sqrt(0.0002), 1e-15);  // sample deviation of {0.01, 0.03}
  EXPECT_DOUBLE_EQ(s[0].min_s, 0.01);
  EXPECT_DOUBLE_EQ(s[0].max_s, 0.03);
  EXPECT_DOUBLE_EQ(s[0].median_s, 0.02);
  EXPECT_EQ(s[0].extra_handoff_plans, 1);
  EXPECT_EQ(s[0].executed, 2);
  EXPECT_EQ(s[0].executed_ok, 1);
  EXPECT_DOUBLE_EQ(s[0].mean_validity_checks, 120.0);
  EXPECT_DOUBLE_EQ(s[0].mean_scene_queries, 1000.0);
  EXPECT_EQ(s[1].config, "paper");
  EXPECT_EQ(s[1].std_s, 0.0) << "one time has no spread";
  EXPECT_EQ(s[2].handoffs, 2);

  const std::vector<CaseStats> none = summarize({trial("default", 3, false, 60.0)});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(std::isnan(none[0].mean_s));
  EXPECT_TRUE(std::isnan(none[0].median_s));
}

TEST(HybridPath, CountsAHandoffAtEachChangeOfHolder) {
  std::vector<HybridState> path(4);
  path[0].held = {1, 0};
  path[1].held = {1, 0};  // a transfer
  path[2].held = {2, 3};
  path[3].held = {1, 100};
  EXPECT_EQ(countHandoffs(path), 2);
  EXPECT_EQ(countHandoffs({}), 0);
}

}  // namespace
}  // namespace nr
