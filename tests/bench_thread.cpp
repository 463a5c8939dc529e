// The suture thread's two candidates on the running suture example (docs/DESIGN.md, "The suture
// thread"), its plan made once with the thread and executed in full four ways: without a
// thread; with the thread the project uses (a rope of position-based dynamics beside MuJoCo,
// driven by the executed needle); and with a chain of 25 capsule bodies on ball joints hung
// from the needle's tail inside MuJoCo, its mass inflated (and its joints given armature) so
// that 1 ms Euler steps carry it, or at a real 3-0 monofilament's mass. Beside the time per
// step, what each shows the checks: the needle's executed error (a chain pulls on the needle),
// whether the chain stayed finite, how fast its links moved, how deep it sank into the pad, and
// where its line crosses the pad's top at the end against the plan's eight holes.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/paths.h"
#include "pipeline/pipeline.h"
#include "simulation/verifier.h"
#include "tasks/goals.h"

namespace nr {
namespace {

constexpr int kSegments = 25;
constexpr double kThreadLengthM = 0.10;
constexpr double kThreadRadiusM = 0.00015;  // 3-0: 0.3 mm across

struct ChainModel {
  double segment_mass_kg;
  double armature;
  bool touches_pad;
  const char* label;
};

// The suture scene with the chain inserted into the needle's body after its free joint: body k
// a capsule from its origin (a ball joint) along its x to the next, the first at the needle's
// tail (needle frame (R, 0, 0)), pointing out along the needle's x. Contype 2 meets only the
// pad's conaffinity (2): the chain touches the pad, never the instruments or the needle.
std::string chainedScene(const ChainModel& c) {
  std::ifstream in(sutureScenePath());
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string anchor = "<joint name=\"needle_free\"";
  const size_t at = xml.find("/>", xml.find(anchor));
  if (xml.find(anchor) == std::string::npos || at == std::string::npos)
    throw std::runtime_error(sutureScenePath() + ": no needle_free joint to hang the chain from");
  const double seg = kThreadLengthM / kSegments;
  std::ostringstream chain;
  chain.precision(9);
  std::string close;
  for (int k = 0; k < kSegments; ++k) {
    chain << "<body name=\"thread_" << k << "\" pos=\"" << (k == 0 ? 0.012 : seg) << " 0 0\">"
          << "<joint name=\"thread_" << k << "\" type=\"ball\" armature=\"" << c.armature
          << "\" damping=\"1e-6\"/>"
          << "<geom type=\"capsule\" size=\"" << kThreadRadiusM << "\" fromto=\"0 0 0 " << seg
          << " 0 0\" mass=\"" << c.segment_mass_kg << "\" contype=\"" << (c.touches_pad ? 2 : 0)
          << "\" conaffinity=\"0\" group=\"1\" rgba=\"0.5 0.2 0.8 1\"/>";
    close += "</body>";
  }
  xml.insert(at + 2, chain.str() + close);
  return xml;
}

// Writes `xml` to a file of its own and loads it as a scene.
std::shared_ptr<const SceneModel> loadScene(const std::string& xml) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("nr_bench_thread_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "suture_pad_chain.xml";
  std::ofstream(file) << xml;
  std::shared_ptr<const SceneModel> scene = SceneModel::load(file.string());
  std::filesystem::remove_all(dir);
  return scene;
}

struct SutureExample {
  std::shared_ptr<const SceneModel> scene = SceneModel::load(sutureScenePath());
  World world{scene, GraspSet::paper()};
  Plan plan;
  std::vector<Eigen::Vector3d> holes;  // entry, exit, throw by throw
  SutureExample() {
    Pipeline pipeline(world, PlannerConfig::defaults(), false);
    pipeline.setThread(ThreadSettings{});
    const PipelineRun r = pipeline.run(
        readProblem(dataDir() + "/scenes/problems/running_suture_example.json"), "suture");
    if (!r.plan) throw std::runtime_error("the running suture example did not plan");
    plan = *r.plan;
    for (const Motion& m : plan.motions)
      if (m.type == Motion::Type::kDrive)
        holes.insert(holes.end(), {m.stitch.entry, m.stitch.exit});
  }
};

// What the chain does over the run: read every step, judged by the benchmark, not the verifier.
class ChainWatch : public Monitor {
 public:
  explicit ChainWatch(const std::vector<Eigen::Vector3d>& holes) : holes_(holes) {}
  void start(const StepView& v) override {
    first_ = mj_name2id(v.m, mjOBJ_BODY, "thread_0");
    pad_ = v.scene.tissuePad();
  }
  void step(const StepView& v) override {
    if (first_ < 0 || !pad_) return;
    const std::vector<Eigen::Vector3d> x = points(v);
    for (const Eigen::Vector3d& p : x) {
      finite_ = finite_ && p.allFinite();
      const double h = pad_->height(p);
      if (pad_->onTop(p - h * pad_->normal)) deepest_ = std::min(deepest_, h);
    }
    if (last_.size() == x.size())
      for (size_t k = 0; k < x.size(); ++k)
        fastest_ = std::max(fastest_, (x[k] - last_[k]).norm() / v.m->opt.timestep);
    last_ = x;
  }
  void judge(Verdict&) const override {}
  bool finite() const { return finite_; }
  double fastest() const { return fastest_; }
  double sunkMm() const { return -deepest_ * 1000; }
  // How many of its points lie under the pad at the end: gone through the box.
  int underThePad() const {
    int n = 0;
    for (const Eigen::Vector3d& p : last_) {
      const double h = pad_->height(p);
      n += h < -2 * pad_->half_z && pad_->onTop(p - h * pad_->normal);
    }
    return n;
  }
  // The crossings of the pad's top at the end, and how many lie over 1 mm from every hole.
  std::pair<int, int> crossings() const {
    int all = 0, far = 0;
    for (size_t k = 0; k + 1 < last_.size(); ++k) {
      const double ha = pad_->height(last_[k]), hb = pad_->height(last_[k + 1]);
      if ((ha < 0) == (hb < 0)) continue;
      const Eigen::Vector3d c = last_[k] + (last_[k + 1] - last_[k]) * (ha / (ha - hb));
      if (!pad_->onTop(c)) continue;
      ++all;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& h : holes_) nearest = std::min(nearest, (h - c).norm());
      if (nearest > 0.001) ++far;
    }
    return {all, far};
  }

 private:
  // The tail, then each link's far end.
  std::vector<Eigen::Vector3d> points(const StepView& v) const {
    std::vector<Eigen::Vector3d> out;
    for (int k = 0; k < kSegments; ++k) {
      const int b = first_ + k;
      const Eigen::Map<const Eigen::Vector3d> o(v.d->xpos + 3 * b);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(v.d->xmat + 9 * b);
      if (k == 0) out.push_back(o);
      out.push_back(o + r.col(0) * (kThreadLengthM / kSegments));
    }
    return out;
  }
  std::vector<Eigen::Vector3d> holes_;
  int first_ = -1;
  std::optional<TissuePad> pad_;
  bool finite_ = true;
  double fastest_ = 0, deepest_ = 0;  // the lowest height over the pad: 0 never below its top
  std::vector<Eigen::Vector3d> last_;
};

// Planned once for every benchmark of the file.
const SutureExample& example() {
  static const SutureExample made;
  return made;
}

void report(benchmark::State& state, const Verdict& v, double steps) {
  state.counters["step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["verified"] = v.verified;
  state.counters["needle_mm"] = v.max_needle_error_mm;
  state.counters["tracking_mm"] = v.max_tracking_error_mm;
}

// No thread (arg 0) or the project's (arg 1).
void BM_SutureExampleWithoutAChain(benchmark::State& state) {
  const SutureExample& example = nr::example();
  Executor executor(example.scene);
  for (auto _ : state) {
    ThreadMonitor thread(example.plan, ThreadSettings{});
    ExecutionOptions options;
    if (state.range(0) == 1) options.monitors.push_back(&thread);
    const Verdict v = executeAndVerify(executor, example.plan, example.plan.waypoints.back().held,
                                       example.world.grasps, options);
    report(state, v, v.sim_time_s / example.scene->model()->opt.timestep);
    if (state.range(0) != 1) continue;
    const ThreadReport r = thread.report();
    double worst = 0;  // the crossing farthest from its hole, mm
    for (const ThreadThrow& t : r.throws)
      worst = std::max({worst, t.entry_crossing_mm, t.exit_crossing_mm});
    state.counters["stretch_pct"] = r.max_stretch * 100;
    state.counters["worst_crossing_mm"] = worst;
  }
  state.SetLabel(state.range(0) == 1 ? "the rope beside MuJoCo" : "no thread");
}
BENCHMARK(BM_SutureExampleWithoutAChain)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// A chain of 25 bodies: 0.1 g links with armature, touching the pad (arg 0) or not (arg 1);
// links of a real thread's mass, 7 mg for the whole 100 mm (arg 2).
void BM_SutureExampleWithAChain(benchmark::State& state) {
  const SutureExample& example = nr::example();
  static const ChainModel kModels[] = {{1e-4, 1e-6, true, "chain, 0.1 g links, on the pad"},
                                       {1e-4, 1e-6, false, "chain, 0.1 g links, through the pad"},
                                       {2.8e-7, 0, true, "chain, a real thread's mass"}};
  const ChainModel& c = kModels[state.range(0)];
  const std::shared_ptr<const SceneModel> scene = loadScene(chainedScene(c));
  Executor executor(scene);
  for (auto _ : state) {
    ChainWatch watch(example.holes);
    ExecutionOptions options;
    options.monitors.push_back(&watch);
    const Verdict v = executeAndVerify(executor, example.plan, example.plan.waypoints.back().held,
                                       example.world.grasps, options);
    report(state, v, v.sim_time_s / scene->model()->opt.timestep);
    const auto [all, far] = watch.crossings();
    state.counters["finite"] = watch.finite();
    state.counters["fastest_m_s"] = watch.fastest();
    state.counters["sunk_mm"] = watch.sunkMm();
    state.counters["crossings"] = all;
    state.counters["off_holes"] = far;
    state.counters["under_pad"] = watch.underThePad();
    state.SetLabel(std::string(c.label) + (v.verified ? "" : "; " + v.failures.front()));
  }
}
BENCHMARK(BM_SutureExampleWithAChain)
    ->DenseRange(0, 2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace nr

BENCHMARK_MAIN();
