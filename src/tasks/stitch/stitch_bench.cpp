#include "tasks/stitch/stitch_bench.h"

#include <algorithm>
#include <cstdio>
#include <iomanip>

#include "core/stats.h"
#include "io/atomic_file.h"
#include "io/record_json.h"
#include "tasks/stitch/stitch_task.h"

namespace nr {

namespace {

bool never(const StitchTrialResult&) { return false; }

// Case 0 of the trial seed mix: stitch problems never repeat a regrasp one.
constexpr int kStitchCase = 0;

class StitchTrials : public TrialSet {
 public:
  StitchTrials(const World& world, const BenchSettings& s) : world_(world), s_(s) {
    if (!world.scene->tissuePad())
      throw InputError(world.scene->path(), "--stitch", "the scene has no tissue_pad to stitch");
  }
  size_t count() const override { return static_cast<size_t>(s_.trials); }
  Trial trial(size_t i) const override {
    Trial t;
    t.problem = drawStitch(world_, ProblemGenerator::trialSeed(s_.seed, kStitchCase, int(i)));
    t.problem.file = "stitch trial " + std::to_string(i);
    t.problem.time_limit_s = s_.time_limit_s;
    char name[64];
    std::snprintf(name, sizeof(name), "stitch_trial%03zu.json", i);
    t.save_as = name;
    return t;
  }
  // The generator's start is valid by construction: what is refused is the stitch itself.
  bool refusalIsResult(const InputError&) const override { return true; }
  Record result(size_t i, const Trial& t, const TrialOutcome& o) const override;

 private:
  const World& world_;
  BenchSettings s_;
};

Record StitchTrials::result(size_t i, const Trial& t, const TrialOutcome& o) const {
  StitchTrialResult r;
  r.trial = static_cast<int>(i);
  r.problem_seed = ProblemGenerator::trialSeed(s_.seed, kStitchCase, r.trial);
  const StitchSpec& spec = t.problem.goalAs<StitchGoal>().spec;
  r.bite_mm = 1e3 * (spec.exit - spec.entry).norm();
  if (o.refused) {
    r.infeasible = true;
    r.failure = o.refused->what();
    r.finished = true;
  }
  if (!o.run) return StitchTrialResult::fields().every(r);
  const RunOutcome& run = *o.run;
  const StitchRun& sr = dynamic_cast<const StitchRun&>(*o.task);
  const StitchChoice& c = *sr.choice();
  r.holders_feasible = c.feasible();
  r.arm = c.chosen().held.arm;
  r.grasp = c.chosen().held.grasp;
  r.drive_margin = c.chosen().margin;
  r.handoffs_needed = run.handoffs_needed;
  r.solved = run.planning.solved;
  r.handoffs = run.planning.handoffs();
  r.choice_s = c.choice_time_s;
  r.regrasp_s = run.planning.time_s;
  r.drive_s = c.drive_time_s;
  r.time_s = r.choice_s + r.regrasp_s + r.drive_s;
  if (!r.solved) r.failure = "no regrasp plan within the time limit";
  if (run.verdict) {
    r.executed = true;
    r.verified = run.verified();
    const std::vector<DriveMeasure> m = sr.measured();
    r.entry_error_mm = m.empty() ? NAN : m.front().entry_error_mm;
    r.exit_error_mm = m.empty() ? NAN : m.front().exit_error_mm;
    r.max_off_circle_mm = m.empty() ? NAN : m.front().max_off_circle_mm;
    if (!r.verified) r.failure = run.firstFailure();
  } else if (r.solved && run.check && !run.check->ok) {
    r.failure = run.firstFailure();
  }
  r.finished = !(o.stopped && !r.solved);
  return StitchTrialResult::fields().every(r);
}

class StitchBench : public Bench {
 public:
  explicit StitchBench(const BenchOptions& o) : Bench(o) {}
  void check(const BenchOptions& o) const override {
    refuseFlags(o, "--stitch",
                {"--problems", "--ompl-log", "--plot", "--config both", "--handoffs",
                 "--noise-sweep", "--throws"});
  }
  void finish(std::vector<Record> records, double) override {
    results_.clear();
    for (const Record& r : records) results_.push_back(StitchTrialResult::fields().read(r));
  }
  void print(std::ostream& out) const override {
    out << "machine: " << o_.machine << "\n"
        << "stitches in " << o_.scene << ", seed " << o_.s.seed;
    printSettings(out, o_);
    printStitchSummary(out, results_, o_.s.execute);
  }
  void write() const override;

 private:
  std::vector<StitchTrialResult> results_;
};

void StitchBench::write() const {
  if (o_.out.empty()) return;
  ValueList trials;
  int verified = 0, infeasible = 0, n = 0;
  for (const StitchTrialResult& r : results_) {
    if (!r.finished) continue;
    ++n;
    verified += r.verified;
    infeasible += r.infeasible;
    trials.push_back(StitchTrialResult::fields().write(r));
  }
  const Record j{{"format", "needle-regrasp-stitch-bench/1"},
                 {"seed", o_.s.seed},
                 {"machine", o_.machine},
                 {"trials_run", n},
                 {"infeasible", infeasible},
                 {"verified", verified},
                 {"trials", trials}};
  writeFileAtomically(o_.out, recordText(j));
}

}  // namespace

const FieldTable<StitchTrialResult>& StitchTrialResult::fields() {
  using S = StitchTrialResult;
  auto feasible = [](const S& r) { return !r.infeasible; };
  auto executed = [](const S& r) { return r.executed; };
  static const FieldTable<S> t = FieldTable<S>()
                                     .add("trial", &S::trial)
                                     .add("problem_seed", &S::problem_seed)
                                     .add("bite_mm", &S::bite_mm)
                                     .add("finished", &S::finished)
                                     .when(never)
                                     .add("infeasible", &S::infeasible)
                                     .add("holders_feasible", &S::holders_feasible)
                                     .add("arm", &S::arm)
                                     .when(feasible)
                                     .add("grasp", &S::grasp)
                                     .when(feasible)
                                     .add("drive_margin", &S::drive_margin)
                                     .when(feasible)
                                     .add("solved", &S::solved)
                                     .when(feasible)
                                     .add("handoffs", &S::handoffs)
                                     .when(feasible)
                                     .add("handoffs_needed", &S::handoffs_needed)
                                     .when(feasible)
                                     .add("choice_s", &S::choice_s)
                                     .when(feasible)
                                     .add("regrasp_s", &S::regrasp_s)
                                     .when(feasible)
                                     .add("drive_s", &S::drive_s)
                                     .when(feasible)
                                     .add("time_s", &S::time_s)
                                     .when(feasible)
                                     .add("executed", &S::executed)
                                     .when(never)
                                     .add("verified", &S::verified)
                                     .when(executed)
                                     .add("entry_error_mm", &S::entry_error_mm)
                                     .when(executed)
                                     .add("exit_error_mm", &S::exit_error_mm)
                                     .when(executed)
                                     .add("max_off_circle_mm", &S::max_off_circle_mm)
                                     .when(executed)
                                     .add("failure", &S::failure)
                                     .when([](const S& r) { return !r.failure.empty(); });
  return t;
}

std::unique_ptr<TrialSet> stitchTrials(const World& world, const BenchSettings& s) {
  return std::make_unique<StitchTrials>(world, s);
}

std::unique_ptr<Bench> stitchBench(const BenchOptions& o) {
  return std::make_unique<StitchBench>(o);
}

void printStitchSummary(std::ostream& out, const std::vector<StitchTrialResult>& results,
                        bool executed) {
  int n = 0, infeasible = 0, solved = 0, verified = 0;
  std::vector<double> holders, margin, total, choice, regrasp, drive, entry, exit, off;
  for (const StitchTrialResult& r : results) {
    if (!r.finished) continue;
    ++n;
    infeasible += r.infeasible;
    holders.push_back(r.holders_feasible);
    if (r.infeasible) continue;
    margin.push_back(r.drive_margin);
    if (!r.solved) continue;
    ++solved;
    total.push_back(1e3 * r.time_s);
    choice.push_back(1e3 * r.choice_s);
    regrasp.push_back(1e3 * r.regrasp_s);
    drive.push_back(1e3 * r.drive_s);
    if (r.executed) {
      verified += r.verified;
      entry.push_back(r.entry_error_mm);
      exit.push_back(r.exit_error_mm);
      off.push_back(r.max_off_circle_mm);
    }
  }
  auto row = [&](const char* what, const std::vector<double>& v, int precision) {
    const Spread sp = spreadOf(v);
    out << "  " << std::left << std::setw(34) << what << std::right << std::fixed
        << std::setprecision(precision) << "median " << std::setw(8) << sp.median << "   min "
        << std::setw(8) << sp.min << "   max " << std::setw(8) << sp.max << "\n";
  };
  out << n << " stitches: " << (n - infeasible) << " feasible, " << solved << " regrasps planned";
  if (executed) out << ", " << verified << " executed and verified";
  out << "\n";
  row("holders feasible per stitch", holders, 0);
  row("chosen drive margin", margin, 3);
  double mean = 0;
  for (double t : total) mean += t / static_cast<double>(total.size());
  row("planning time, ms (all three)", total, 2);
  out << "    mean " << std::setprecision(2) << mean << " ms; of it:\n";
  row("  choosing the holder, ms", choice, 2);
  row("  the regrasp, ms", regrasp, 2);
  row("  the drive, ms", drive, 3);
  if (executed) {
    out << "executed (mm):\n";
    row("tip from the entry", entry, 3);
    row("tip from the exit", exit, 3);
    row("needle off its circle in tissue", off, 3);
  }
  bool header = false;
  for (const StitchTrialResult& r : results) {
    if (!r.finished) continue;
    const bool miss = r.infeasible || !r.solved || (executed && !r.verified);
    if (!miss) continue;
    if (!header) out << "misses:\n";
    header = true;
    out << "  trial " << r.trial << " (bite " << std::setprecision(1) << r.bite_mm << " mm): "
        << (r.infeasible ? "infeasible stitch: "
            : !r.solved  ? "planner miss: "
                         : "not verified: ")
        << r.failure << "\n";
  }
}

std::unique_ptr<TrialSet> StitchTask::trials(const World& world, const BenchSettings& s) const {
  return stitchTrials(world, s);
}

std::unique_ptr<Bench> StitchTask::bench(const BenchOptions& o) const { return stitchBench(o); }

}  // namespace nr
