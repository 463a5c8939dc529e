// Owns the one way a problem becomes a verified result, used by simulate-and-verify and by
// regrasp-bench alike: validate the problem's states against the world, plan, build the
// executable plan, re-check it independently, execute it in dynamics and verify it (rendering
// happens through the frame hook while it executes). Also the exit codes both tools share, and
// the guard that maps exceptions to them.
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
#include "planning/regrasp_planner.h"
#include "simulation/verifier.h"
#include "suture/suture_planner.h"
#include "uncertainty/belief_loop.h"
#include "world/plan_checker.h"
#include "world/stitch.h"

namespace nr {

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
};

// A stitch goal, chosen: its drive, every allowed holder ranked (docs/INTERFACES.md), and what
// choosing and making the drive cost.
struct StitchChoice {
  std::shared_ptr<const NeedleDrive> drive;
  std::vector<DriveCandidate> ranking;  // feasible first, best first
  double choice_time_s = 0, drive_time_s = 0;
  const DriveCandidate& chosen() const { return ranking.front(); }
  int feasible() const {  // the feasible come first
    int n = 0;
    while (n < static_cast<int>(ranking.size()) && ranking[static_cast<size_t>(n)].feasible) ++n;
    return n;
  }
};

struct PipelineRun {
  // With a stitch goal, the goal is the pre-drive state of the chosen holder; with a suture
  // goal, the last throw's pulled needle held by its puller.
  HybridState start, goal;
  PlanTarget target;  // what the plan was checked against; its goal the run's end
  std::optional<StitchChoice> stitch;
  std::optional<SuturePlanning> suture;  // a suture goal's choices and what each throw cost
  int handoffs_needed = 0;               // Table I's count from the start holder to the goal holder
  PlanningResult planning;               // empty when the plan was given
  std::optional<Plan> plan;              // absent when no plan was found
  std::optional<PlanCheck> check;
  std::optional<Verdict> verdict;                // absent when not executed
  std::optional<UncertaintyReport> uncertainty;  // a run under a grasp-error model
  bool verified() const { return check && check->ok && verdict && verdict->verified; }
  // The exit status this run earns.
  int exitCode() const;
  // One sentence for a failed run (the first failure), "" when verified.
  std::string firstFailure() const;
  // The report as report.json holds it.
  Report report() const;
};

class Pipeline {
 public:
  Pipeline(const World& world, PlannerConfig config, bool execute = true);
  // Throws InputError naming `problem.file` when a state is not valid in the world, or a stitch
  // goal is not one (world/stitch.h) or no allowed holder can drive it (naming the best
  // candidate's first failure), or a suture's throw is not one or no pair can make it
  // (suture/suture_planner.h). For a stitch the goal is the chosen holder's pre-drive state,
  // for a suture the last throw's pulled state.
  std::pair<HybridState, HybridState> validate(const Problem& problem,
                                               std::optional<StitchChoice>* stitch = nullptr,
                                               std::vector<ThrowChoice>* throws = nullptr) const;
  // validate, plan, build, re-check, execute and verify. `scene_name` goes into the plan.
  // Throws Interrupted once `*stop` is set.
  PipelineRun run(const Problem& problem, const std::string& scene_name,
                  const PipelineHooks& hooks = {}, const std::atomic<bool>* stop = nullptr);
  // A plan given whole: checked against `target`, re-checked, executed and verified (its
  // executed end against target.goal, which must be set).
  PipelineRun replay(const Plan& plan, const PlanTarget& target, const PipelineHooks& hooks = {},
                     const std::atomic<bool>* stop = nullptr);
  // What a plan must do for `problem`: start at its start and end at its goal; for a stitch,
  // end with its drive (the goal is then the drive's end, held by the plan's driving holder);
  // for a suture, make its throws (the goal the last pull's end, held by the plan's last
  // puller). Throws InputError as validate() does, but chooses no holders.
  PlanTarget targetFor(const Problem& problem, const Plan& plan) const;
  // What a plan given alone must do: go from its first waypoint to its last (and drive its own
  // stitch whole, when it ends with a drive; make its own throws whole, when it has any).
  static PlanTarget ownTarget(const Plan& plan);
  const RegraspPlanner& planner() const { return planner_; }
  // Executes every run under this grasp-error model (docs/INTERFACES.md, "Uncertainty");
  // settings with `on` false (the default) change nothing.
  void setNoise(const NoiseSettings& noise) { noise_ = noise; }

 private:
  // Under noise: the closed (or open) loop's verdict and report for the run's plan.
  void executeUnderNoise(PipelineRun& r, const PipelineHooks& hooks,
                         const std::vector<Monitor*>& extra, const std::atomic<bool>* stop);
  PipelineRun runSuture(const Problem& problem, const std::string& scene_name,
                        const PipelineHooks& hooks, const std::atomic<bool>* stop);
  void checkAndExecute(PipelineRun& r, const PipelineHooks& hooks, const std::atomic<bool>* stop);
  const World& world_;
  RegraspPlanner planner_;
  bool execute_;
  std::unique_ptr<Executor> executor_;
  NoiseSettings noise_;
  unsigned seed_ = 1;         // the run's problem seed (replay: 1)
  double time_limit_s_ = 60;  // the run's planning limit
};

}  // namespace nr
