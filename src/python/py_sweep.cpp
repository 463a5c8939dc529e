// The sweep's C++ half: a task's benchmark trials by index (regrasp-bench's, the regrasp cases,
// --stitch or --suture), their results as plain dicts (what a Dask task sends back: each record
// its task's field table made), and the run finished as regrasp-bench finishes it (the same table
// or summary, results JSON, OMPL log and figure). It never asks which task.
#include <pybind11/stl.h>

#include <sstream>

#include "benchmark/bench_options.h"
#include "benchmark/trial_runner.h"
#include "core/input_error.h"
#include "io/atomic_file.h"
#include "python/py_values.h"
#include "tasks/tasks.h"

namespace nr::py {

namespace {

// One benchmark's settings, as regrasp-bench's flags give them; its trials by index, and its
// finish.
class Sweep {
 public:
  Sweep(BenchOptions o, const std::string& task)
      : o_(std::move(o)), task_(taskNamed(task, "mode")) {
    if (!validTimeLimit(o_.s.time_limit_s)) throw InputError("--time-limit", "", kTimeLimitRule);
    o_.s.cases = parseHandoffCases(o_.handoffs);
    o_.s.configs = benchConfigs(o_.config, o_.planner_threads);
    for (const auto& [flag, f] :
         {std::make_pair("--out", o_.out), std::make_pair("--ompl-log", o_.ompl_log),
          std::make_pair("--plot", o_.plot)}) {
      const std::string why = f.empty() ? "" : unwritableFileProblem(f);
      if (!why.empty()) throw InputError(f, flag, why);
    }
    task_.bench(o_)->check(o_);
    scene_ = Scene::load(task_.defaultScene());
    o_.scene = scene_->model->path();
  }
  size_t jobCount() const { return task_.trials(*scene_->world, o_.s)->count(); }
  pyb::list run(const std::vector<size_t>& which) const {
    std::atomic<bool> stop{false};
    std::vector<Record> r;
    {
      pyb::gil_scoped_release release;
      r = runTrials(*scene_->world, task_, o_.s, which, stop);
    }
    pyb::list out;
    for (const Record& rec : r) out.append(recordDict(rec));
    return out;
  }
  // Before the trials, on the client: this machine, the start time, and what the task measures
  // before its trials (the regrasp cases' cost model), as regrasp-bench does.
  void begin() {
    pyb::gil_scoped_release release;
    o_.machine = machineDescription();
    bench_ = task_.bench(o_);
    bench_->begin(*scene_->world);
  }
  // Prints nothing itself: returns the printed summary, and writes the files asked for.
  std::string finish(const pyb::list& results, double total_s) {
    if (!bench_) begin();
    std::vector<Record> all;
    for (const pyb::handle& h : results) all.push_back(dictRecord(h.cast<pyb::dict>()));
    std::ostringstream out;
    pyb::gil_scoped_release release;
    bench_->finish(std::move(all), total_s);
    bench_->print(out);
    bench_->write();
    return out.str();
  }

 private:
  BenchOptions o_;
  const Task& task_;
  std::shared_ptr<Scene> scene_;
  std::unique_ptr<Bench> bench_;
};

}  // namespace

void bindSweep(pyb::module_& m) {
  using pyb::arg;
  pyb::class_<Sweep>(m, "_Sweep")
      .def(pyb::init([](const std::string& mode, std::string handoffs, int trials, unsigned seed,
                        double time_limit, std::string config, bool execute, int planner_threads,
                        int throws, int threads, std::string out, std::string ompl_log,
                        std::string plot) {
             BenchOptions o;
             o.handoffs = std::move(handoffs);
             o.config = std::move(config);
             o.out = std::move(out);
             o.ompl_log = std::move(ompl_log);
             o.plot = std::move(plot);
             o.planner_threads = planner_threads;
             o.s.throws = throws;
             o.s.trials = trials;
             o.s.seed = seed;
             o.s.time_limit_s = time_limit;
             o.s.execute = execute;
             o.s.threads = threads;
             return Sweep(std::move(o), mode);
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
