#include "pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <stdexcept>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "planning/plan_builder.h"
#include "world/problem_states.h"

namespace nr {

int runGuarded(const std::function<int()>& body, std::ostream& err,
               const std::atomic<int>* signal) {
  try {
    return body();
  } catch (const InputError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const EnvironmentError& e) {
    err << "error: " << e.what() << "\n";
    return kExitEnvironment;
  } catch (const Interrupted&) {
    const int sig = signal && signal->load() != 0 ? signal->load() : SIGINT;
    err << "interrupted ("
        << (sig == SIGTERM  ? "SIGTERM"
            : sig == SIGINT ? "SIGINT"
                            : "a signal")
        << "): the previous outputs are kept, nothing of this run is\n";
    return 128 + sig;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

namespace {

HolderRank holderRank(const DriveCandidate& c) {
  return HolderRank{c.held.arm, c.held.grasp, c.margin, c.manipulability};
}

std::vector<ThrowReport> sutureReport(const SuturePlanning& s) {
  std::vector<ThrowReport> out;
  for (size_t i = 0; i < s.choices.size(); ++i) {
    const ThrowChoice& c = s.choices[i];
    ThrowReport t;
    t.number = static_cast<int>(i) + 1;
    t.entry = c.drive->stitch().entry;
    t.exit = c.drive->stitch().exit;
    t.driver = holderRank(c.chosen().driver);
    t.puller = holderRank(c.chosen().puller);
    t.psi_out = c.drive->psiOut();
    for (const ThrowPair& p : c.ranking)
      t.ranking.push_back({holderRank(p.driver), holderRank(p.puller), p.score()});
    t.choice_time_s = c.time_s;
    if (i < s.throws.size()) {
      const ThrowPlanning& p = s.throws[i];
      t.planned = p.regrasp.solved;
      t.handoffs_before = p.regrasp.handoffs();
      t.regrasp_time_s = p.regrasp.time_s;
      t.drive_time_s = p.drive_time_s;
      t.pull_time_s = p.pull_time_s;
    }
    out.push_back(std::move(t));
  }
  return out;
}

// A given plan's throws, read from its motions (no choice was made here: no margins, no
// ranking, no times).
std::vector<ThrowReport> throwsOfPlan(const Plan& plan) {
  std::vector<ThrowReport> out;
  auto of = [&](int number) -> ThrowReport& {
    for (ThrowReport& t : out)
      if (t.number == number) return t;
    out.emplace_back();
    out.back().number = number;
    out.back().driver.margin = out.back().puller.margin = std::nan("");
    out.back().driver.manipulability = out.back().puller.manipulability = std::nan("");
    return out.back();
  };
  for (const Motion& m : plan.motions) {
    if (m.throw_number <= 0) continue;
    ThrowReport& t = of(m.throw_number);
    t.handoffs_before += m.type == Motion::Type::kHandoff;
    if (m.type == Motion::Type::kDrive) {
      t.entry = m.stitch.entry;
      t.exit = m.stitch.exit;
      t.psi_out = m.psi_out;
      t.driver.arm = m.held.arm;
      t.driver.grasp = m.held.grasp;
    } else if (m.type == Motion::Type::kPull) {
      t.puller.arm = m.held.arm;
      t.puller.grasp = m.held.grasp;
      t.planned = true;
    }
  }
  return out;
}

// Table I's count of each throw's regrasp (from the holder the throw starts with to its
// driver), summed; a plan without throws: from its first holder to the goal's.
int handoffsNeeded(const GraspSet& grasps, const Plan& plan, const HybridState& goal) {
  if (plan.waypoints.empty()) return 0;
  int sum = 0, number = 0;
  HeldBy from = plan.waypoints.front().held;
  for (const Motion& m : plan.motions) {
    if (m.throw_number != number && m.from >= 0 && m.from < static_cast<int>(plan.waypoints.size()))
      from = plan.waypoints[static_cast<size_t>(m.from)].held;
    number = m.throw_number;
    if (number > 0 && m.type == Motion::Type::kDrive) sum += handoffCount(grasps, from, m.held);
  }
  return number > 0 ? sum : handoffCount(grasps, plan.waypoints.front().held, goal.held);
}

}  // namespace

int PipelineRun::exitCode() const {
  if (!plan) return kExitNoPlan;
  return verified() ? kExitVerified : kExitNotVerified;
}

std::string PipelineRun::firstFailure() const {
  if (!plan) return "no plan found";
  if (check && !check->ok) return "plan check: " + check->failures.front();
  if (verdict && !verdict->verified) return verdict->failures.front();
  return "";
}

Report PipelineRun::report() const {
  Report r;
  r.solved = plan && plan->solved;
  r.planning_time_s = plan ? plan->planning_time_s : planning.time_s;
  r.tree_nodes = plan ? plan->tree_nodes : planning.tree_nodes;
  r.handoffs_needed = handoffs_needed;
  r.state_checks = planning.state_checks;
  r.motion_checks = planning.motion_checks;
  if (plan) {
    r.handoffs = plan->handoffs;
    r.motions = static_cast<int>(plan->motions.size());
  }
  if (check) {
    r.plan_samples_checked = check->samples;
    for (const std::string& f : check->failures) r.failures.push_back("plan check: " + f);
  }
  if (stitch) {
    StitchReport s;
    s.chosen = holderRank(stitch->chosen());
    s.candidates_feasible = stitch->feasible();
    for (int i = 0; i < std::min(5, s.candidates_feasible); ++i)
      s.ranking.push_back(holderRank(stitch->ranking[static_cast<size_t>(i)]));
    s.choice_time_s = stitch->choice_time_s;
    s.drive_time_s = stitch->drive_time_s;
    r.stitch = s;
  }
  if (suture)
    r.suture = sutureReport(*suture);
  else if (plan)
    r.suture = throwsOfPlan(*plan);
  r.uncertainty = uncertainty;
  if (verdict) {
    r.execution = *verdict;
    for (const std::string& f : verdict->failures) r.failures.push_back(f);
    // A plan the re-check refused completes no throw, whatever its execution shows.
    if (check && !check->ok)
      for (Verdict::Throw& t : r.execution->throws) t.verified = false;
  }
  return r;
}

Pipeline::Pipeline(const World& world, PlannerConfig config, bool execute)
    : world_(world), planner_(world, std::move(config)), execute_(execute) {}

std::pair<HybridState, HybridState> Pipeline::validate(const Problem& problem,
                                                       std::optional<StitchChoice>* stitch,
                                                       std::vector<ThrowChoice>* throws) const {
  const HybridState start = resolveState(world_, problem.start, problem.file, "start");
  if (problem.suture) {
    std::vector<ThrowChoice> c = chooseThrows(world_, *problem.suture, problem.seed, problem.file,
                                              planner_.primitives().resolution());
    const HybridState goal = SuturePlanner::pulledState(c.back());
    if (throws) *throws = std::move(c);
    return {start, goal};
  }
  if (!problem.stitch) return {start, resolveState(world_, problem.goal, problem.file, "goal")};
  const auto t0 = std::chrono::steady_clock::now();
  StitchChoice c;
  c.drive = std::make_shared<const NeedleDrive>(stitchDrive(world_, *problem.stitch, problem.file));
  c.ranking = DriveChecker(world_, planner_.primitives().resolution())
                  .rank(*c.drive, problem.stitch->arm, problem.stitch->grasp);
  if (c.ranking.empty() || !c.ranking.front().feasible) {
    const std::string field = problem.stitch->grasp >= 0 ? "goal.grasp"
                              : problem.stitch->arm != 0 ? "goal.arm"
                                                         : "goal.stitch";
    throw InputError(problem.file, field,
                     "no arm and grasp can drive this stitch; the best candidate, " +
                         (c.ranking.empty() ? std::string("none") : c.ranking.front().failure));
  }
  c.choice_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const HybridState goal{c.drive->needleAt(c.drive->psiStart()), c.chosen().held};
  if (stitch) *stitch = std::move(c);
  return {start, goal};
}

PipelineRun Pipeline::run(const Problem& problem, const std::string& scene_name,
                          const PipelineHooks& hooks, const std::atomic<bool>* stop) {
  seed_ = problem.seed;
  time_limit_s_ = problem.time_limit_s;
  if (problem.suture && noise_.on)
    throw InputError(problem.file, "goal.suture",
                     "the grasp-error model (--grasp-noise, --grasp-perturbation) runs regrasps "
                     "and stitches; a running suture under noise is not supported");
  if (problem.suture) return runSuture(problem, scene_name, hooks, stop);
  PipelineRun r;
  std::tie(r.start, r.goal) = validate(problem, &r.stitch);
  if (hooks.validated) hooks.validated(problem);
  r.handoffs_needed = handoffCount(world_.grasps, r.start.held, r.goal.held);
  r.planning = planner_.solve(r.start, r.goal, problem.time_limit_s, problem.seed, stop);
  if (stop && stop->load()) throw Interrupted();
  r.target.start = r.start;
  r.target.goal = r.goal;
  if (r.stitch) {
    const NeedleDrive& d = *r.stitch->drive;
    r.target.goal = HybridState{d.needleAt(d.psiEnd()), r.goal.held};
    r.target.stitch = d.stitch();
    r.target.stitch_arm = problem.stitch->arm;
    r.target.stitch_grasp = problem.stitch->grasp;
  }
  if (!r.planning.solved) return r;
  r.plan = buildPlan(planner_.primitives(), r.planning, scene_name);
  if (r.stitch) {
    // The stitch's planning time: choosing the holder, the regrasp, making the drive.
    const auto t0 = std::chrono::steady_clock::now();
    appendDrive(*r.plan, planner_.primitives(), *r.stitch->drive, r.goal.held);
    r.stitch->drive_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.plan->planning_time_s += r.stitch->choice_time_s + r.stitch->drive_time_s;
  }
  if (hooks.planned) hooks.planned(*r.plan);
  checkAndExecute(r, hooks, stop);
  return r;
}

PipelineRun Pipeline::runSuture(const Problem& problem, const std::string& scene_name,
                                const PipelineHooks& hooks, const std::atomic<bool>* stop) {
  PipelineRun r;
  r.suture.emplace();
  std::tie(r.start, r.goal) = validate(problem, nullptr, &r.suture->choices);
  if (hooks.validated) hooks.validated(problem);
  r.plan = SuturePlanner(planner_).plan(r.start, problem.time_limit_s, problem.seed, scene_name,
                                        &*r.suture, stop);
  if (stop && stop->load()) throw Interrupted();
  r.planning = r.suture->regrasps();
  r.target.start = r.start;
  r.target.goal = r.goal;
  r.target.suture = problem.suture->throws;
  if (!r.plan) return r;
  r.handoffs_needed = r.plan->handoffs_needed;
  if (hooks.planned) hooks.planned(*r.plan);
  checkAndExecute(r, hooks, stop);
  return r;
}

PipelineRun Pipeline::replay(const Plan& plan, const PlanTarget& target, const PipelineHooks& hooks,
                             const std::atomic<bool>* stop) {
  if (!target.goal) throw std::invalid_argument("Pipeline::replay: the target has no goal");
  if (noise_.on && (target.stitch || !target.suture.empty()))
    throw InputError("--plan", "",
                     "a given plan runs under the grasp-error model only when it "
                     "is a regrasp (no drive, no throws)");
  seed_ = 1;
  time_limit_s_ = 60;
  PipelineRun r;
  r.plan = plan;
  r.target = target;
  r.handoffs_needed = handoffsNeeded(world_.grasps, plan, *target.goal);
  checkAndExecute(r, hooks, stop);
  return r;
}

PlanTarget Pipeline::targetFor(const Problem& problem, const Plan& plan) const {
  PlanTarget t;
  t.start = resolveState(world_, problem.start, problem.file, "start");
  if (problem.suture) {
    validateSuture(world_, *problem.suture, problem.file);
    t.suture = problem.suture->throws;
    // Whoever the plan pulls the last throw with (the checks say whether the throw allows it):
    // the goal's pose is where that pull ends either way.
    const ThrowGoal& last = t.suture.back();
    const bool pulls = !plan.motions.empty() && plan.motions.back().type == Motion::Type::kPull;
    const HeldBy holder = pulls                    ? plan.motions.back().held
                          : plan.waypoints.empty() ? HeldBy{}
                                                   : plan.waypoints.back().held;
    t.goal = HybridState{NeedleDrive(last.spec, kNeedleRadius).pulledPose(), holder};
    return t;
  }
  if (!problem.stitch) {
    t.goal = resolveState(world_, problem.goal, problem.file, "goal");
    return t;
  }
  const NeedleDrive d = stitchDrive(world_, *problem.stitch, problem.file);
  t.stitch = d.stitch();
  t.stitch_arm = problem.stitch->arm;
  t.stitch_grasp = problem.stitch->grasp;
  // Whoever the plan drives with (the checks say whether the problem allows it), else whoever
  // holds at its end: the goal's pose is the drive's end either way.
  const bool drives = !plan.motions.empty() && plan.motions.back().type == Motion::Type::kDrive;
  const HeldBy holder = drives                   ? plan.motions.back().held
                        : plan.waypoints.empty() ? HeldBy{}
                                                 : plan.waypoints.back().held;
  t.goal = HybridState{d.needleAt(d.psiEnd()), holder};
  return t;
}

PlanTarget Pipeline::ownTarget(const Plan& plan) {
  PlanTarget t;
  if (plan.waypoints.empty()) return t;
  t.start = plan.waypoints.front();
  t.goal = plan.waypoints.back();
  // Its own throws: each drive of a throw, with any driver and puller.
  for (const Motion& m : plan.motions)
    if (m.throw_number > 0 && m.type == Motion::Type::kDrive) {
      ThrowGoal g;
      g.spec = m.stitch;
      t.suture.push_back(g);
    }
  if (t.suture.empty() && !plan.motions.empty() && plan.motions.back().type == Motion::Type::kDrive)
    t.stitch = plan.motions.back().stitch;
  return t;
}

void Pipeline::checkAndExecute(PipelineRun& r, const PipelineHooks& hooks,
                               const std::atomic<bool>* stop) {
  r.check = checkPlan(world_, *r.plan);
  const PlanCheck against = checkPlanTarget(world_, *r.plan, r.target);
  r.check->ok = r.check->ok && against.ok;
  r.check->failures.insert(r.check->failures.end(), against.failures.begin(),
                           against.failures.end());
  if (!execute_) return;
  if (!executor_) executor_ = std::make_unique<Executor>(world_.scene);
  // The step hook watches as a monitor does, and judges nothing.
  struct StepWatcher : Monitor {
    const std::function<void(const mjData*, const TrajectorySample&)>& hook;
    explicit StepWatcher(const std::function<void(const mjData*, const TrajectorySample&)>& h)
        : hook(h) {}
    void step(const StepView& v) override { hook(v.d, v.planned); }
    void judge(Verdict&) const override {}
  } watcher(hooks.steps);
  std::vector<Monitor*> extra = hooks.watchers;
  if (hooks.steps) extra.push_back(&watcher);
  if (!noise_.on) {
    r.verdict = executeAndVerify(*executor_, *r.plan, *r.target.goal, world_.grasps, hooks.frames,
                                 hooks.faults, extra, stop);
    return;
  }
  executeUnderNoise(r, hooks, extra, stop);
}

void Pipeline::executeUnderNoise(PipelineRun& r, const PipelineHooks& hooks,
                                 const std::vector<Monitor*>& extra,
                                 const std::atomic<bool>* stop) {
  LoopTask task{*r.target.goal, nullptr};
  if (r.stitch) task = LoopTask{r.goal, r.stitch->drive};
  LoopSetup setup;
  setup.noise = noise_;
  setup.seed = noise_.seed.value_or(seed_);
  setup.plan_seed = seed_;
  setup.time_limit_s = time_limit_s_;
  setup.scene_name = r.plan->scene;
  setup.may_replan = hooks.may_replan;
  setup.stop = stop;
  BeliefLoop loop(world_, planner_.config(), task, setup);
  loop.follows(*r.plan);
  r.verdict = executeAndVerify(*executor_, *r.plan, *r.target.goal, world_.grasps, hooks.frames,
                               hooks.faults, extra, stop, &loop);
  r.uncertainty = loop.report(*r.verdict);
  if (!r.uncertainty->gave_up.empty()) {
    r.verdict->failures.push_back("the closed loop gave up: " + r.uncertainty->gave_up);
    r.verdict->verified = false;
  }
}

}  // namespace nr
