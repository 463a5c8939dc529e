// simulate-and-verify: plans a needle regrasp (or loads a plan), re-checks it against the
// problem, executes it in MuJoCo dynamics, verifies the run and renders key frames. Exit status:
// 0 verified, 1 executed but verification failed, 2 bad input, 3 no plan within the time limit,
// 4 internal error, 5 the system refused a write, 128 + the signal when stopped by one.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "core/input_error.h"
#include "core/run_errors.h"
#include "io/atomic_file.h"
#include "io/paths.h"
#include "io/plan_file.h"
#include "io/report_file.h"
#include "io/run_folder.h"
#include "noise_options.h"
#include "path_check.h"
#include "pipeline/pipeline.h"
#include "pipeline/run_signals.h"
#include "rendering/contact_sheet.h"
#include "rendering/execution_video.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/video_encoder.h"
#include "tasks/goals.h"

namespace fs = std::filesystem;
using namespace nr;

namespace {

struct Options {
  std::string problem_path = defaultProblemPath(), plan_path, out = "out";
  bool problem_given = false;
  std::optional<unsigned> seed;
  std::optional<double> time_limit;
  bool no_render = false;
  int planner_threads = 1;
  std::string video_path, video_camera = "endoscope", size_text = "640x480";
  bool video = false;
  double video_speed = 1;
  int width = 640, height = 480;
  NoiseFlags noise;
  NoiseSettings noise_settings;
  bool thread = false, thread_given = false;  // not given: by the goal (Pipeline)
  bool thread_length_given = false;
  double thread_length = ThreadSettings{}.length_m;
};

// "640x480": both even (H.264 halves the colour planes), neither zero; the renderer then
// says whether its off-screen buffer can hold it.
std::pair<int, int> parseSize(const std::string& text) {
  // Digits, 'x', digits: at most five digits a side, so nothing overflows on the way.
  const size_t x = text.find('x');
  auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 5 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (x == std::string::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1)))
    throw InputError("--size", "",
                     "must be WIDTHxHEIGHT in pixels, like 640x480, not \"" + text + "\"");
  const int w = std::stoi(text.substr(0, x)), h = std::stoi(text.substr(x + 1));
  if (w <= 0 || h <= 0)
    throw InputError("--size", "", "width and height must be positive, not " + text);
  if (w % 2 || h % 2)
    throw InputError(
        "--size", "",
        "width and height must be even (H.264 stores colour at half size), not " + text);
  if (w > OffscreenRenderer::kMaxSide || h > OffscreenRenderer::kMaxSide)
    throw InputError("--size", "",
                     text + " is past the off-screen buffer (at most " +
                         std::to_string(OffscreenRenderer::kMaxSide) + " a side)");
  return {w, h};
}

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--problem", o.problem_path, "problem file (JSON)")
      ->capture_default_str()
      ->check(namesAPath());
  app.add_option("--plan", o.plan_path,
                 "skip planning: check this plan file (against --problem when given), execute "
                 "and verify it")
      ->check(namesAPath());
  app.add_option("--out", o.out,
                 "folder for plan.json, report.json and frames/, replaced whole when the run ends")
      ->capture_default_str()
      ->check(namesAPath());
  app.add_option("--seed", o.seed, "override the problem's seed");
  app.add_option("--time-limit", o.time_limit,
                 "override the problem's time limit (s, in (0, 86400])");
  app.add_flag("--no-render", o.no_render, "skip the PNG key frames");
  app.add_option("--planner-threads", o.planner_threads,
                 "threads on one solve, each drawing its own samples into one pair of RRT-Connect "
                 "trees; the first to connect them wins (one thread is deterministic given the "
                 "seed)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--video", o.video_path,
                 "also film the whole execution as an H.264 MP4 (30 fps, captioned; needs ffmpeg)");
  app.add_option("--video-camera", o.video_camera,
                 "camera of the video: endoscope, closeup (the endoscope zoomed in on the needle) "
                 "or overview")
      ->capture_default_str();
  app.add_option("--video-speed", o.video_speed, "playback speed of the video (2: twice real time)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--size", o.size_text, "size of the frames and the video, WIDTHxHEIGHT")
      ->capture_default_str();
  app.add_flag("--thread,!--no-thread", o.thread,
               "simulate the suture thread from the needle's tail through every hole, drawn "
               "violet, and verify it (scenes with a tissue pad; on by default for stitch and "
               "suture goals, off otherwise)");
  app.add_option("--thread-length", o.thread_length, "the thread's length in m, with the thread")
      ->capture_default_str();
  addNoiseOptions(app, o.noise);
  app.footer(
      "Exit status: 0 verified, 1 executed but not verified, 2 bad input, 3 no plan within the "
      "time limit, 4 internal error, 5 the system refused a write (a full disk, a read-only "
      "folder), 129, 130 or 143 stopped by SIGHUP, SIGINT or SIGTERM (the previous outputs are "
      "kept).\nShipped scenes and problems: " +
      dataDir());
}

// Everything about the flags alone that can be refused is refused here, before any file is read.
void checkOptions(const CLI::App& app, Options& o) {
  o.problem_given = app.count("--problem") > 0;
  o.video = app.count("--video") > 0;
  std::tie(o.width, o.height) = parseSize(o.size_text);
  o.noise_settings = noiseSettings(o.noise);
  if (o.time_limit && !validTimeLimit(*o.time_limit))
    throw InputError("--time-limit", "", kTimeLimitRule);
  o.thread_given = app.count("--thread") > 0;
  o.thread_length_given = app.count("--thread-length") > 0;
  if (o.thread_length_given) {
    if (o.thread_given && !o.thread)
      throw InputError("--thread-length", "", "does not apply with --no-thread");
    if (!(o.thread_length >= 0.02 && o.thread_length <= 1))
      throw InputError("--thread-length", "", "must be a length in [0.02, 1] m");
  }
  if (!o.video) {
    for (const char* f : {"--video-camera", "--video-speed"})
      if (app.count(f) > 0) throw InputError(f, "", "only applies with --video FILE.mp4");
    return;
  }
  if (o.video_path.empty()) throw InputError("--video", "", "must name an .mp4 file, not \"\"");
  if (!std::isfinite(o.video_speed))
    throw InputError("--video-speed", "", "must be a number in [0.01, 100]");
  const std::string why = VideoEncoder::unavailable();
  if (!why.empty()) throw InputError("--video", "", "cannot make a video: " + why);
  if (fs::path(o.video_path).extension() != ".mp4")
    throw InputError(o.video_path, "--video", "must name an .mp4 file");
}

// Plans name their scene relative to the project (as "scenes/dual_psm_needle.xml") when it is a
// shipped one, else by absolute path; a relative name is also tried against the plan's folder.
std::string sceneNameForPlan(const std::string& scene) {
  const fs::path abs = fs::absolute(scene).lexically_normal();
  const fs::path rel = abs.lexically_relative(fs::path(dataDir()).lexically_normal());
  if (!rel.empty() && *rel.begin() != "..") return rel.string();
  return abs.string();
}

std::string sceneOfPlan(const std::string& plan_file, const std::string& scene) {
  fs::path p(scene);
  if (p.is_absolute()) return p.string();
  const fs::path beside = (fs::path(plan_file).parent_path() / p).lexically_normal();
  if (fs::exists(beside)) return beside.string();
  return (fs::path(dataDir()) / p).lexically_normal().string();
}

// The files a run reads: its problem (unless a plan is replayed alone), its plan, its scene.
struct Inputs {
  std::optional<Problem> problem;
  std::optional<Plan> plan;
  std::string scene_path;
  std::shared_ptr<const SceneModel> scene;
};

Inputs loadInputs(const Options& o) {
  Inputs in;
  if (o.plan_path.empty() || o.problem_given) {
    in.problem = readProblem(o.problem_path);
    if (o.seed) in.problem->seed = *o.seed;
    if (o.time_limit) in.problem->time_limit_s = *o.time_limit;
  }
  in.scene_path = in.problem ? in.problem->scene : defaultScenePath();
  if (!o.plan_path.empty()) {
    in.plan = loadPlan(o.plan_path, GraspSet::paper().size());
    if (!in.problem && !in.plan->scene.empty())
      in.scene_path = sceneOfPlan(o.plan_path, in.plan->scene);
  }
  try {
    in.scene = SceneModel::load(in.scene_path);
  } catch (const InputError& e) {
    // Name the file that pointed at the scene as well as the scene's own fault.
    throw InputError(in.problem ? in.problem->file : o.plan_path, "scene", e.what());
  }
  return in;
}

// The thread, when neither --thread nor --no-thread says, as the goal (or the plan) has it.
void resolveThread(Options& o, const Inputs& in) {
  if (!o.thread_given)
    o.thread = Pipeline::threadedByDefault(in.problem ? &*in.problem : nullptr,
                                           in.plan ? &*in.plan : nullptr);
  if (o.thread_length_given && !o.thread)
    throw InputError("--thread-length", "",
                     "applies only with the thread (on by default for stitch and suture goals; "
                     "--thread for others)");
}

// Where the video goes: inside the run's folder it is one of the run's files, written into the
// staged folder and committed with it; elsewhere it is renamed into place after the folder.
struct VideoTarget {
  std::string path;                   // where the encoder writes it
  std::string run_file;               // its name in the run's folder; "" when it lies outside
  std::shared_ptr<MadeFolders> made;  // outside: the folders made for it, kept once it is there
};

VideoTarget placeVideo(const Options& o, const RunFolder& run) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(o.video_path), ec);
  if (ec) abs = fs::absolute(o.video_path).lexically_normal();
  const fs::path rel = abs.lexically_relative(run.target());
  if (!rel.empty() && *rel.begin() != ".." && rel != ".") {
    const std::string first = rel.begin()->string();
    if (first == "plan.json" || first == "report.json" || first == "frames")
      throw InputError(o.video_path, "--video", "is one of the run's own files in --out");
    const fs::path staged = run.staging() / rel;
    fs::create_directories(staged.parent_path(), ec);
    return VideoTarget{staged.string(), rel.string(), nullptr};
  }
  // A fresh clone has no out/ yet: the folder is made, and proved writable without a file of
  // the user's being touched.
  const std::string folder = abs.parent_path().string();
  auto made = std::make_shared<MadeFolders>(folder);
  std::string why = unwritableFolderProblem(folder);
  if (!why.empty()) throw InputError(o.video_path, "--video", "the folder " + folder + " " + why);
  why = replaceableProblem(fs::absolute(o.video_path).lexically_normal().string());
  if (!why.empty()) throw InputError(o.video_path, "--video", why);
  return VideoTarget{abs.string(), "", std::move(made)};
}

// "002_handoff" -> "002 handoff"
std::string eventName(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (c == '_') c = ' ';
  return s;
}

// What a run writes, all of it into its staged folder (RunFolder) until commit(): the plan, the
// key frames and their contact sheet, the report, and the video.
class RunOutputs {
 public:
  RunOutputs(const Options& o, const Inputs& in)
      : o_(o), folder_(o.out, "--out"), world_(in.scene, GraspSet::paper()) {
    if (o.video && mj_name2id(in.scene->model(), mjOBJ_CAMERA, o.video_camera.c_str()) < 0)
      throw InputError("--video-camera", "",
                       "the scene has no camera named \"" + o.video_camera +
                           "\" (endoscope, closeup, overview)");
    if (o.video) video_target_ = placeVideo(o, folder_);
    if (!o.no_render) fs::create_directories(folder_.staging() / "frames");
    makeRenderers(in.scene);
  }
  const World& world() const { return world_; }
  const RunFolder& folder() const { return folder_; }
  PipelineHooks hooks();
  void writePlan(const Plan& plan);
  // Writes the report (listing every file of the run), finishes the video, and commits.
  void finish(Report& report);

 private:
  void makeRenderers(const std::shared_ptr<const SceneModel>& scene);
  void frame(const std::string& label, const mjData* d);
  std::string staged(const std::string& rel) const { return (folder_.staging() / rel).string(); }
  const Options& o_;
  RunFolder folder_;
  World world_;
  VideoTarget video_target_;
  std::unique_ptr<OffscreenRenderer> renderer_, cell_renderer_;
  std::unique_ptr<VideoEncoder> encoder_;
  std::unique_ptr<ExecutionVideo> video_;
  std::vector<std::string> frames_, files_;
  std::vector<Image> sheet_cells_;
};

void RunOutputs::makeRenderers(const std::shared_ptr<const SceneModel>& scene) {
  // Made before planning: a size the off-screen buffer cannot hold is bad input, refused before
  // any work.
  try {
    if (!o_.no_render || o_.video)
      renderer_ = std::make_unique<OffscreenRenderer>(scene, o_.width, o_.height, Edges::kSmoothed);
    // The contact sheet's cells: half size, captioned at a size that reads there.
    if (!o_.no_render)
      cell_renderer_ =
          std::make_unique<OffscreenRenderer>(scene, o_.width / 2, o_.height / 2, Edges::kSmoothed);
  } catch (const std::invalid_argument& e) {
    throw InputError("--size", "", e.what());
  }
}

void RunOutputs::frame(const std::string& label, const mjData* d) {
  for (const char* cam : kFrameCameras) {
    const std::string rel = "frames/" + label + "_" + cam + ".png";
    writePng(staged(rel), renderer_->render(d, cam));
    frames_.push_back(rel);
  }
  char caption[96];
  std::snprintf(caption, sizeof(caption), "%s   t %.2f s", eventName(label).c_str(), d->time);
  sheet_cells_.push_back(cell_renderer_->render(d, "endoscope", caption));
}

PipelineHooks RunOutputs::hooks() {
  PipelineHooks h;
  if (!o_.no_render)
    h.frames = [this](const std::string& label, const mjData* d) { frame(label, d); };
  if (o_.video)
    h.steps = [this](const mjData* d, const TrajectorySample& planned) {
      video_->step(d, planned);
    };
  h.planned = [this](const Plan& plan) { writePlan(plan); };
  h.thread = [this](const std::vector<Eigen::Vector3d>& points) {
    for (OffscreenRenderer* r : {renderer_.get(), cell_renderer_.get()})
      if (r) r->setThread(points);
  };
  return h;
}

void RunOutputs::writePlan(const Plan& plan) {
  savePlan(staged("plan.json"), plan);
  for (OffscreenRenderer* r : {renderer_.get(), cell_renderer_.get()})
    if (r) r->setMarks(tissueHoles(plan));
  files_.push_back("plan.json");
  std::cerr << "plan: " << plan.handoffs << " handoffs (Table I needs " << plan.handoffs_needed
            << "), " << plan.motions.size() << " motions, planned in " << plan.planning_time_s
            << " s\n";
  std::cerr << "re-checking and executing in MuJoCo...\n";
  if (!o_.video) return;
  encoder_ = std::make_unique<VideoEncoder>(video_target_.path, o_.width, o_.height, kVideoFps);
  video_ = std::make_unique<ExecutionVideo>(plan, *renderer_, *encoder_, o_.video_camera,
                                            o_.video_speed, kVideoFps);
}

void RunOutputs::finish(Report& report) {
  if (!sheet_cells_.empty()) {
    writePng(staged("frames/contact_sheet.png"), contactSheet(sheet_cells_, 4));
    frames_.push_back("frames/contact_sheet.png");
  }
  if (encoder_) {
    if (video_->failure()) std::rethrow_exception(video_->failure());
    encoder_->close();
    if (!video_target_.run_file.empty()) {
      encoder_->commit();
      files_.push_back(video_target_.run_file);
    }
  }
  report.frames = frames_;
  report.files = files_;
  report.files.insert(report.files.end(), frames_.begin(), frames_.end());
  report.files.push_back("report.json");
  saveReport(staged("report.json"), report);
  // A stop that came while the outputs were written keeps the previous ones, as any stop does.
  if (stopRequested()) throw Interrupted();
  // Asked before the folder is put in place: what the video would replace is refused whole.
  if (encoder_ && video_target_.run_file.empty()) {
    const std::string why = replaceableProblem(video_target_.path);
    if (!why.empty()) throw InputError(o_.video_path, "--video", why);
  }
  folder_.commit();
  if (encoder_ && video_target_.run_file.empty()) {
    encoder_->commit();
    video_target_.made->keep();
  }
  if (encoder_)
    std::cerr << "wrote " << o_.video_path << ": " << encoder_->frames() << " frames at "
              << kVideoFps << " fps, " << encoder_->frames() / kVideoFps << " s\n";
}

void printVerdict(const Verdict& v) {
  std::cerr << "simulated " << v.sim_time_s << " s: tracking error " << v.max_tracking_error_mm
            << " mm, needle error " << v.max_needle_error_mm << " mm / " << v.max_needle_error_deg
            << " deg, final grasp error " << v.final_grasp_error_mm << " mm / "
            << v.final_grasp_error_deg << " deg\n";
}

PipelineRun runPipeline(const Options& o, const Inputs& in, RunOutputs& outputs) {
  PlannerConfig config = PlannerConfig::defaults();
  config.planner_threads = o.planner_threads;
  Pipeline pipeline(outputs.world(), config);
  NoiseSettings noise = o.noise_settings;
  // A given plan's draws come from the problem's seed, as a planned run's do.
  if (in.plan && in.problem && !noise.seed) noise.seed = in.problem->seed;
  pipeline.setNoise(noise);
  if (o.thread) {
    ThreadSettings thread;
    thread.length_m = o.thread_length;
    pipeline.setThread(thread);
  }
  PipelineHooks hooks = outputs.hooks();
  if (in.plan)
    return pipeline.replay(*in.plan, in.problem ? &*in.problem : nullptr, hooks, &stopRequested());
  // Said once the problem is accepted: a refused one never reads "planning".
  hooks.validated = [](const Problem& p) {
    std::cerr << "planning (seed " << p.seed << ", limit " << p.time_limit_s << " s)...\n";
  };
  return pipeline.run(*in.problem, sceneNameForPlan(in.scene_path), hooks, &stopRequested());
}

int runAndReport(const Options& o, const Inputs& in, RunOutputs& outputs) {
  const PipelineRun run = runPipeline(o, in, outputs);
  Report report = run.report();
  run.task->describe(run, std::cerr);
  if (!run.plan)
    report.failures.push_back("no plan found within " + std::to_string(in.problem->time_limit_s) +
                              " s");
  outputs.finish(report);
  if (!run.plan) {
    std::cerr << "no plan found within the time limit\n";
    return kExitNoPlan;
  }
  printVerdict(*run.verdict);
  if (!report.failures.empty()) {
    std::cerr << "NOT VERIFIED:\n";
    for (const std::string& f : report.failures) std::cerr << "  - " << f << "\n";
    return kExitNotVerified;
  }
  std::cerr << "verified; wrote " << o.out << "/: plan.json, report.json"
            << (!o.no_render ? " and " + std::to_string(report.frames.size()) + " frames" : "")
            << "\n";
  return kExitVerified;
}

int run(int argc, char** argv) {
  CLI::App app{
      "Plan a dual-arm needle regrasp, execute it in MuJoCo, verify it, render key frames."};
  Options o;
  addOptions(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  checkOptions(app, o);
  const Inputs in = loadInputs(o);
  resolveThread(o, in);
  RunOutputs outputs(o, in);
  try {
    return runAndReport(o, in, outputs);
  } catch (const EnvironmentError& e) {
    // A file of the run failed to be written in the staged folder: name it where the user
    // asked for it.
    throw EnvironmentError(outputs.folder().asTarget(e.what()));
  }
}

}  // namespace

int main(int argc, char** argv) { return toolMain(argc, argv, run); }
