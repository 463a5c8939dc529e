#include "benchmark/bench_runner.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/problem_file.h"
#include "pipeline/pipeline.h"
#include "planning/regrasp_checkers.h"
#include "world/problem_generator.h"

namespace nr {

BenchRunner::BenchRunner(const World& world, BenchSettings settings)
    : world_(world), s_(std::move(settings)) {}

unsigned BenchRunner::problemSeed(unsigned seed, int handoffs, int trial) {
  // A fixed mix (splitmix-style) so neighbouring trials get unrelated generators.
  unsigned long long x = (static_cast<unsigned long long>(seed) << 32) ^
                         (static_cast<unsigned long long>(handoffs) << 24) ^
                         static_cast<unsigned>(trial);
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return static_cast<unsigned>(x ^ (x >> 31));
}

std::vector<BenchRunner::Job> BenchRunner::jobs() const {
  std::vector<Job> jobs;
  for (size_t c = 0; c < s_.configs.size(); ++c)
    for (int n : s_.cases) {
      if (s_.problems.empty()) {
        for (int t = 0; t < s_.trials; ++t) jobs.push_back(Job{c, n, t, nullptr});
        continue;
      }
      int trial = 0;
      for (const Problem& p : s_.problems)
        if (handoffCount(world_.grasps, {p.start.arm, p.start.grasp}, {p.goal.arm, p.goal.grasp}) ==
            n)
          jobs.push_back(Job{c, n, trial++, &p});
    }
  return jobs;
}

std::vector<TrialResult> BenchRunner::run(const std::atomic<bool>& stop,
                                          const ProgressFn& progress) {
  std::vector<size_t> every(jobCount());
  for (size_t i = 0; i < every.size(); ++i) every[i] = i;
  return run(every, stop, progress);
}

std::vector<TrialResult> BenchRunner::run(const std::vector<size_t>& which,
                                          const std::atomic<bool>& stop,
                                          const ProgressFn& progress) {
  const std::vector<Job> every = jobs();
  std::vector<Job> all;
  for (size_t i : which) {
    if (i >= every.size()) throw std::out_of_range("no benchmark job " + std::to_string(i));
    all.push_back(every[i]);
  }
  std::vector<TrialResult> results(all.size());
  if (!s_.write_problems_dir.empty()) std::filesystem::create_directories(s_.write_problems_dir);
  runJobs(all.size(), s_.threads, stop, progress, [&] {
    // One pipeline per configuration and thread: each owns its planner and executor.
    std::vector<std::unique_ptr<Pipeline>> pipelines;
    for (const PlannerConfig& c : s_.configs)
      pipelines.push_back(std::make_unique<Pipeline>(world_, c, s_.execute));
    for (auto& p : pipelines) p->setNoise(s_.noise);
    return [&, pipelines = std::move(pipelines)](size_t i) {
      results[i] = trial(*pipelines[all[i].config], all[i], stop);
    };
  });
  return results;
}

TrialResult BenchRunner::trial(Pipeline& pipeline, const Job& job,
                               const std::atomic<bool>& stop) const {
  TrialResult r;
  r.config = s_.configs[job.config].name;
  r.handoffs_needed = job.handoffs;
  r.trial = job.trial;
  Problem problem;
  if (job.given) {
    problem = *job.given;
    r.problem_file = problem.file;
  } else {
    r.problem_seed = problemSeed(s_.seed, job.handoffs, job.trial);
    problem = ProblemGenerator(world_, r.problem_seed).generate(job.handoffs);
    problem.file = "generated";
  }
  problem.time_limit_s = s_.time_limit_s;
  r.planner_seed = problem.seed;
  if (!s_.write_problems_dir.empty() && job.config == 0 && !job.given) {
    char name[64];
    std::snprintf(name, sizeof(name), "/handoffs%d_trial%03d.json", job.handoffs, job.trial);
    saveProblem(s_.write_problems_dir + name, problem);
  }
  PipelineRun run;
  try {
    run = pipeline.run(problem, world_.scene->path(), {}, &stop);
  } catch (const Interrupted&) {
    return r;  // not a result: `finished` stays false
  }
  const PlanningResult& pr = run.planning;
  r.solved = pr.solved;
  r.time_s = pr.time_s;
  r.tree_nodes = pr.tree_nodes;
  r.state_checks = pr.state_checks;
  r.motion_checks = pr.motion_checks;
  r.scene_queries = pr.scene_queries;
  r.distance_queries = pr.distance_queries;
  r.plan_handoffs = pr.handoffs();
  r.routes_planned = pr.routes_planned;
  if (pr.solved && r.plan_handoffs > job.handoffs) {
    // More handoffs than Table I's N: was a direct way there to find?
    const DirectProbe probe = probeDirect(world_, run.start, run.goal, 20000, r.planner_seed);
    r.direct_states = probe.states;
    r.direct_motions = probe.motions;
  }
  if (run.verdict) {
    r.executed = true;
    r.executed_ok = run.verified();
    r.failure = run.firstFailure();
  }
  if (run.uncertainty) {
    r.noisy = true;
    r.dropped = run.uncertainty->dropped;
    r.misses = run.uncertainty->misses;
    r.replans = run.uncertainty->replans;
    r.corrections = run.uncertainty->corrections;
    r.replan_s = run.uncertainty->replan_time_s;
  }
  // An interrupted solve is not a result.
  r.finished = !(stop && !pr.solved);
  return r;
}

DirectProbe probeDirect(const World& world, const HybridState& start, const HybridState& goal,
                        int draws_per_level, unsigned seed) {
  const GraspSet& g = world.grasps;
  const int n = handoffCount(g, start.held, goal.held);
  const MotionPrimitives mp(world);
  auto space = std::make_shared<HybridStateSpace>(world, HybridSpaceParams{});
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  CheckCounters counters;
  CancelToken never;
  SceneQuery& query = world.queries.local();
  RegraspMotionValidator handoffs(si, mp, query, counters, never, true);
  handoffs.startSolve(seed, std::make_shared<MotionAnswers>());
  std::mt19937 rng(seed);
  constexpr int kMotionsTried = 20;
  DirectProbe probe;
  probe.states = probe.motions = std::numeric_limits<int>::max();
  for (int level = 1; level <= n; ++level) {
    std::vector<std::pair<HeldBy, HeldBy>> steps;
    for (int ga = 1; ga <= 2; ++ga)
      for (int a = 0; a < g.size(); ++a)
        for (int gb = 1; gb <= 2; ++gb)
          for (int b = 0; b < g.size(); ++b) {
            const HeldBy from{ga, a}, to{gb, b};
            if (isLegalHandoff(g, from, to) && handoffCount(g, start.held, from) == level - 1 &&
                handoffCount(g, start.held, to) == level &&
                handoffCount(g, to, goal.held) == n - level)
              steps.emplace_back(from, to);
          }
    int states = 0, motions = 0, tried = 0;
    for (int draw = 0; draw < draws_per_level && !steps.empty(); ++draw) {
      const auto& [from, to] = steps[rng() % steps.size()];
      const Joints q = PsmKinematics::uniformWithinLimits(rng);
      const Pose at = world.needleFromJoints(from.arm, q, from.grasp);
      const IkResult other = world.holdingJoints(to.arm, at, to.grasp);
      if (!other.ok()) continue;
      WorldSample both = world.holding(from, q, at);
      both.joints(to.arm) = other.q;
      both.graspOf(to.arm) = to.grasp;
      if (!world.check(query, both).ok()) continue;
      ++states;
      if (tried++ < kMotionsTried) motions += handoffs.check(at, from, at, to);
    }
    probe.states = std::min(probe.states, states);
    probe.motions = std::min(probe.motions, motions);
  }
  if (n == 0) probe.states = probe.motions = 0;
  return probe;
}

std::vector<Problem> loadProblemFolder(const std::string& dir, int grasp_count, ProblemKind kind) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir, "--problems", "is not a folder");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  if (ec) throw InputError(dir, "--problems", "cannot be read: " + ec.message());
  if (files.empty()) throw InputError(dir, "--problems", "holds no .json problem files");
  std::sort(files.begin(), files.end());
  std::vector<Problem> problems;
  for (const std::string& f : files) {
    problems.push_back(loadProblem(f, grasp_count));
    const Problem& p = problems.back();
    if (kind == ProblemKind::kSuture && !p.suture)
      throw InputError(f, "goal", "is not a suture goal; --suture --problems runs sutures");
    if (kind == ProblemKind::kRegrasp && (p.stitch || p.suture))
      throw InputError(f, p.stitch ? "goal.stitch" : "goal.suture",
                       std::string("is a ") + (p.stitch ? "stitch" : "suture") +
                           " problem; --problems runs regrasp problems (their case is the "
                           "Table I count between start and goal)");
    if (problems.back().scene != problems.front().scene)
      throw InputError(f, "scene",
                       "differs from the first problem's (" + problems.front().scene +
                           "): one benchmark runs in one scene");
  }
  return problems;
}

std::vector<WorldSample> costModelSamples(const World& world, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<WorldSample> samples;
  while (static_cast<int>(samples.size()) < count) {
    const HeldBy held{1 + static_cast<int>(rng() % 2), 147};
    const Joints q = PsmKinematics::uniformWithinLimits(rng);
    samples.push_back(world.holding(held, q, world.needleFromJoints(held.arm, q, held.grasp)));
  }
  return samples;
}

QueryCost measureQueryCost(const World& world, const std::vector<WorldSample>& samples) {
  constexpr int kRepeats = 5;
  using clock = std::chrono::steady_clock;
  auto perQueryUs = [&](clock::duration d) {
    return std::chrono::duration<double, std::micro>(d).count() /
           (kRepeats * static_cast<double>(samples.size()));
  };
  QueryCost c;
  SceneQuery& query = world.queries.local();
  long hits = 0;
  for (const bool distances : {false, true}) {
    const auto t0 = clock::now();
    for (int rep = 0; rep < kRepeats; ++rep)
      for (const WorldSample& s : samples)
        hits += query.proximity(s, nullptr, distances).nearest < SceneModel::kPlanningClearance;
    (distances ? c.distance_query_us : c.clearance_query_us) = perQueryUs(clock::now() - t0);
  }

  const mjModel* m = world.scene->model();
  mjData* d = mj_makeData(m);
  const auto t1 = clock::now();
  for (int rep = 0; rep < kRepeats; ++rep)
    for (const WorldSample& s : samples) {
      writeSample(*world.scene, s, d->qpos);
      mj_kinematics(m, d);
      mj_collision(m, d);
      hits += d->ncon;
    }
  c.full_query_us = perQueryUs(clock::now() - t1);
  mj_deleteData(d);
  // Keeps the loops from being optimised away.
  if (hits < 0) c.full_query_us = -1;
  return c;
}

}  // namespace nr
