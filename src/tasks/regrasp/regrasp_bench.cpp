#include "tasks/regrasp/regrasp_bench.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <iomanip>

#include "io/atomic_file.h"
#include "io/record_json.h"
#include "tasks/regrasp/direct_probe.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "tasks/regrasp/regrasp_report.h"
#include "tasks/regrasp/regrasp_task.h"
#include "world/query_cost.h"

namespace nr {

namespace {

class RegraspTrials : public TrialSet {
 public:
  RegraspTrials(const World& world, const BenchSettings& s);
  size_t count() const override { return jobs_.size(); }
  Trial trial(size_t i) const override;
  bool refusalIsResult(const InputError&) const override { return false; }
  Record result(size_t i, const Trial& t, const TrialOutcome& o) const override;

 private:
  // One trial: of configuration `config` and Table I case `handoffs`, number `trial`; on a given
  // problem, or (null) one drawn from the trial's seed.
  struct Job {
    size_t config;
    int handoffs, trial;
    const Problem* given;
  };
  const World& world_;
  BenchSettings s_;
  std::vector<Job> jobs_;
};

RegraspTrials::RegraspTrials(const World& world, const BenchSettings& s) : world_(world), s_(s) {
  for (size_t c = 0; c < s_.configs.size(); ++c)
    for (int n : s_.cases) {
      if (s_.problems.empty()) {
        for (int t = 0; t < s_.trials; ++t) jobs_.push_back(Job{c, n, t, nullptr});
        continue;
      }
      int trial = 0;
      for (const Problem& p : s_.problems) {
        const StateSpec& goal = regraspGoalOf(p);
        if (handoffCount(world_.grasps, {p.start.arm, p.start.grasp}, {goal.arm, goal.grasp}) == n)
          jobs_.push_back(Job{c, n, trial++, &p});
      }
    }
}

Trial RegraspTrials::trial(size_t i) const {
  const Job& job = jobs_[i];
  Trial t;
  t.config = job.config;
  if (job.given) {
    t.problem = *job.given;
  } else {
    t.problem = drawRegrasp(world_, ProblemGenerator::trialSeed(s_.seed, job.handoffs, job.trial),
                            job.handoffs);
    t.problem.file = "generated";
    if (job.config == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "handoffs%d_trial%03d.json", job.handoffs, job.trial);
      t.save_as = name;
    }
  }
  t.problem.time_limit_s = s_.time_limit_s;
  return t;
}

Record RegraspTrials::result(size_t i, const Trial& t, const TrialOutcome& o) const {
  const Job& job = jobs_[i];
  TrialResult r;
  r.config = s_.configs[job.config].name;
  r.handoffs_needed = job.handoffs;
  r.trial = job.trial;
  if (job.given)
    r.problem_file = t.problem.file;
  else
    r.problem_seed = ProblemGenerator::trialSeed(s_.seed, job.handoffs, job.trial);
  r.planner_seed = t.problem.seed;
  if (!o.run) return TrialResult::fields().every(r);  // not a result: `finished` stays false
  const RunOutcome& run = *o.run;
  const PlanningResult& pr = run.planning;
  r.solved = pr.solved;
  r.time_s = pr.time_s;
  r.tree_nodes = pr.tree_nodes;
  r.state_checks = pr.state_checks;
  r.motion_checks = pr.motion_checks;
  r.scene_queries = pr.scene_queries;
  r.distance_queries = pr.distance_queries;
  r.plan_handoffs = pr.handoffs();
  r.routes_planned = pr.routes_planned;
  if (pr.solved && r.plan_handoffs > job.handoffs) {
    // More handoffs than Table I's N: was a direct way there to find?
    const DirectProbe probe = probeDirect(world_, run.start, run.goal, 20000, r.planner_seed);
    r.direct_states = probe.states;
    r.direct_motions = probe.motions;
  }
  if (run.verdict) {
    r.executed = true;
    r.executed_ok = run.verified();
    r.failure = run.firstFailure();
  }
  if (run.uncertainty) {
    r.noisy = true;
    r.dropped = run.uncertainty->dropped;
    r.misses = run.uncertainty->misses;
    r.replans = run.uncertainty->replans;
    r.corrections = run.uncertainty->corrections;
    r.replan_s = run.uncertainty->replan_time_s;
  }
  // An interrupted solve is not a result.
  r.finished = !(o.stopped && !pr.solved);
  return TrialResult::fields().every(r);
}

class RegraspBench : public Bench {
 public:
  explicit RegraspBench(const BenchOptions& o) : Bench(o) {}
  void check(const BenchOptions&) const override {}
  void begin(const World& world) override {
    cost_ = measureQueryCost(world, costModelSamples(world, 2000, 12345));
    started_ = std::time(nullptr);
  }
  void run(const TrialRunner& runner, const std::atomic<bool>& stop) override;
  void finish(std::vector<Record> records, double total_s) override;
  void print(std::ostream& out) const override;
  void write() const override;

 private:
  std::vector<TrialResult> read(const std::vector<Record>& records) const;
  void printCostModel(std::ostream& out) const;
  void printRun(std::ostream& out) const;
  Record resultsRecord() const;
  Record sweepRecord() const;
  std::vector<TrialResult> results_;
  std::vector<CaseStats> stats_;
  std::vector<NoiseSweepEntry> sweep_;
  QueryCost cost_;
  double distance_share_ = 0;  // of the run's scene queries, those with distances
  std::time_t started_ = 0;
  double total_s_ = 0;
};

std::vector<TrialResult> RegraspBench::read(const std::vector<Record>& records) const {
  std::vector<TrialResult> out;
  for (const Record& r : records) out.push_back(TrialResult::fields().read(r));
  return out;
}

void RegraspBench::run(const TrialRunner& runner, const std::atomic<bool>& stop) {
  if (o_.noise_levels.empty()) return Bench::run(runner, stop);
  // Every level closed-loop and open-loop on the same problems with the same draws (each
  // problem's own seed drives its noise).
  const int parts = static_cast<int>(o_.noise_levels.size()) * 2;
  int part = 0;
  for (double level : o_.noise_levels)
    for (bool closed : {true, false}) {
      if (stop) return;
      BenchSettings at = o_.s;
      at.noise.on = true;
      at.noise.grasp_mm = level;
      at.noise.grasp_deg = 5 * level;
      at.noise.perturbation_rad.reset();
      at.noise.closed_loop = closed;
      const std::vector<TrialResult> results = read(runner(at, part++, parts));
      if (stop) return;
      sweep_.push_back(NoiseSweepEntry{level, closed, summarize(results)});
    }
}

void RegraspBench::finish(std::vector<Record> records, double total_s) {
  results_ = read(records);
  total_s_ = total_s;
  stats_ = summarize(results_);
  // The planner asks two kinds of query; one of its queries costs their mix in this run.
  double all = 0, with_distances = 0;
  for (const TrialResult& r : results_)
    if (r.finished) {
      all += static_cast<double>(r.scene_queries);
      with_distances += static_cast<double>(r.distance_queries);
    }
  distance_share_ = all > 0 ? with_distances / all : 0;
  for (CaseStats& c : stats_) {
    c.cost_floor_s = ((c.mean_scene_queries - c.mean_distance_queries) * cost_.clearance_query_us +
                      c.mean_distance_queries * cost_.distance_query_us) *
                     1e-6;
    // The floor counts every trial's queries and the mean times only the solved ones: the
    // share is theirs only when every trial was solved.
    c.overhead_share =
        c.successes == c.trials && c.mean_s > 0 ? 1 - c.cost_floor_s / c.mean_s : std::nan("");
  }
}

void RegraspBench::printCostModel(std::ostream& out) const {
  out << std::fixed << std::setprecision(2) << "\ncost model, measured now: a planner query "
      << cost_.planner_query_us(distance_share_) << " us (validity " << cost_.clearance_query_us
      << " us, with distances " << cost_.distance_query_us << " us, " << std::setprecision(0)
      << 100 * distance_share_ << std::setprecision(2) << "% of them); a full-model query "
      << cost_.full_query_us << " us\n";
  for (const CaseStats& c : stats_) {
    out << "  " << c.config << ", " << c.handoffs << " handoffs: " << c.mean_scene_queries
        << " queries/solve (" << c.mean_distance_queries
        << " with distances) = " << c.cost_floor_s * 1e3 << " ms floor; measured mean "
        << c.mean_s * 1e3 << " ms";
    if (std::isfinite(c.overhead_share))
      out << ", " << std::setprecision(0) << 100 * c.overhead_share << std::setprecision(2)
          << "% of it beyond the queries";
    out << "\n";
  }
}

void RegraspBench::printRun(std::ostream& out) const {
  const BenchSettings& s = o_.s;
  out << "machine: " << o_.machine << "\n";
  if (s.problems.empty())
    out << "seed " << s.seed << ", " << s.trials << " trials per case";
  else
    out << s.problems.size() << " problems from " << o_.given_dir;
  out << ", limit " << s.time_limit_s << " s, " << s.threads << " thread(s), " << o_.planner_threads
      << " planner thread(s) per solve\n\n";
  printTable(out, stats_, s.execute);
  printCostModel(out);
  int at_limit = 0;
  double overshoot = 0;
  for (const TrialResult& r : results_)
    if (r.finished && !r.solved) {
      ++at_limit;
      overshoot = std::max(overshoot, r.time_s - s.time_limit_s);
    }
  if (at_limit > 0)
    out << "\n"
        << at_limit
        << " solves ended at the time limit; the most any ran past it: " << overshoot * 1e3
        << " ms\n";
  if (o_.config != "both") return;
  out << "\npaper / default:\n";
  for (const CaseStats& p : stats_)
    for (const CaseStats& d : stats_)
      if (p.config == "paper" && d.config == "default" && p.handoffs == d.handoffs)
        out << "  " << p.handoffs << " handoffs: mean " << p.mean_s / d.mean_s << "x, median "
            << p.median_s / d.median_s << "x\n";
}

void RegraspBench::print(std::ostream& out) const {
  if (o_.noise_levels.empty()) return printRun(out);
  out << "machine: " << o_.machine << "\n";
  printNoiseSweep(out, sweep_);
}

Record RegraspBench::resultsRecord() const {
  ValueList cases, trials;
  for (const CaseStats& c : stats_) cases.push_back(CaseStats::fields().write(c));
  for (const TrialResult& r : results_)
    if (r.finished) trials.push_back(TrialResult::fields().write(r));
  Record j{{"format", "needle-regrasp-bench/1"},
           {"config", o_.config},
           {"seed", o_.s.seed},
           {"machine", o_.machine},
           {"scene_query_us", cost_.planner_query_us(distance_share_)},
           {"clearance_query_us", cost_.clearance_query_us},
           {"distance_query_us", cost_.distance_query_us},
           {"distance_query_share", distance_share_},
           {"full_query_us", cost_.full_query_us},
           {"planner_threads", o_.planner_threads},
           {"cases", cases},
           {"trials", trials}};
  if (!o_.given_dir.empty()) j.emplace_back("problems", o_.given_dir);
  return j;
}

Record RegraspBench::sweepRecord() const {
  ValueList levels;
  for (const NoiseSweepEntry& e : sweep_) {
    ValueList cases;
    for (const CaseStats& c : e.stats) cases.push_back(CaseStats::fields().write(c));
    levels.push_back(
        Record{{"level", e.level},
               {"mode", e.closed_loop ? "closed" : "open"},
               {"grasp_noise", ValueList{e.level, 5 * e.level}},
               {"observe_noise", ValueList{o_.s.noise.observe_mm, o_.s.noise.observe_deg}},
               {"cases", cases}});
  }
  Record j{{"format", "needle-regrasp-noise-sweep/1"},
           {"config", o_.config},
           {"seed", o_.s.seed},
           {"machine", o_.machine},
           {"levels", levels}};
  if (!o_.given_dir.empty()) j.emplace_back("problems", o_.given_dir);
  return j;
}

void RegraspBench::write() const {
  const bool sweep = !o_.noise_levels.empty();
  if (!o_.out.empty())
    writeFileAtomically(o_.out, recordText(sweep ? sweepRecord() : resultsRecord()));
  if (sweep) {
    if (!o_.plot.empty()) writeFileAtomically(o_.plot, noiseSweepSvg(sweep_));
    return;
  }
  if (!o_.ompl_log.empty()) {
    OmplLogInfo info;
    info.host = o_.machine.substr(0, o_.machine.find(','));
    info.cpu = o_.machine;
    info.setup = "needle regrasp, configs " + o_.config + ", cases " + o_.handoffs;
    char when[32];
    std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%S", std::gmtime(&started_));
    info.start_time = when;
    info.seed = o_.s.seed;
    info.time_limit_s = o_.s.time_limit_s;
    info.total_s = total_s_;
    info.runs_per_planner = o_.s.trials;
    writeFileAtomically(o_.ompl_log, omplBenchmarkLog(results_, info));
  }
  if (!o_.plot.empty()) writeFileAtomically(o_.plot, planningTimeSvg(results_, o_.s.time_limit_s));
}

}  // namespace

std::unique_ptr<TrialSet> regraspTrials(const World& world, const BenchSettings& s) {
  return std::make_unique<RegraspTrials>(world, s);
}

std::unique_ptr<Bench> regraspBench(const BenchOptions& o) {
  return std::make_unique<RegraspBench>(o);
}

}  // namespace nr
