// The sweep's C++ half: regrasp-bench's trials by index (the regrasp cases, --stitch or
// --suture), their results as plain dicts (what a Dask task sends back), and the run finished
// as regrasp-bench finishes it (the same table or summary, results JSON, OMPL log and figure).
#include <pybind11/stl.h>

#include <optional>
#include <sstream>

#include "benchmark/regrasp_bench_run.h"
#include "benchmark/stitch_bench.h"
#include "benchmark/suture_bench.h"
#include "core/input_error.h"
#include "io/atomic_file.h"
#include "io/paths.h"
#include "python/py_values.h"

namespace nr::py {

namespace {

// Every field of a trial's result, by its name in the dict (a Dask task's result is plain
// Python data).
template <class F>
void eachField(TrialResult& r, const F& f) {
  f("config", r.config);
  f("handoffs_needed", r.handoffs_needed);
  f("trial", r.trial);
  f("problem_seed", r.problem_seed);
  f("planner_seed", r.planner_seed);
  f("problem_file", r.problem_file);
  f("finished", r.finished);
  f("solved", r.solved);
  f("time_s", r.time_s);
  f("tree_nodes", r.tree_nodes);
  f("state_checks", r.state_checks);
  f("motion_checks", r.motion_checks);
  f("scene_queries", r.scene_queries);
  f("distance_queries", r.distance_queries);
  f("plan_handoffs", r.plan_handoffs);
  f("routes_planned", r.routes_planned);
  f("direct_states", r.direct_states);
  f("direct_motions", r.direct_motions);
  f("executed", r.executed);
  f("executed_ok", r.executed_ok);
  f("failure", r.failure);
}

template <class F>
void eachField(StitchTrialResult& r, const F& f) {
  f("trial", r.trial);
  f("problem_seed", r.problem_seed);
  f("bite_mm", r.bite_mm);
  f("finished", r.finished);
  f("infeasible", r.infeasible);
  f("holders_feasible", r.holders_feasible);
  f("arm", r.arm);
  f("grasp", r.grasp);
  f("drive_margin", r.drive_margin);
  f("handoffs", r.handoffs);
  f("handoffs_needed", r.handoffs_needed);
  f("solved", r.solved);
  f("choice_s", r.choice_s);
  f("regrasp_s", r.regrasp_s);
  f("drive_s", r.drive_s);
  f("time_s", r.time_s);
  f("executed", r.executed);
  f("verified", r.verified);
  f("entry_error_mm", r.entry_error_mm);
  f("exit_error_mm", r.exit_error_mm);
  f("max_off_circle_mm", r.max_off_circle_mm);
  f("failure", r.failure);
}

template <class F>
void eachField(SutureTrialResult& r, const F& f) {
  f("trial", r.trial);
  f("problem_seed", r.problem_seed);
  f("problem", r.problem);
  f("throws", r.throws);
  f("bite_mm", r.bite_mm);
  f("spacing_mm", r.spacing_mm);
  f("finished", r.finished);
  f("infeasible", r.infeasible);
  f("infeasible_throw", r.infeasible_throw);
  f("solved", r.solved);
  f("psi_out", r.psi_out);
  f("throw_time_s", r.throw_time_s);
  f("handoffs", r.handoffs);
  f("choice_s", r.choice_s);
  f("regrasp_s", r.regrasp_s);
  f("drive_s", r.drive_s);
  f("pull_s", r.pull_s);
  f("time_s", r.time_s);
  f("executed", r.executed);
  f("verified", r.verified);
  f("throws_verified", r.throws_verified);
  f("entry_error_mm", r.entry_error_mm);
  f("exit_error_mm", r.exit_error_mm);
  f("max_off_circle_mm", r.max_off_circle_mm);
  f("pull_off_circle_mm", r.pull_off_circle_mm);
  f("pulled_height_mm", r.pulled_height_mm);
  f("failure", r.failure);
}

template <class Result>
pyb::list toList(std::vector<Result> results) {
  pyb::list out;
  for (Result& r : results) {
    pyb::dict d;
    eachField(r, [&](const char* name, auto& v) { d[name] = v; });
    out.append(d);
  }
  return out;
}

template <class Result>
std::vector<Result> fromList(const pyb::list& list) {
  std::vector<Result> out;
  for (const pyb::handle& h : list) {
    const pyb::dict d = h.cast<pyb::dict>();
    Result r;
    eachField(r, [&](const char* name, auto& v) {
      v = d[name].cast<std::remove_reference_t<decltype(v)>>();
    });
    out.push_back(std::move(r));
  }
  return out;
}

// One benchmark's settings, as regrasp-bench's flags give them (the regrasp cases, --stitch or
// --suture); its trials by index, and its finish.
class Sweep {
 public:
  enum class Mode { kRegrasp, kStitch, kSuture };
  Sweep(RegraspBenchOptions o, Mode mode) : o_(std::move(o)), mode_(mode) {
    if (!validTimeLimit(o_.s.time_limit_s)) throw InputError("--time-limit", "", kTimeLimitRule);
    if (o_.throws < 1 || o_.throws > kMaxThrows)
      throw InputError("--throws", "", "must be in [1, 8]");
    o_.s.cases = parseHandoffCases(o_.handoffs);
    o_.s.configs = benchConfigs(o_.config, o_.planner_threads);
    for (const auto& [flag, f] :
         {std::make_pair("--out", o_.out), std::make_pair("--ompl-log", o_.ompl_log),
          std::make_pair("--plot", o_.plot)}) {
      const std::string why = f.empty() ? "" : unwritableFileProblem(f);
      if (!why.empty()) throw InputError(f, flag, why);
    }
    scene_ = Scene::load(mode == Mode::kRegrasp ? defaultScenePath() : sutureScenePath());
  }
  size_t jobCount() const {
    if (mode_ == Mode::kStitch) return stitchTrialCount(o_.s);
    if (mode_ == Mode::kSuture) return sutureTrialCount(o_.s);
    return BenchRunner(*scene_->world, o_.s).jobCount();
  }
  pyb::list run(const std::vector<size_t>& which) const;
  // Before the trials, on the client: the start time, this machine, and (regrasp cases) the
  // cost model, measured here as regrasp-bench measures them before its trials.
  void begin() {
    pyb::gil_scoped_release release;
    run_ = mode_ == Mode::kRegrasp ? beginRegraspRun(*scene_->world) : RegraspRun{};
    run_->machine = machineDescription();
  }
  // Prints nothing itself: returns the printed summary, and writes the files asked for.
  std::string finish(const pyb::list& results, double total_s);

 private:
  RegraspBenchOptions o_;
  Mode mode_;
  std::shared_ptr<Scene> scene_;
  std::optional<RegraspRun> run_;
};

pyb::list Sweep::run(const std::vector<size_t>& which) const {
  const World& world = *scene_->world;
  std::atomic<bool> stop{false};
  if (mode_ == Mode::kStitch) {
    std::vector<StitchTrialResult> r;
    {
      pyb::gil_scoped_release release;
      r = runStitchTrials(world, o_.s, StitchDrawParams{}, which, stop);
    }
    return toList(std::move(r));
  }
  if (mode_ == Mode::kSuture) {
    SutureDrawParams draw;
    draw.throws = o_.throws;
    std::vector<SutureTrialResult> r;
    {
      pyb::gil_scoped_release release;
      r = runSutureTrials(world, o_.s, draw, which, stop);
    }
    return toList(std::move(r));
  }
  std::vector<TrialResult> r;
  {
    pyb::gil_scoped_release release;
    r = BenchRunner(world, o_.s).run(which, stop);
  }
  return toList(std::move(r));
}

std::string Sweep::finish(const pyb::list& results, double total_s) {
  if (!run_) begin();
  std::ostringstream out;
  const std::string machine = run_->machine;
  if (mode_ == Mode::kStitch) {
    const auto all = fromList<StitchTrialResult>(results);
    printStitchRun(out, o_, scene_->model->path(), machine, all);
    writeStitchRun(o_, machine, all);
    return out.str();
  }
  if (mode_ == Mode::kSuture) {
    const auto all = fromList<SutureTrialResult>(results);
    printSutureRun(out, o_, scene_->model->path(), machine, all);
    writeSutureRun(o_, machine, all);
    return out.str();
  }
  std::vector<TrialResult> all = fromList<TrialResult>(results);
  pyb::gil_scoped_release release;
  finishRegraspRun(*run_, std::move(all), total_s);
  printRegraspRun(out, o_, *run_);
  writeRegraspRun(o_, *run_);
  return out.str();
}

}  // namespace

void bindSweep(pyb::module_& m) {
  using pyb::arg;
  pyb::class_<Sweep>(m, "_Sweep")
      .def(pyb::init([](const std::string& mode, std::string handoffs, int trials, unsigned seed,
                        double time_limit, std::string config, bool execute, int planner_threads,
                        int throws, int threads, std::string out, std::string ompl_log,
                        std::string plot) {
             RegraspBenchOptions o;
             o.handoffs = std::move(handoffs);
             o.config = std::move(config);
             o.out = std::move(out);
             o.ompl_log = std::move(ompl_log);
             o.plot = std::move(plot);
             o.planner_threads = planner_threads;
             o.throws = throws;
             o.s.trials = trials;
             o.s.seed = seed;
             o.s.time_limit_s = time_limit;
             o.s.execute = execute;
             o.s.threads = threads;
             const Sweep::Mode m = mode == "stitch"   ? Sweep::Mode::kStitch
                                   : mode == "suture" ? Sweep::Mode::kSuture
                                                      : Sweep::Mode::kRegrasp;
             return Sweep(std::move(o), m);
           }),
           pyb::kw_only(), arg("mode"), arg("handoffs"), arg("trials"), arg("seed"),
           arg("time_limit"), arg("config"), arg("execute"), arg("planner_threads"), arg("throws"),
           arg("threads"), arg("out"), arg("ompl_log"), arg("plot"))
      .def("job_count", &Sweep::jobCount)
      .def("begin", &Sweep::begin)
      .def("run", &Sweep::run, arg("which"))
      .def("finish", &Sweep::finish, arg("results"), arg("total_s"));
}

}  // namespace nr::py
