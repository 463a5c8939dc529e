#include "benchmark/suture_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <stdexcept>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/problem_file.h"
#include "pipeline/pipeline.h"
#include "suture/suture_planner.h"

namespace nr {

namespace {

Problem trialProblem(const World& world, const BenchSettings& s, const SutureDrawParams& draw,
                     int trial, SutureTrialResult* r) {
  Problem p;
  if (!s.problems.empty()) {
    p = s.problems[static_cast<size_t>(trial)];
    r->problem = p.file;
  } else {
    r->problem_seed = BenchRunner::problemSeed(s.seed, kSutureCase, trial);
    p = ProblemGenerator(world, r->problem_seed).generateSuture(draw);
    p.file = "suture trial " + std::to_string(trial);
  }
  p.time_limit_s = s.time_limit_s;
  const std::vector<ThrowGoal>& t = p.suture->throws;
  r->throws = static_cast<int>(t.size());
  r->bite_mm = 1e3 * (t.front().spec.exit - t.front().spec.entry).norm();
  if (t.size() > 1)
    r->spacing_mm =
        1e3 * (0.5 * (t[1].spec.entry + t[1].spec.exit) - 0.5 * (t[0].spec.entry + t[0].spec.exit))
                  .norm();
  if (!s.write_problems_dir.empty() && s.problems.empty()) {
    char name[64];
    std::snprintf(name, sizeof(name), "/suture_trial%03d.json", trial);
    saveProblem(s.write_problems_dir + name, p);
  }
  return p;
}

// What the run planned, per throw and by part.
void recordPlanning(const SuturePlanning& sp, SutureTrialResult* r) {
  for (size_t i = 0; i < sp.throws.size(); ++i) {
    const ThrowPlanning& t = sp.throws[i];
    if (!t.regrasp.solved) break;
    r->psi_out.push_back(sp.choices[i].drive->psiOut());
    r->handoffs.push_back(t.regrasp.handoffs());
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

void recordExecution(const PipelineRun& run, SutureTrialResult* r) {
  r->executed = true;
  r->verified = run.verified();
  r->pulled_height_mm = std::numeric_limits<double>::infinity();
  for (const Verdict::Throw& w : run.verdict->throws) {
    r->throws_verified += w.verified;
    r->entry_error_mm = std::max(r->entry_error_mm, w.entry_error_mm);
    r->exit_error_mm = std::max(r->exit_error_mm, w.exit_error_mm);
    r->max_off_circle_mm = std::max(r->max_off_circle_mm, w.max_off_circle_mm);
    r->pull_off_circle_mm = std::max(r->pull_off_circle_mm, w.pull_max_off_circle_mm);
    r->pulled_height_mm = std::min(r->pulled_height_mm, w.pulled_height_mm);
  }
  // A plan the re-check refused completes no throw, whatever its execution shows.
  if (!run.check->ok) r->throws_verified = 0;
  if (!r->verified) r->failure = run.firstFailure();
}

SutureTrialResult runOne(Pipeline& pipeline, const World& world, const BenchSettings& s,
                         const SutureDrawParams& draw, int trial, const std::atomic<bool>& stop) {
  SutureTrialResult r;
  r.trial = trial;
  const Problem problem = trialProblem(world, s, draw, trial, &r);
  PipelineRun run;
  try {
    run = pipeline.run(problem, world.scene->path(), {}, &stop);
  } catch (const Interrupted&) {
    return r;  // not a result: `finished` stays false
  } catch (const InfeasibleThrow& e) {
    // The throws were checked before the trials: what is refused here is a throw no pair of
    // arms can make.
    r.infeasible = true;
    r.infeasible_throw = e.number();
    r.failure = e.reason();
    r.finished = true;
    return r;
  }
  recordPlanning(*run.suture, &r);
  if (!r.solved) r.failure = "no regrasp plan within the time limit";
  if (run.verdict)
    recordExecution(run, &r);
  else if (r.solved && run.check && !run.check->ok)
    r.failure = run.firstFailure();
  r.finished = !(stop && !r.solved);
  return r;
}

}  // namespace

size_t sutureTrialCount(const BenchSettings& s) {
  return s.problems.empty() ? static_cast<size_t>(s.trials) : s.problems.size();
}

std::vector<SutureTrialResult> runSutureTrials(const World& world, const BenchSettings& s,
                                               const SutureDrawParams& draw,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress) {
  std::vector<size_t> every(sutureTrialCount(s));
  for (size_t i = 0; i < every.size(); ++i) every[i] = i;
  return runSutureTrials(world, s, draw, every, stop, progress);
}

std::vector<SutureTrialResult> runSutureTrials(const World& world, const BenchSettings& s,
                                               const SutureDrawParams& draw,
                                               const std::vector<size_t>& which,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress) {
  if (s.configs.empty()) throw std::invalid_argument("no planner configuration to run");
  if (!world.scene->tissuePad())
    throw InputError(world.scene->path(), "--suture", "the scene has no tissue_pad to suture");
  // Given problems are refused before the first trial when they are not sutures the pad can
  // take; a throw no pair can make is a result (an infeasible wound), not bad input.
  for (const Problem& p : s.problems) {
    if (!p.suture) throw InputError(p.file, "goal", "is not a suture goal; --suture runs sutures");
    validateSuture(world, *p.suture, p.file);
  }
  for (size_t i : which)
    if (i >= sutureTrialCount(s)) throw std::out_of_range("no suture trial " + std::to_string(i));
  if (!s.write_problems_dir.empty()) std::filesystem::create_directories(s.write_problems_dir);
  std::vector<SutureTrialResult> results(which.size());
  runJobs(results.size(), s.threads, stop, progress, [&] {
    auto pipeline = std::make_unique<Pipeline>(world, s.configs.front(), s.execute);
    return [&, pipeline = std::move(pipeline)](size_t k) {
      results[k] = runOne(*pipeline, world, s, draw, static_cast<int>(which[k]), stop);
    };
  });
  return results;
}

namespace {

struct Stats {
  double median, mean, min, max;
};
Stats statsOf(const std::vector<double>& v) {
  if (v.empty()) return {NAN, NAN, NAN, NAN};
  double mean = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  return {quantile(v, 0.5), mean, *std::min_element(v.begin(), v.end()),
          *std::max_element(v.begin(), v.end())};
}

// The finished trials' numbers, gathered for the summary.
struct SutureSums {
  int n = 0, infeasible = 0, solved = 0, verified = 0, throws_feasible = 0, throws_done = 0;
  std::vector<double> psi_out, handoffs, per_throw, per_suture, choice, regrasp, drive, pull;
  std::vector<double> entry, exit, off, pull_off, height;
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
    }
  }
};

void printMisses(std::ostream& out, const std::vector<SutureTrialResult>& results, bool executed) {
  bool header = false;
  for (const SutureTrialResult& r : results) {
    if (!r.finished || !r.infeasible) continue;
    if (!header) out << "infeasible wounds (no driver and puller for one throw):\n";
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
    const Stats st = statsOf(v);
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
  }
  printMisses(out, results, executed);
}

}  // namespace nr
