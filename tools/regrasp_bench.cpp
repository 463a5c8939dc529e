// regrasp-bench: the paper's Table IV on seeded random problems, for the paper's settings and
// the project's default side by side, with an OMPL benchmark log, a results JSON and a figure;
// and the stitch and running-suture benchmarks. Which task's benchmark runs is the flags'
// choice; the task says what applies, runs its trials through the pipeline and writes its files.
// --tracking N benchmarks the needle tracker alone on random held states.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "benchmark/bench_options.h"
#include "benchmark/tracking_bench.h"
#include "benchmark/trial_runner.h"
#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/atomic_file.h"
#include "io/paths.h"
#include "noise_options.h"
#include "path_check.h"
#include "pipeline/pipeline.h"
#include "pipeline/run_signals.h"
#include "tasks/suture/suture_goal.h"
#include "tasks/tasks.h"

using namespace nr;

namespace {
namespace fs = std::filesystem;

void drawProgress(int done, int total) {
  const int w = 40, filled = w * done / total;
  std::cerr << "\r[" << std::string(static_cast<size_t>(filled), '#')
            << std::string(static_cast<size_t>(w - filled), ' ') << "] " << done << "/" << total
            << " trials" << std::flush;
}

// The benchmark's options as the flags give them, and which task's benchmark runs.
struct Options : BenchOptions {
  std::string write_dir;
  bool stitch = false, suture = false;
  NoiseFlags noise;
  std::string noise_sweep;
  bool noise_sweep_given = false;
  int tracking = 0;              // --tracking N: the needle tracker's benchmark instead of a task's
  std::vector<double> bites_mm;  // --bites MIN,MAX
  bool thread = false;
  double thread_length = ThreadSettings{}.length_m;
};

void addOptions(CLI::App& app, Options& o) {
  BenchSettings& s = o.s;
  app.add_option("--handoffs", o.handoffs, "which cases, comma-separated")->capture_default_str();
  app.add_option("--trials", s.trials, "(start, goal) pairs per case")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--seed", s.seed, "seed of the problem generator")->capture_default_str();
  app.add_option("--time-limit", s.time_limit_s, "seconds per solve, in (0, 86400]")
      ->capture_default_str();
  app.add_option("--threads", s.threads, "worker threads, each with its own MuJoCo data")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--config", o.config, "paper | default | both (side by side on the same problems)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "default", "both"}));
  app.add_flag("--execute", s.execute, "also execute and verify every plan in simulation");
  addNoiseOptions(app, o.noise, "with --execute: ");
  app.add_flag("--thread,!--no-thread", o.thread,
               "with --execute: stitches and sutures with the suture thread, verified (off by "
               "default)");
  app.add_option("--thread-length", o.thread_length, "the thread's length in m, with --thread")
      ->capture_default_str();
  app.add_option("--noise-sweep", o.noise_sweep,
                 "with --execute: LEVELS like 0,0.5,1,2,3 (x mm, 5x deg), closed and open loop");
  app.add_option("--out", o.out, "results JSON")->check(namesAPath());
  app.add_option("--ompl-log", o.ompl_log,
                 "OMPL benchmark log (ompl_benchmark_statistics reads it)")
      ->check(namesAPath());
  app.add_option("--plot", o.plot, "SVG figure of the planning-time distributions")
      ->check(namesAPath());
  app.add_option("--write-problems", o.write_dir,
                 "save every generated problem file in this folder")
      ->check(namesAPath());
  app.add_option("--problems", o.given_dir,
                 "run on the problem files in this folder instead of drawing problems (the case "
                 "of each is its Table I count; --trials and --seed do not apply)")
      ->check(namesAPath());
  app.add_option("--planner-threads", o.planner_threads,
                 "threads on one solve, each drawing its own samples into one pair of RRT-Connect "
                 "trees; the first to connect them wins")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_flag(
      "--stitch", o.stitch,
      "random stitches on the tissue pad (scenes/suture_pad.xml) from random starts: "
      "choose the holder, regrasp, drive (bites 8-16 mm unless --bites, within 20 mm of the "
      "pad centre)");
  app.add_flag("--suture", o.suture,
               "random running sutures on the tissue pad from random starts: per throw choose "
               "driver and puller, regrasp, drive, tip handoff, pull (wound midpoint within 15 mm "
               "of the pad centre, throws 4-8 mm apart, bites 8-12 mm)");
  app.add_option("--tracking", o.tracking,
                 "N random held states seen by the stereo endoscope: the needle tracker's "
                 "errors and time (takes --seed, --grasp-noise, --camera-size, --camera-noise, "
                 "--out, --plot)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--bites", o.bites_mm,
                 "MIN,MAX: the drawn bites in mm, with --stitch (default 8,16; within 6-20)")
      ->delimiter(',')
      ->expected(2);
  app.add_option("--throws", o.s.throws, "throws per suture, with --suture")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxThrows));
}

// --bites MIN,MAX (mm): the stitch benchmark's drawn bites, within what a stitch may have.
void setBites(Options& o) {
  if (!o.stitch) throw InputError("--bites", "", "applies only with --stitch");
  const double lo = o.bites_mm[0], hi = o.bites_mm[1];
  if (!(lo >= 6 && lo <= hi && hi <= 20))
    throw InputError("--bites", "", "must be MIN,MAX in mm with 6 <= MIN <= MAX <= 20");
  o.s.bite_min_m = lo / 1000;
  o.s.bite_max_m = hi / 1000;
}

// The noise flags: the grasp-error model of every trial, or the levels of a sweep.
void checkNoise(Options& o) {
  BenchSettings& s = o.s;
  if (o.noise_sweep_given) {
    o.noise_levels = parseNoiseLevels(o.noise_sweep);
    for (const auto& [flag, given] :
         {std::make_pair("--grasp-noise", o.noise.grasp_noise.has_value()),
          std::make_pair("--grasp-perturbation", o.noise.perturbation_rad.has_value()),
          std::make_pair("--open-loop", o.noise.open_loop),
          std::make_pair("--ompl-log", !o.ompl_log.empty()),
          std::make_pair("--config both", o.config == "both")})
      if (given) throw InputError(flag, "", "does not apply with --noise-sweep");
    // The sweep sets the grasp noise; the observation noise and the seed are the flags'.
    NoiseFlags sweep = o.noise;
    sweep.grasp_noise = "0,0";
    s.noise = noiseSettings(sweep);
    if (!s.execute) throw InputError("--noise-sweep", "", "needs --execute");
    return;
  }
  s.noise = noiseSettings(o.noise);
  if (s.noise.on && !s.execute)
    throw InputError(o.noise.grasp_noise ? "--grasp-noise" : "--grasp-perturbation", "",
                     "needs --execute (the noise is in execution)");
}

// The flags a task's benchmark may refuse, as given.
std::vector<std::string> givenFlags(const CLI::App& app, const Options& o) {
  std::vector<std::string> given;
  for (const auto& [flag, yes] : {std::make_pair("--problems", !o.given_dir.empty()),
                                  std::make_pair("--ompl-log", !o.ompl_log.empty()),
                                  std::make_pair("--plot", !o.plot.empty()),
                                  std::make_pair("--config both", o.config == "both"),
                                  std::make_pair("--handoffs", app.count("--handoffs") > 0),
                                  std::make_pair("--noise-sweep", o.noise_sweep_given)})
    if (yes) given.push_back(flag);
  return given;
}

// Output files (flag, path; "" when not asked for) that cannot be written, or two flags naming
// one file (the second would overwrite the first): InputError naming the file and flag.
void checkOutputFiles(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, fs::path>> seen;
  for (const auto& [flag, f] : outputs) {
    if (f.empty()) continue;
    const std::string why = unwritableFileProblem(f);
    if (!why.empty()) throw InputError(f, flag, why);
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(f), ec);
    for (const auto& [other, q] : seen)
      if (p == q) throw InputError(f, flag, "is the file " + other + " names too");
    seen.emplace_back(flag, p);
  }
}

// --thread and its length: only with --execute (the thread is in execution).
void checkThread(const CLI::App& app, Options& o) {
  if (app.count("--thread-length") > 0) {
    if (!o.thread) throw InputError("--thread-length", "", "only applies with --thread");
    if (!(o.thread_length >= 0.02 && o.thread_length <= 1))
      throw InputError("--thread-length", "", "must be a length in [0.02, 1] m");
  }
  if (!o.thread) return;
  if (!o.s.execute)
    throw InputError("--thread", "", "needs --execute (the thread is in execution)");
  ThreadSettings t;
  t.length_m = o.thread_length;
  o.s.thread = t;
}

// Everything that can be refused is refused here, before the first trial: outputs that cannot
// be written among it.
void checkOptions(const CLI::App& app, Options& o, const Task& task) {
  if (app.count("--throws") > 0 && !o.given_dir.empty())
    throw InputError("--throws", "", "does not apply with --problems (the files give the throws)");
  o.given = givenFlags(app, o);
  checkNoise(o);
  checkThread(app, o);
  task.bench(o)->check(o);
  BenchSettings& s = o.s;
  if (!validTimeLimit(s.time_limit_s)) throw InputError("--time-limit", "", kTimeLimitRule);
  s.cases = parseHandoffCases(o.handoffs);
  s.write_problems_dir = o.write_dir;
  s.configs = benchConfigs(o.config, o.planner_threads);
  if (!o.given_dir.empty()) {
    if (!o.write_dir.empty())
      throw InputError("--write-problems", "", "cannot be used with --problems");
    s.problems = loadProblemFolder(o.given_dir, task);
  }
  checkOutputFiles({{"--out", o.out}, {"--ompl-log", o.ompl_log}, {"--plot", o.plot}});
  if (!o.write_dir.empty()) {
    const std::string why = unwritableFolderProblem(o.write_dir);
    if (!why.empty()) throw InputError(o.write_dir, "--write-problems", why);
  }
}

// The task's benchmark, from its settings to its printed summary and files.
int runBench(Options& o, const Task& task) {
  const std::string scene = o.s.problems.empty() ? task.defaultScene() : o.s.problems.front().scene;
  World world(SceneModel::load(scene), GraspSet::paper());
  o.scene = scene;
  o.machine = machineDescription();
  const std::unique_ptr<Bench> bench = task.bench(o);
  bench->begin(world);
  const bool tty = isatty(2);
  const TrialRunner runner = [&](const BenchSettings& s, int part, int parts) {
    const std::vector<size_t> which = allTrials(world, task, s);
    const int before = part * static_cast<int>(which.size());
    return runTrials(world, task, s, which, stopRequested(), [&](int done, int total) {
      if (tty) drawProgress(before + done, total * parts);
    });
  };
  bench->run(runner, stopRequested());
  if (tty) std::cerr << "\n";
  bench->print(std::cout);
  // A stopped benchmark prints what it finished but writes none of its files: each of them
  // holds the previous complete run or this one, never a part.
  if (stopRequested()) {
    std::cerr << "interrupted: the finished trials are printed; no output file was written (the "
                 "previous ones are kept)\n";
    throw Interrupted();
  }
  bench->write();
  return 0;
}

// regrasp-bench --tracking N: every other flag but those it takes is refused, and the grasp noise
// defaults to 0.5,2.5.
int runTrackingBench(const CLI::App& app, Options& o) {
  for (const char* flag :
       {"--stitch", "--suture", "--execute", "--trials", "--handoffs", "--problems", "--ompl-log",
        "--noise-sweep", "--config", "--threads", "--write-problems", "--observer",
        "--observe-noise", "--grasp-perturbation", "--open-loop", "--noise-seed", "--throws"})
    if (app.count(flag) > 0) throw InputError(flag, "", "does not apply with --tracking");
  NoiseFlags flags = o.noise;
  if (!flags.grasp_noise) flags.grasp_noise = "0.5,2.5";
  const NoiseSettings noise = noiseSettings(flags);
  checkOutputFiles({{"--out", o.out}, {"--plot", o.plot}});
  TrackingSettings t;
  t.states = o.tracking;
  t.seed = o.s.seed;
  t.grasp_mm = noise.grasp_mm;
  t.grasp_deg = noise.grasp_deg;
  t.camera = cameraSettingsOf(noise);
  World world(SceneModel::load(defaultScenePath()), GraspSet::paper());
  const bool tty = isatty(2);
  const std::vector<TrackedState> states = runTracking(world, t, [&](int done) {
    if (tty) drawProgress(done, t.states);
    if (stopRequested()) throw Interrupted();
  });
  if (tty) std::cerr << "\n";
  printTracking(std::cout, states);
  if (!o.out.empty()) writeFileAtomically(o.out, trackingResultsJson(states));
  if (!o.plot.empty()) writeFileAtomically(o.plot, trackingSvg(states));
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"Benchmark the regrasp planner on random problems (the paper's Table IV)."};
  app.footer("Shipped scenes and problems: " + dataDir());
  Options o;
  addOptions(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  o.noise_sweep_given = app.count("--noise-sweep") > 0;
  if (app.count("--tracking") > 0) return runTrackingBench(app, o);
  if (o.stitch && o.suture) throw InputError("--stitch", "", "does not apply with --suture");
  if (app.count("--throws") > 0 && !o.suture)
    throw InputError("--throws", "", "applies only with --suture");
  if (app.count("--bites") > 0) setBites(o);
  const Task& task = taskNamed(o.stitch ? "stitch" : o.suture ? "suture" : "regrasp");
  checkOptions(app, o, task);
  return runBench(o, task);
}

}  // namespace

int main(int argc, char** argv) { return toolMain(argc, argv, run); }
