// Owns the one way a problem becomes a verified result, used by simulate-and-verify, regrasp-bench
// and the Python module alike: its task validates it and chooses (tasks/task.h), the task plans
// it, the plan is re-checked independently (the one rule, its chain and ends, and what its task
// demands), executed in dynamics with the task's monitors and verified (rendering happens through
// the frame hook while it executes); under a grasp-error model, a closed loop supervises the run.
// The pipeline never asks which task it runs. Also the exit codes both tools share, and the guard
// that maps exceptions to them.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/problem.h"
#include "core/report.h"
#include "rendering/stereo_camera.h"
#include "simulation/verifier.h"
#include "tasks/task.h"
#include "thread/thread_monitor.h"

namespace nr {

class Observer;

enum ExitCode : int {
  kExitVerified = 0,       // planned (or loaded), executed and verified
  kExitNotVerified = 1,    // executed, but a check failed
  kExitBadInput = 2,       // a file, field or flag was refused
  kExitNoPlan = 3,         // no plan within the time limit
  kExitInternal = 4,       // a bug: an error that is not the input's fault
  kExitEnvironment = 5,    // the system refused what the run needed (a full disk, a folder)
  kExitInterrupted = 130,  // 128 + the signal: 130 for SIGINT, 143 for SIGTERM
};

// Runs `body`; an InputError becomes kExitBadInput with "error: <message>", an EnvironmentError
// kExitEnvironment with "error: <message>", Interrupted 128 + `*signal` (SIGINT when not given)
// with "interrupted", any other exception kExitInternal with "internal error: <message>", all
// on `err`.
int runGuarded(const std::function<int()>& body, std::ostream& err,
               const std::atomic<int>* signal = nullptr);
// MuJoCo's errors (which do not return) to stderr as "error: MuJoCo: ...", the temporaries in
// use removed (core/exit_cleanup.h), and the process ended: kExitEnvironment when memory ran out,
// kExitInternal otherwise. Never MuJoCo's own handler, which waits for Enter.
void sendMujocoErrorsToStderr();
// A tool's main() around `run`: the planner's and MuJoCo's warnings to stderr, its errors as
// above, SIGINT and SIGTERM asking the run to stop (run_signals.h), and its errors as exit codes
// (runGuarded).
int toolMain(int argc, char** argv, int (*run)(int, char**));

struct PipelineHooks {
  std::function<void(const Problem&)> validated;  // the problem is accepted, before planning
  std::function<void(const Plan&)> planned;       // the plan is built, before it is re-checked
  FrameHook frames;                               // key frames while executing
  // After every physics step while executing, with the planned sample in force (a video).
  std::function<void(const mjData*, const TrajectorySample&)> steps;
  // Watch every step of the execution and judge nothing (a TraceRecorder).
  std::vector<Monitor*> watchers;
  FaultHook* faults = nullptr;  // tests only
  // Tests only: under noise, false keeps the closed loop from replanning.
  std::function<bool()> may_replan;
  // Tests only: what the endoscope's pictures go through before the tracker (an occluder).
  std::function<void(StereoPair&, const mjData*)> pictures;
  // With the thread on: its points, before every key frame and every step hook (to draw it).
  std::function<void(const std::vector<Eigen::Vector3d>&)> thread;
};

// A run, as far as it went, and the task's run that made it.
struct PipelineRun : RunOutcome {
  std::unique_ptr<TaskRun> task;
  std::optional<ThreadReport> thread;  // executed with the thread on, in a scene with a pad
  // The exit status this run earns.
  int exitCode() const;
  // The report as report.json holds it, the task's sections among it.
  Report report() const;
};

class Pipeline {
 public:
  Pipeline(const World& world, PlannerConfig config, bool execute = true);
  ~Pipeline();
  // Its task validates the problem and chooses: InputError naming `problem.file` when it refuses
  // (a state not valid in the world, a goal the world cannot take). Then plan, build, re-check,
  // execute and verify. `scene_name` goes into the plan. Throws Interrupted once `*stop` is set.
  PipelineRun run(const Problem& problem, const std::string& scene_name,
                  const PipelineHooks& hooks = {}, const std::atomic<bool>* stop = nullptr);
  // A plan given whole, for `problem` (its task checks the plan against it, choosing nothing) or
  // alone (the first task that takes it as its own): re-checked, executed and verified.
  PipelineRun replay(const Plan& plan, const Problem* problem, const PipelineHooks& hooks = {},
                     const std::atomic<bool>* stop = nullptr);
  const RegraspPlanner& planner() const { return planner_; }
  // Executes every run under this grasp-error model (docs/INTERFACES.md, "Uncertainty");
  // settings with `on` false (the default) change nothing.
  void setNoise(const NoiseSettings& noise) { noise_ = noise; }
  // Executes every run in a scene with a pad with the suture thread (docs/INTERFACES.md, "The
  // suture thread"), its checks among the verifier's; none (the default) runs without it.
  void setThread(std::optional<ThreadSettings> thread) { thread_ = thread; }
  // Whether a run has the thread when neither --thread nor --no-thread says: by the problem's
  // goal, or, for a plan replayed alone, whether it drives the needle into tissue.
  static bool threadedByDefault(const Problem* problem, const Plan* plan);

 private:
  TaskContext context() const;
  void checkAndExecute(PipelineRun& r, const PipelineHooks& hooks, const std::atomic<bool>* stop);
  // Under noise: the closed (or open) loop's verdict and report for the run's plan.
  void executeUnderNoise(PipelineRun& r, const PipelineHooks& hooks, ExecutionOptions options);
  // The observer the noise settings name, with the run's noise seed.
  std::unique_ptr<Observer> makeObserver(unsigned seed, const PipelineHooks& hooks) const;
  const World& world_;
  std::unique_ptr<SceneQuery> query_;  // validation's and the plan check's
  RegraspPlanner planner_;
  bool execute_;
  std::unique_ptr<Executor> executor_;
  NoiseSettings noise_;
  std::optional<ThreadSettings> thread_;
  unsigned seed_ = 1;         // the run's problem seed (replay: 1)
  double time_limit_s_ = 60;  // the run's planning limit
};

}  // namespace nr
