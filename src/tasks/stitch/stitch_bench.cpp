#include "tasks/stitch/stitch_bench.h"

#include <algorithm>
#include <iomanip>

#include "core/stats.h"
#include "tasks/stitch/stitch_task.h"
#include "world/problem_generator.h"

namespace nr {

Problem drawStitch(const World& world, unsigned seed, const StitchDrawParams& params) {
  ProblemGenerator gen(world, seed);
  const TissuePad* pad = nullptr;
  Problem p = gen.drawPadStart("stitch", &pad);
  const double bite = gen.drawBetween(params.min_bite_m, params.max_bite_m);
  const Eigen::Vector3d u = gen.drawDirection(*pad);
  const Eigen::Vector3d mid = gen.drawOnPad(*pad, params.within_m - bite / 2);
  auto g = std::make_shared<StitchGoal>();
  g->spec.entry = mid - bite / 2 * u;
  g->spec.exit = mid + bite / 2 * u;
  g->spec.normal = pad->normal;
  p.goal = g;
  p.seed = gen.drawSeed();
  return p;
}

namespace {

bool never(const StitchTrialResult&) { return false; }

// Case 0 of the trial seed mix: stitch problems never repeat a regrasp one.
constexpr int kStitchCase = 0;

class StitchTrials : public TrialSet {
 public:
  StitchTrials(const World& world, const BenchSettings& s) : world_(world), s_(s) {
    requireTissuePad(world, "--stitch", "stitch");
  }
  size_t count() const override { return static_cast<size_t>(s_.trials); }
  Trial trial(size_t i) const override {
    const unsigned seed = ProblemGenerator::trialSeed(s_.seed, kStitchCase, int(i));
    StitchDrawParams draw;
    draw.min_bite_m = s_.bite_min_m;
    draw.max_bite_m = s_.bite_max_m;
    Trial t = Trial::drawn(drawStitch(world_, seed, draw), "stitch", i);
    t.problem.time_limit_s = s_.time_limit_s;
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

class StitchBench : public ResultsBench<StitchTrialResult> {
 public:
  explicit StitchBench(const BenchOptions& o) : ResultsBench(o, "needle-regrasp-stitch-bench/1") {}
  void check(const BenchOptions& o) const override {
    refuseFlags(o, "--stitch",
                {"--problems", "--ompl-log", "--plot", "--config both", "--handoffs",
                 "--noise-sweep", "--throws"});
  }
  void print(std::ostream& out) const override {
    out << "machine: " << o_.machine << "\n"
        << "stitches in " << o_.scene << ", seed " << o_.s.seed << ", bites "
        << 1e3 * o_.s.bite_min_m << "-" << 1e3 * o_.s.bite_max_m << " mm";
    printSettings(out, o_);
    printStitchSummary(out, results_, o_.s.execute);
  }
};

}  // namespace

const FieldTable<StitchTrialResult>& StitchTrialResult::fields() {
  using S = StitchTrialResult;
  auto feasible = [](const S& r) { return !r.infeasible; };
  auto executed = [](const S& r) { return r.executed; };
  static const FieldTable<S> t =
      FieldTable<S>()
          .add({{"trial", &S::trial}, {"problem_seed", &S::problem_seed}, {"bite_mm", &S::bite_mm}})
          .add("finished", &S::finished)
          .when(never)
          .add({{"infeasible", &S::infeasible}, {"holders_feasible", &S::holders_feasible}})
          .when(feasible, {{"arm", &S::arm}, {"grasp", &S::grasp}})
          .when(feasible, {{"drive_margin", &S::drive_margin}, {"solved", &S::solved}})
          .when(feasible, {{"handoffs", &S::handoffs}, {"handoffs_needed", &S::handoffs_needed}})
          .when(feasible, {{"choice_s", &S::choice_s}, {"regrasp_s", &S::regrasp_s}})
          .when(feasible, {{"drive_s", &S::drive_s}, {"time_s", &S::time_s}})
          .add("executed", &S::executed)
          .when(never)
          .when(executed, {{"verified", &S::verified}, {"entry_error_mm", &S::entry_error_mm}})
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

}  // namespace nr
