#include "benchmark/stitch_bench.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <stdexcept>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/problem_file.h"
#include "pipeline/pipeline.h"

namespace nr {

namespace {

StitchTrialResult runOne(Pipeline& pipeline, const World& world, const BenchSettings& s,
                         const StitchDrawParams& draw, int trial, const std::atomic<bool>& stop) {
  StitchTrialResult r;
  r.trial = trial;
  // Case 0 of the regrasp benchmark's seed mix: stitch problems never repeat a regrasp one.
  r.problem_seed = BenchRunner::problemSeed(s.seed, 0, trial);
  ProblemGenerator gen(world, r.problem_seed);
  Problem problem = gen.generateStitch(draw);
  problem.file = "stitch trial " + std::to_string(trial);
  problem.time_limit_s = s.time_limit_s;
  r.bite_mm = 1e3 * (problem.stitch->spec.exit - problem.stitch->spec.entry).norm();
  if (!s.write_problems_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof(name), "/stitch_trial%03d.json", trial);
    saveProblem(s.write_problems_dir + name, problem);
  }
  PipelineRun run;
  try {
    run = pipeline.run(problem, world.scene->path(), {}, &stop);
  } catch (const Interrupted&) {
    return r;  // not a result: `finished` stays false
  } catch (const InputError& e) {
    // The generator's start is valid by construction: what is refused is the stitch itself.
    r.infeasible = true;
    r.failure = e.what();
    r.finished = true;
    return r;
  }
  const StitchChoice& c = *run.stitch;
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
    r.entry_error_mm = run.verdict->entry_error_mm;
    r.exit_error_mm = run.verdict->exit_error_mm;
    r.max_off_circle_mm = run.verdict->max_off_circle_mm;
    if (!r.verified) r.failure = run.firstFailure();
  } else if (r.solved && run.check && !run.check->ok) {
    r.failure = run.firstFailure();
  }
  r.finished = !(stop && !r.solved);
  return r;
}

struct Spread {
  double median, min, max;
};
Spread spread(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN, NAN};
  return {quantile(v, 0.5), *std::min_element(v.begin(), v.end()),
          *std::max_element(v.begin(), v.end())};
}

}  // namespace

size_t stitchTrialCount(const BenchSettings& s) { return static_cast<size_t>(s.trials); }

std::vector<StitchTrialResult> runStitchTrials(const World& world, const BenchSettings& s,
                                               const StitchDrawParams& draw,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress) {
  std::vector<size_t> every(stitchTrialCount(s));
  for (size_t i = 0; i < every.size(); ++i) every[i] = i;
  return runStitchTrials(world, s, draw, every, stop, progress);
}

std::vector<StitchTrialResult> runStitchTrials(const World& world, const BenchSettings& s,
                                               const StitchDrawParams& draw,
                                               const std::vector<size_t>& which,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress) {
  if (s.configs.empty()) throw std::invalid_argument("no planner configuration to run");
  if (!world.scene->tissuePad())
    throw InputError(world.scene->path(), "--stitch", "the scene has no tissue_pad to stitch");
  for (size_t i : which)
    if (i >= stitchTrialCount(s)) throw std::out_of_range("no stitch trial " + std::to_string(i));
  if (!s.write_problems_dir.empty()) std::filesystem::create_directories(s.write_problems_dir);
  std::vector<StitchTrialResult> results(which.size());
  runJobs(results.size(), s.threads, stop, progress, [&] {
    auto pipeline = std::make_unique<Pipeline>(world, s.configs.front(), s.execute);
    pipeline->setNoise(s.noise);
    return [&, pipeline = std::move(pipeline)](size_t k) {
      results[k] = runOne(*pipeline, world, s, draw, static_cast<int>(which[k]), stop);
    };
  });
  return results;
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
    const Spread sp = spread(v);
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
