#include "tasks/suture/suture_bench.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>

#include "core/stats.h"
#include "tasks/suture/suture_task.h"
#include "world/problem_generator.h"

namespace nr {

Problem drawSuture(const World& world, unsigned seed, const SutureDrawParams& params) {
  ProblemGenerator gen(world, seed);
  const TissuePad* pad = nullptr;
  Problem p = gen.drawPadStart("suture", &pad);
  SutureGoal::Wound w;
  w.throws = params.throws;
  const Eigen::Vector3d d = gen.drawDirection(*pad);
  const Eigen::Vector3d mid = gen.drawOnPad(*pad, params.within_m);
  const double spacing = gen.drawBetween(params.min_spacing_m, params.max_spacing_m);
  w.bite = gen.drawBetween(params.min_bite_m, params.max_bite_m);
  // The throws span the wound, centred on its midpoint; one throw sits at `from`, and `to`
  // only gives the wound its direction.
  const double half = 0.5 * spacing * (params.throws - 1);
  w.from = mid - half * d;
  w.to = params.throws > 1 ? mid + half * d : mid + spacing * d;
  auto g = std::make_shared<SutureGoal>();
  g->normal = pad->normal;
  g->wound = w;
  g->throws = throwsAlong(w, g->normal);
  p.goal = g;
  p.seed = gen.drawSeed();
  return p;
}

namespace {

bool never(const SutureTrialResult&) { return false; }

// The case number in a suture trial's problem seed (ProblemGenerator::trialSeed): the regrasp
// cases are 1-3 and the stitch's 0.
constexpr int kSutureCase = 4;

class SutureTrials : public TrialSet {
 public:
  SutureTrials(const World& world, const BenchSettings& s) : world_(world), s_(s) {
    requireTissuePad(world, "--suture", "suture");
    // Given problems are refused before the first trial when they are not sutures the pad can
    // take; a throw no pair can make is a result (an infeasible wound), not bad input.
    for (const Problem& p : s_.problems) {
      if (std::string(p.goal->task()) != SutureGoal::kTask)
        throw InputError(p.file, "goal", "is not a suture goal; --suture runs sutures");
      validateSuture(world, p.goalAs<SutureGoal>(), p.file);
    }
  }
  size_t count() const override {
    return s_.problems.empty() ? static_cast<size_t>(s_.trials) : s_.problems.size();
  }
  Trial trial(size_t i) const override;
  bool refusalIsResult(const InputError& e) const override {
    return dynamic_cast<const InfeasibleThrow*>(&e) != nullptr;
  }
  Record result(size_t i, const Trial& t, const TrialOutcome& o) const override;

 private:
  const World& world_;
  BenchSettings s_;
};

Trial SutureTrials::trial(size_t i) const {
  Trial t;
  if (!s_.problems.empty()) {
    t.problem = s_.problems[i];
  } else {
    SutureDrawParams draw;
    draw.throws = s_.throws;
    const unsigned seed = ProblemGenerator::trialSeed(s_.seed, kSutureCase, int(i));
    t = Trial::drawn(drawSuture(world_, seed, draw), "suture", i);
  }
  t.problem.time_limit_s = s_.time_limit_s;
  return t;
}

// What the run planned, per throw and by part.
void recordPlanning(const SuturePlanning& sp, SutureTrialResult* r) {
  for (size_t i = 0; i < sp.throws.size(); ++i) {
    const ThrowPlanning& t = sp.throws[i];
    if (!t.regrasp.solved) break;
    r->psi_out.push_back(sp.choices[i].drive->psiOut());
    r->handoffs.push_back(t.regrasp.handoffs());
    r->throw_regrips.push_back(sp.choices[i].chosen().regripCount());
    r->regrips += r->throw_regrips.back();
    r->throw_time_s.push_back(sp.choices[i].time_s + t.regrasp.time_s + t.drive_time_s +
                              t.pull_time_s);
  }
  r->solved = r->handoffs.size() == sp.choices.size();
  r->choice_s = sp.choiceTime();
  r->regrasp_s = sp.regraspTime();
  r->drive_s = sp.driveTime();
  r->pull_s = sp.pullTime();
  r->time_s = r->choice_s + r->regrasp_s + r->drive_s + r->pull_s;
}

void recordExecution(const RunOutcome& run, const SutureRun& sr, SutureTrialResult* r) {
  r->executed = true;
  r->verified = run.verified();
  r->pulled_height_mm = std::numeric_limits<double>::infinity();
  for (const DriveMeasure& w : sr.measured()) {
    r->entry_error_mm = std::max(r->entry_error_mm, w.entry_error_mm);
    r->exit_error_mm = std::max(r->exit_error_mm, w.exit_error_mm);
    r->max_off_circle_mm = std::max(r->max_off_circle_mm, w.max_off_circle_mm);
    r->pull_off_circle_mm = std::max(r->pull_off_circle_mm, w.pull_max_off_circle_mm);
    r->pulled_height_mm = std::min(r->pulled_height_mm, w.pulled_height_mm);
    r->tissue_hold_motion_mm = std::max(r->tissue_hold_motion_mm, w.tissue_hold_motion_mm);
  }
  for (const ThrowReport& t : sr.throwReports(run)) r->throws_verified += t.verified;
  if (!r->verified) r->failure = run.firstFailure();
}

Record SutureTrials::result(size_t i, const Trial& t, const TrialOutcome& o) const {
  SutureTrialResult r;
  r.trial = static_cast<int>(i);
  if (s_.problems.empty())
    r.problem_seed = ProblemGenerator::trialSeed(s_.seed, kSutureCase, r.trial);
  else
    r.problem = t.problem.file;
  const std::vector<ThrowGoal>& g = t.problem.goalAs<SutureGoal>().throws;
  r.throws = static_cast<int>(g.size());
  r.bite_mm = 1e3 * (g.front().spec.exit - g.front().spec.entry).norm();
  if (g.size() > 1)
    r.spacing_mm =
        1e3 * (0.5 * (g[1].spec.entry + g[1].spec.exit) - 0.5 * (g[0].spec.entry + g[0].spec.exit))
                  .norm();
  if (o.refused) {
    // The throws were checked before the trials: what is refused here is a throw no pair of
    // arms can make.
    const InfeasibleThrow& e = dynamic_cast<const InfeasibleThrow&>(*o.refused);
    r.infeasible = true;
    r.infeasible_throw = e.number();
    r.failure = e.reason();
    r.finished = true;
  }
  if (!o.run) return SutureTrialResult::fields().every(r);
  const SutureRun& sr = dynamic_cast<const SutureRun&>(*o.task);
  recordPlanning(sr.planning(), &r);
  if (!r.solved) r.failure = "no regrasp plan within the time limit";
  if (o.run->verdict)
    recordExecution(*o.run, sr, &r);
  else if (r.solved && o.run->check && !o.run->check->ok)
    r.failure = o.run->firstFailure();
  r.finished = !(o.stopped && !r.solved);
  return SutureTrialResult::fields().every(r);
}

// The finished trials' numbers, gathered for the summary.
struct SutureSums {
  int n = 0, infeasible = 0, solved = 0, verified = 0, throws_feasible = 0, throws_done = 0;
  std::vector<double> psi_out, handoffs, regrips, per_throw, per_suture, choice, regrasp, drive,
      pull;
  std::vector<double> entry, exit, off, pull_off, height, tissue_hold;
  int with_regrips = 0;  // feasible sutures with a re-grip in some throw
  explicit SutureSums(const std::vector<SutureTrialResult>& results) {
    for (const SutureTrialResult& r : results) {
      if (!r.finished) continue;
      ++n;
      if (r.infeasible) {
        ++infeasible;
        continue;
      }
      throws_feasible += r.throws;
      throws_done += r.throws_verified;
      for (double x : r.psi_out) psi_out.push_back(x);
      for (int h : r.handoffs) handoffs.push_back(h);
      for (int g : r.throw_regrips) regrips.push_back(g);
      with_regrips += r.regrips > 0;
      for (double t : r.throw_time_s) per_throw.push_back(1e3 * t);
      if (!r.solved) continue;
      ++solved;
      for (const auto& [to, x] :
           {std::make_pair(&per_suture, r.time_s), std::make_pair(&choice, r.choice_s),
            std::make_pair(&regrasp, r.regrasp_s), std::make_pair(&drive, r.drive_s),
            std::make_pair(&pull, r.pull_s)})
        to->push_back(1e3 * x);
      if (!r.executed) continue;
      verified += r.verified;
      for (const auto& [to, x] :
           {std::make_pair(&entry, r.entry_error_mm), std::make_pair(&exit, r.exit_error_mm),
            std::make_pair(&off, r.max_off_circle_mm),
            std::make_pair(&pull_off, r.pull_off_circle_mm),
            std::make_pair(&height, r.pulled_height_mm)})
        to->push_back(x);
      if (r.regrips > 0) tissue_hold.push_back(r.tissue_hold_motion_mm);
    }
  }
};

void printMisses(std::ostream& out, const std::vector<SutureTrialResult>& results, bool executed) {
  bool header = false;
  for (const SutureTrialResult& r : results) {
    if (!r.finished || !r.infeasible) continue;
    if (!header)
      out << "infeasible wounds (no driver and puller for one throw, with re-grips or without):\n";
    header = true;
    out << "  trial " << r.trial << ", throw " << r.infeasible_throw << ": " << r.failure << "\n";
  }
  header = false;
  for (const SutureTrialResult& r : results) {
    if (!r.finished || r.infeasible || (r.solved && (!executed || r.verified))) continue;
    if (!header) out << "misses:\n";
    header = true;
    out << "  trial " << r.trial << " (" << r.throws_verified << " of " << r.throws
        << " throws verified): " << (!r.solved ? "planner miss: " : "not verified: ") << r.failure
        << "\n";
  }
}

}  // namespace

void printSutureSummary(std::ostream& out, const std::vector<SutureTrialResult>& results,
                        bool executed) {
  const SutureSums t(results);
  // The worst is the largest, except for a height above the pad (`least`).
  auto row = [&](const char* what, const std::vector<double>& v, int precision,
                 bool least = false) {
    const Spread st = spreadOf(v);
    out << "  " << std::left << std::setw(36) << what << std::right << std::fixed
        << std::setprecision(precision) << "median " << std::setw(8) << st.median << "   mean "
        << std::setw(8) << st.mean << (least ? "   min " : "   max ") << std::setw(8)
        << (least ? st.min : st.max) << "\n";
  };
  out << t.n << " sutures: " << (t.n - t.infeasible) << " feasible (" << t.infeasible
      << " infeasible wounds), " << t.solved << " planned";
  if (executed)
    out << ", " << t.verified << " completed (every throw executed and verified); throws "
        << "completed " << t.throws_done << " of " << t.throws_feasible;
  out << "\n";
  row("psi_out per throw, rad", t.psi_out, 2);
  row("handoffs per throw (its regrasp)", t.handoffs, 2);
  row("re-grips per throw (in the tissue)", t.regrips, 2);
  out << "  sutures with re-grips               " << t.with_regrips << "\n";
  row("planning time per throw, ms", t.per_throw, 2);
  row("planning time per suture, ms", t.per_suture, 2);
  row("  choosing drivers and pullers, ms", t.choice, 2);
  row("  the regrasps, ms", t.regrasp, 2);
  row("  the drives, ms", t.drive, 2);
  row("  the tip handoffs and pulls, ms", t.pull, 2);
  if (executed) {
    out << "executed, worst throw of each suture (mm):\n";
    row("tip from the entry", t.entry, 3);
    row("tip from the exit", t.exit, 3);
    row("needle off its circle, drive", t.off, 3);
    row("needle off its circle, pull", t.pull_off, 3);
    row("lowest needle point after a pull", t.height, 2, true);
    if (!t.tissue_hold.empty()) row("needle moved, the tissue holding", t.tissue_hold, 3);
  }
  printMisses(out, results, executed);
}

namespace {

class SutureBench : public ResultsBench<SutureTrialResult> {
 public:
  explicit SutureBench(const BenchOptions& o) : ResultsBench(o, "needle-regrasp-suture-bench/1") {}
  void check(const BenchOptions& o) const override {
    refuseFlags(o, "--suture",
                {"--ompl-log", "--plot", "--config both", "--handoffs", "--noise-sweep"});
    if (o.s.throws < 1 || o.s.throws > kMaxThrows)
      throw InputError("--throws", "", "must be in [1, " + std::to_string(kMaxThrows) + "]");
  }
  void print(std::ostream& out) const override {
    out << "machine: " << o_.machine << "\n";
    if (o_.s.problems.empty())
      out << "sutures of " << o_.s.throws << " throws in " << o_.scene << ", seed " << o_.s.seed;
    else
      out << o_.s.problems.size() << " suture problems from " << o_.given_dir;
    printSettings(out, o_);
    printSutureSummary(out, results_, o_.s.execute);
  }
};

}  // namespace

const FieldTable<SutureTrialResult>& SutureTrialResult::fields() {
  using S = SutureTrialResult;
  auto feasible = [](const S& r) { return !r.infeasible; };
  auto executed = [](const S& r) { return r.executed; };
  static const FieldTable<S> t =
      FieldTable<S>()
          .add("trial", &S::trial)
          .add("problem_seed", &S::problem_seed)
          .when([](const S& r) { return r.problem.empty(); })
          .add("problem", &S::problem)
          .when([](const S& r) { return !r.problem.empty(); })
          .add({{"throws", &S::throws}, {"bite_mm", &S::bite_mm}, {"spacing_mm", &S::spacing_mm}})
          .add("finished", &S::finished)
          .when(never)
          .add("infeasible", &S::infeasible)
          .add("infeasible_throw", &S::infeasible_throw)
          .when([](const S& r) { return r.infeasible; })
          .when(feasible, {{"solved", &S::solved}, {"psi_out", &S::psi_out}})
          .when(feasible, {{"handoffs", &S::handoffs}, {"throw_time_s", &S::throw_time_s}})
          .when(feasible, {{"throw_regrips", &S::throw_regrips}, {"regrips", &S::regrips}})
          .when(feasible, {{"choice_s", &S::choice_s}, {"regrasp_s", &S::regrasp_s}})
          .when(feasible, {{"drive_s", &S::drive_s}, {"pull_s", &S::pull_s}})
          .add("time_s", &S::time_s)
          .when(feasible)
          .add("executed", &S::executed)
          .when(never)
          .when(executed, {{"verified", &S::verified}, {"throws_verified", &S::throws_verified}})
          .add("entry_error_mm", &S::entry_error_mm)
          .when(executed)
          .add("exit_error_mm", &S::exit_error_mm)
          .when(executed)
          .add("max_off_circle_mm", &S::max_off_circle_mm)
          .when(executed)
          .add("pull_max_off_circle_mm", &S::pull_off_circle_mm)
          .when(executed)
          .add("pulled_height_mm", &S::pulled_height_mm)
          .when(executed)
          .add("tissue_hold_motion_mm", &S::tissue_hold_motion_mm)
          .when(executed)
          .add("failure", &S::failure)
          .when([](const S& r) { return !r.failure.empty(); });
  return t;
}

std::unique_ptr<TrialSet> sutureTrials(const World& world, const BenchSettings& s) {
  return std::make_unique<SutureTrials>(world, s);
}

std::unique_ptr<Bench> sutureBench(const BenchOptions& o) {
  return std::make_unique<SutureBench>(o);
}

}  // namespace nr
