// The module's verbs: plan, execute, run (both, as simulate-and-verify does), render, and the
// problem generator. Each releases the GIL while it plans, executes or renders.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/paths.h"
#include "pipeline/pipeline.h"
#include "python/py_interrupt.h"
#include "python/py_values.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/stereo_camera.h"
#include "scene/scene_query.h"
#include "simulation/grasp_noise.h"
#include "tasks/task_bench.h"
#include "tasks/tasks.h"
#include "thread/suture_thread.h"
#include "world/problem_states.h"

namespace nr::py {

namespace {

using SceneArg = std::shared_ptr<Scene>;
using Size = std::pair<int, int>;

// The problem's scene unless one is given (loading a scene costs more than a solve).
SceneArg sceneOf(const SceneArg& given, const std::string& path) {
  return given ? given : Scene::load(path);
}

Problem withOverrides(Problem p, std::optional<unsigned> seed, std::optional<double> time_limit) {
  if (seed) p.seed = *seed;
  if (time_limit) {
    if (!validTimeLimit(*time_limit)) throw InputError("plan", "time_limit", kTimeLimitRule);
    p.time_limit_s = *time_limit;
  }
  return p;
}

PlannerConfig configWith(int threads) {
  if (threads < 1 || threads > 64) throw InputError("plan", "threads", "must be in [1, 64]");
  PlannerConfig c = PlannerConfig::defaults();
  c.planner_threads = threads;
  return c;
}

// What execution records and draws: the trace at `rate`, optionally a picture per trace
// sample, and optionally the key frames of the frame cameras (named as the tool's files).
struct Recording {
  double rate = 10;
  std::optional<Size> images;
  std::string camera = "endoscope";
  bool frames = false;
  Size size{640, 480};
};

// `call`: the Python function whose argument `field` gave the size, named in the error.
std::unique_ptr<OffscreenRenderer> renderer(const Scene& scene, Size size, const char* call,
                                            const char* field, Edges edges) {
  try {
    return std::make_unique<OffscreenRenderer>(scene.model, size.first, size.second, edges);
  } catch (const std::invalid_argument& e) {
    throw InputError(call, field, e.what());
  }
}

// The cameras a recording's `camera` names: "stereo" is the endoscope's pair.
std::vector<const char*> camerasOf(const std::string& camera) {
  if (camera == "stereo") return {kLeftCamera, kRightCamera};
  return {camera.c_str()};
}

// Executes through `body` (a pipeline run or replay) with the recording's watchers and hooks.
template <class Body>
std::shared_ptr<RunReport> recorded(const Scene& scene, const Recording& rec, const Body& body) {
  auto out = std::make_shared<RunReport>();
  std::unique_ptr<OffscreenRenderer> sampler, framer;
  // A learner's observations are what a camera measures; key frames are for people.
  if (rec.images) sampler = renderer(scene, *rec.images, "execute", "images", Edges::kExact);
  if (rec.frames) framer = renderer(scene, rec.size, "execute", "size", Edges::kSmoothed);
  for (const char* cam : camerasOf(rec.camera))
    out->trace_images.emplace_back(cam, std::vector<Image>{});
  // The thread as its last step left it (shown before the watchers, the trace among them).
  std::vector<Eigen::Vector3d> thread;
  bool threaded = false;
  TraceRecorder trace(rec.rate, [&](const mjData* d) {
    out->trace_thread.push_back(resampledLine(thread, kTraceThreadSegments));
    if (!sampler) return;
    for (auto& [cam, pictures] : out->trace_images) pictures.push_back(sampler->render(d, cam));
  });
  PipelineHooks hooks;
  hooks.watchers.push_back(&trace);
  hooks.thread = [&](const std::vector<Eigen::Vector3d>& points) {
    thread = points;
    threaded = true;
    for (OffscreenRenderer* r : {framer.get(), sampler.get()})
      if (r) r->setThread(points);
  };
  if (framer) {
    hooks.planned = [&](const Plan& plan) { framer->setMarks(tissueHoles(plan)); };
    hooks.frames = [&](const std::string& label, const mjData* d) {
      for (const char* cam : kFrameCameras) out->frames[label + "_" + cam] = framer->render(d, cam);
    };
  }
  const PipelineRun run = body(hooks);
  out->report = run.report();
  out->verified = run.verified();
  out->trace = trace.samples();
  if (!threaded) out->trace_thread.clear();
  // Before its first step (the trace's first sample) the thread lies as after it.
  const auto first = std::find_if(out->trace_thread.begin(), out->trace_thread.end(),
                                  [](const auto& points) { return !points.empty(); });
  for (auto it = out->trace_thread.begin(); it != first && first != out->trace_thread.end(); ++it)
    *it = *first;
  return out;
}

// The noise arguments as the tools' flags take them; InputError naming the argument.
NoiseSettings noiseOf(std::optional<std::pair<double, double>> grasp_noise,
                      std::optional<std::string> observer, std::optional<Size> camera_size,
                      std::optional<double> camera_noise, std::optional<unsigned> noise_seed,
                      bool open_loop) {
  NoiseFlags f;
  if (grasp_noise)
    f.grasp_noise = std::to_string(grasp_noise->first) + "," + std::to_string(grasp_noise->second);
  f.observer = std::move(observer);
  if (camera_size)
    f.camera_size = std::to_string(camera_size->first) + "x" + std::to_string(camera_size->second);
  f.camera_noise = camera_noise;
  f.seed = noise_seed;
  f.open_loop = open_loop;
  try {
    return noiseSettings(f);
  } catch (const InputError& e) {
    // The flags' names as the arguments': --grasp-noise is grasp_noise.
    std::string why = e.what();
    const size_t colon = why.find(':');
    std::string name = why.substr(0, colon);
    if (name.rfind("--", 0) == 0) name = name.substr(2);
    std::replace(name.begin(), name.end(), '-', '_');
    throw InputError("execute", name, why.substr(colon == std::string::npos ? 0 : colon + 2));
  }
}

// A leased pipeline executes under `noise` for one call, and as before after it.
class NoiseFor {
 public:
  NoiseFor(Pipeline& p, const std::optional<NoiseSettings>& noise) : p_(p) {
    if (noise) p_.setNoise(*noise);
  }
  ~NoiseFor() { p_.setNoise(NoiseSettings{}); }
  NoiseFor(const NoiseFor&) = delete;
  NoiseFor& operator=(const NoiseFor&) = delete;

 private:
  Pipeline& p_;
};

// What Python asks of the thread: on, off, or (none) as the goal has it; and its length (none:
// the default), which applies only with the thread.
struct ThreadArg {
  std::optional<bool> on;
  std::optional<double> length_m;
};

// A leased pipeline runs with the thread for one call (Pipeline::threadedByDefault when `arg`
// does not say), and without it after.
class ThreadFor {
 public:
  ThreadFor(Pipeline& p, const ThreadArg& arg, const Problem* problem, const Plan* plan) : p_(p) {
    const bool on = arg.on.value_or(Pipeline::threadedByDefault(problem, plan));
    if (arg.length_m && !on)
      throw InputError("execute", "thread_length",
                       "applies only with the thread (on by default for stitch and suture "
                       "goals; thread=True for others)");
    if (!on) return;
    ThreadSettings t;
    t.length_m = arg.length_m.value_or(t.length_m);
    if (!(t.length_m >= 0.02 && t.length_m <= 1))
      throw InputError("execute", "thread_length", "must be a length in [0.02, 1] m");
    p_.setThread(t);
  }
  ~ThreadFor() { p_.setThread(std::nullopt); }
  ThreadFor(const ThreadFor&) = delete;
  ThreadFor& operator=(const ThreadFor&) = delete;

 private:
  Pipeline& p_;
};

void checkCamera(const Scene& scene, const std::string& camera) {
  for (const char* cam : camerasOf(camera))
    if (mj_name2id(scene.model->model(), mjOBJ_CAMERA, cam) < 0)
      throw InputError("execute", "camera",
                       "the scene has no camera named \"" + std::string(cam) +
                           "\" (endoscope, closeup, overview, stereo)");
}

Plan planProblem(const Problem& problem, std::optional<unsigned> seed,
                 std::optional<double> time_limit, int threads, const SceneArg& given,
                 std::optional<bool> thread, std::optional<double> thread_length) {
  const Problem p = withOverrides(problem, seed, time_limit);
  const PlannerConfig config = configWith(threads);
  const SigintStop ctrl_c;
  pyb::gil_scoped_release release;
  const SceneArg scene = sceneOf(given, p.scene);
  const Scene::Lease pipeline(*scene, config, /*execute=*/false);
  const ThreadFor with(*pipeline, ThreadArg{thread, thread_length}, &p, nullptr);
  PipelineRun r = pipeline->run(p, p.scene, {}, ctrl_c.stop());
  if (ctrl_c.stop() && ctrl_c.stop()->load()) throw Interrupted();
  if (!r.plan)
    throw NoPlan("no plan within the time limit (" + std::to_string(p.time_limit_s) + " s)");
  return *r.plan;
}

std::shared_ptr<RunReport> executePlan(const std::optional<Problem>& problem, const Plan& plan,
                                       const Recording& rec, const SceneArg& given,
                                       const std::optional<NoiseSettings>& noise,
                                       std::optional<bool> thread,
                                       std::optional<double> thread_length) {
  const SigintStop ctrl_c;
  pyb::gil_scoped_release release;
  const SceneArg scene = sceneOf(given, problem ? problem->scene : plan.scene);
  checkCamera(*scene, rec.camera);
  const Scene::Lease pipeline(*scene, PlannerConfig::defaults(), /*execute=*/true);
  const NoiseFor under(*pipeline, noise);
  const ThreadFor with(*pipeline, ThreadArg{thread, thread_length}, problem ? &*problem : nullptr,
                       &plan);
  return recorded(*scene, rec, [&](const PipelineHooks& h) {
    return pipeline->replay(plan, problem ? &*problem : nullptr, h, ctrl_c.stop());
  });
}

std::shared_ptr<RunReport> runProblem(const Problem& problem, std::optional<unsigned> seed,
                                      std::optional<double> time_limit, int threads,
                                      const Recording& rec, const SceneArg& given,
                                      const std::optional<NoiseSettings>& noise,
                                      std::optional<bool> thread,
                                      std::optional<double> thread_length) {
  const Problem p = withOverrides(problem, seed, time_limit);
  const PlannerConfig config = configWith(threads);
  std::shared_ptr<RunReport> out;
  const SigintStop ctrl_c;
  {
    pyb::gil_scoped_release release;
    const SceneArg scene = sceneOf(given, p.scene);
    checkCamera(*scene, rec.camera);
    const Scene::Lease pipeline(*scene, config, /*execute=*/true);
    const NoiseFor under(*pipeline, noise);
    const ThreadFor with(*pipeline, ThreadArg{thread, thread_length}, &p, nullptr);
    out = recorded(*scene, rec, [&](const PipelineHooks& h) {
      return pipeline->run(p, p.scene, h, ctrl_c.stop());
    });
  }
  // A stop while planning ends the solve without a plan: it is Ctrl-C, not "no plan".
  if (ctrl_c.stop() && ctrl_c.stop()->load()) throw Interrupted();
  if (!out->report.solved) throw NoPlan("no plan within the time limit");
  return out;
}

Image renderState(const SceneArg& scene, const PyState& state, const std::string& camera,
                  Size size) {
  if (camera == "stereo")
    throw InputError("render", "camera", "one camera: render_stereo draws the stereo pair");
  checkCamera(*scene, camera);
  pyb::gil_scoped_release release;
  const OwnedData d = posedData(*scene, state);
  return renderer(*scene, size, "render", "size", Edges::kExact)->render(d.get(), camera);
}

// Problem i as regrasp-bench draws trial i of the case (and --stitch, --suture theirs): the
// task's own trials, as its benchmark has them.
std::vector<Problem> generateProblems(const SceneArg& scene, int handoffs, int n, unsigned seed,
                                      const std::string& kind, int throws, int first) {
  if (n < 0 || first < 0)
    throw InputError("generate_problems", n < 0 ? "n" : "first", "must not be negative");
  const Task& task = taskNamed(kind, "generate_problems", "kind");
  if (handoffs < 1 || handoffs > 3)
    throw InputError("generate_problems", "handoffs", "must be 1, 2 or 3");
  BenchOptions o;
  o.s.cases = {handoffs};
  o.s.throws = throws;
  o.s.trials = first + n;
  o.s.seed = seed;
  o.s.configs = {PlannerConfig::defaults()};
  task.bench(o)->check(o);
  pyb::gil_scoped_release release;
  const std::unique_ptr<TrialSet> trials = task.trials(*scene->world, o.s);
  std::vector<Problem> out;
  for (int i = first; i < first + n; ++i) {
    out.push_back(trials->trial(static_cast<size_t>(i)).problem);
    out.back().scene = scene->model->path();
  }
  return out;
}

}  // namespace

void bindRuns(pyb::module_& m) {
  using pyb::arg;
  pyb::class_<Recording>(m, "Recording", "What execute records: trace rate, pictures, frames")
      .def(pyb::init([](double rate, std::optional<Size> images, std::string camera, bool frames,
                        Size size) {
             if (!(rate > 0 && rate <= 1000))
               throw InputError("execute", "rate", "must be in (0, 1000] Hz");
             return Recording{rate, images, std::move(camera), frames, size};
           }),
           pyb::kw_only(), arg("rate") = 10.0, arg("images") = pyb::none(),
           arg("camera") = "endoscope", arg("frames") = false, arg("size") = Size{640, 480});
  m.def("_plan", &planProblem, arg("problem"), arg("seed"), arg("time_limit"), arg("threads"),
        arg("scene"), arg("thread"), arg("thread_length"));
  pyb::class_<NoiseSettings>(m, "_Noise", "Grasp noise and who observes it, as the flags say");
  m.def("_noise", &noiseOf, arg("grasp_noise"), arg("observer"), arg("camera_size"),
        arg("camera_noise"), arg("noise_seed"), arg("open_loop"));
  m.def("_execute", &executePlan, arg("problem"), arg("plan"), arg("recording"), arg("scene"),
        arg("noise"), arg("thread"), arg("thread_length"));
  m.def("_run", &runProblem, arg("problem"), arg("seed"), arg("time_limit"), arg("threads"),
        arg("recording"), arg("scene"), arg("noise"), arg("thread"), arg("thread_length"));
  m.def(
      "_render",
      [](const SceneArg& scene, const PyState& state, const std::string& camera, Size size) {
        return imageArray(renderState(scene, state, camera, size));
      },
      arg("scene").none(false), arg("state"), arg("camera"), arg("size"));
  m.def("_generate_problems", &generateProblems, arg("scene").none(false), arg("handoffs"),
        arg("n"), arg("seed"), arg("kind"), arg("throws"), arg("first"));
  m.def("_data_dir", &dataDir);
  m.attr("_max_image_side") = OffscreenRenderer::kMaxSide;
}

}  // namespace nr::py
