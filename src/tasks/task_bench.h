// Owns a task's benchmark as the bench runs it (regrasp-bench, and Python's sweeps on Dask): the
// settings the flags give, its trials in a fixed order (trial i's problem and seed depend on i
// alone, so that any split of the trials gives the same results), each trial's result as a record
// its field table made, and what a run of them prints and writes. The runner that puts trials
// through the pipeline is the bench's (benchmark/trial_runner.h); it never asks which task.
#pragma once

#include <atomic>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "core/record.h"
#include "io/atomic_file.h"
#include "io/record_json.h"
#include "simulation/grasp_noise.h"
#include "tasks/task.h"
#include "thread/suture_thread.h"

namespace nr {

struct BenchSettings {
  std::vector<PlannerConfig> configs;
  std::vector<int> cases{1, 2, 3};                // a regrasp benchmark's Table I cases
  int throws = 4;                                 // a suture benchmark's throws per suture
  double bite_min_m = 0.008, bite_max_m = 0.016;  // a stitch benchmark's drawn bites
  int trials = 100;
  unsigned seed = 1;
  double time_limit_s = 60;
  int threads = 1;
  bool execute = false;
  std::string write_problems_dir;  // when set, every drawn problem is saved there
  // When not empty: these problems instead of drawn ones (`trials` and `seed` then do not apply).
  std::vector<Problem> problems;
  NoiseSettings noise;  // every executed trial under this grasp-error model (off: none)
  std::optional<ThreadSettings> thread;  // every executed trial with a pad with the thread
};

// The flags of a benchmark run that shape its outputs, as regrasp-bench takes them.
struct BenchOptions {
  std::string handoffs = "1,2,3", config = "default", out, ompl_log, plot, given_dir;
  int planner_threads = 1;
  std::vector<double> noise_levels;  // --noise-sweep: every level, closed and open loop
  std::string machine;               // "host, CPU model, N threads"
  std::string scene;                 // the scene the trials run in
  // The flags given that a task's benchmark may refuse ("--problems", "--config both", ...).
  std::vector<std::string> given;
  BenchSettings s;
};

// InputError "FLAG: does not apply with MODE" for the first of `flags` that `o` was given.
void refuseFlags(const BenchOptions& o, const std::string& mode,
                 const std::vector<std::string>& flags);
// ", config C, limit T s, N thread(s), M planner thread(s) per solve" and a blank line.
void printSettings(std::ostream& out, const BenchOptions& o);

// One trial: its problem, the planner configuration it runs with, and its file name under
// --write-problems ("" when it is not saved: a given problem, or a second configuration's).
struct Trial {
  Problem problem;
  size_t config = 0;
  std::string save_as;
  // Drawn problem number `i` of a task's benchmark: named "TASK trial I" in messages and saved
  // as TASK_trialIII.json.
  static Trial drawn(Problem p, const std::string& task, size_t i);
};

// InputError naming the scene and `flag` when the world has no tissue pad to `verb`.
void requireTissuePad(const World& world, const std::string& flag, const std::string& verb);

// How a trial's run came out, as the bench saw it: the run (with its task's run), or the refusal
// of its problem's goal, or neither when it was interrupted (not a result).
struct TrialOutcome {
  const RunOutcome* run = nullptr;
  const TaskRun* task = nullptr;
  const InputError* refused = nullptr;
  bool stopped = false;  // the run was asked to stop (an unsolved trial then is not a result)
};

class TrialSet {
 public:
  virtual ~TrialSet() = default;
  virtual size_t count() const = 0;
  virtual Trial trial(size_t i) const = 0;
  // Whether a refusal of the trial's goal is a result of the benchmark (an infeasible stitch)
  // rather than bad input.
  virtual bool refusalIsResult(const InputError& e) const = 0;
  // Trial i's result, every field (a Python dict reads it back whole): `finished` false when it
  // was interrupted.
  virtual Record result(size_t i, const Trial& t, const TrialOutcome& o) const = 0;
};

// The trials of `s` run as records, in the set's order (the bench's runner); `part` of `parts`:
// which of a benchmark's runs this is (a noise sweep makes one per level and mode), for its
// progress.
using TrialRunner = std::function<std::vector<Record>(const BenchSettings& s, int part, int parts)>;

// A benchmark run of one task: its trials run (by `run`, or by someone else and handed to
// `finish`), then what it prints and the files it writes.
class Bench {
 public:
  virtual ~Bench() = default;
  // Refuses (InputError naming the flag) what does not apply to this task's benchmark.
  virtual void check(const BenchOptions& o) const = 0;
  // Before the trials, in the world they run in (the regrasp cases measure their cost model).
  virtual void begin(const World& world) { (void)world; }
  // Runs the trials with `runner` (a noise sweep runs them once per level and mode); stops
  // starting runs once `stop` is set.
  virtual void run(const TrialRunner& runner, const std::atomic<bool>& stop);
  // Takes the finished trials (in the set's order) and the wall time they took.
  virtual void finish(std::vector<Record> results, double total_s) = 0;
  virtual void print(std::ostream& out) const = 0;
  // Writes --out, --ompl-log and --plot, each whole, those that were asked for.
  virtual void write() const = 0;

 protected:
  explicit Bench(BenchOptions o) : o_(std::move(o)) {}
  BenchOptions o_;
};

// A benchmark whose trials' results are records of one struct R's field table, with `finished`,
// `infeasible` and `verified` among its fields (the stitch's and the suture's). Its results file:
// {"format", "seed", "machine", "trials_run", "infeasible", "verified", "trials"}, the trials
// those that finished.
template <typename R>
class ResultsBench : public Bench {
 public:
  void finish(std::vector<Record> records, double) override {
    results_.clear();
    for (const Record& r : records) results_.push_back(R::fields().read(r));
  }
  void write() const override {
    if (o_.out.empty()) return;
    ValueList trials;
    int verified = 0, infeasible = 0, n = 0;
    for (const R& r : results_) {
      if (!r.finished) continue;
      ++n;
      verified += r.verified;
      infeasible += r.infeasible;
      trials.push_back(R::fields().write(r));
    }
    const Record j{{"format", format_}, {"seed", o_.s.seed},        {"machine", o_.machine},
                   {"trials_run", n},   {"infeasible", infeasible}, {"verified", verified},
                   {"trials", trials}};
    writeFileAtomically(o_.out, recordText(j));
  }

 protected:
  ResultsBench(BenchOptions o, const char* format) : Bench(std::move(o)), format_(format) {}
  std::vector<R> results_;

 private:
  const char* format_;
};

}  // namespace nr
