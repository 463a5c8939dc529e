// simulate-and-verify: plans a needle regrasp (or loads a plan), re-checks it, executes it in
// MuJoCo dynamics, verifies the run and renders key frames. Exit status: 0 verified, 1 executed
// but verification failed, 2 bad input, 3 no plan within the time limit, 4 internal error.
#include <ompl/util/Console.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "core/input_error.h"
#include "io/atomic_file.h"
#include "io/paths.h"
#include "io/plan_file.h"
#include "io/problem_file.h"
#include "io/report_file.h"
#include "pipeline/pipeline.h"
#include "rendering/contact_sheet.h"
#include "rendering/execution_video.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/video_encoder.h"

namespace fs = std::filesystem;
using namespace nr;

namespace {

// Makes `dir` (and its parents) and proves it can hold a file: creating is not writing, and
// hours of work must not be lost to a folder that cannot take their result. `file` and `flag`
// name what asked for it in the message.
void makeWritableFolder(const fs::path& dir, const std::string& file, const std::string& flag) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw InputError(file, flag,
                     "the folder " + dir.string() + " cannot be made" +
                         (ec ? ": " + ec.message() : std::string()));
  const std::string probe = (dir / ".write_test").string();
  try {
    writeFileAtomically(probe, "");
  } catch (const std::exception&) {
    throw InputError(file, flag, "the folder " + dir.string() + " is not writable");
  }
  fs::remove(probe, ec);
}

// Plans name their scene relative to the project (as "scenes/dual_psm_needle.xml") when it is a
// shipped one, else by absolute path; a relative name is also tried against the plan's folder.
std::string sceneNameForPlan(const std::string& scene) {
  const fs::path abs = fs::absolute(scene).lexically_normal();
  const fs::path rel = abs.lexically_relative(fs::path(sourceDir()).lexically_normal());
  if (!rel.empty() && *rel.begin() != "..") return rel.string();
  return abs.string();
}

std::string sceneOfPlan(const std::string& plan_file, const std::string& scene) {
  fs::path p(scene);
  if (p.is_absolute()) return p.string();
  const fs::path beside = (fs::path(plan_file).parent_path() / p).lexically_normal();
  if (fs::exists(beside)) return beside.string();
  return (fs::path(sourceDir()) / p).lexically_normal().string();
}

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

// "002_handoff" -> "002 handoff"
std::string eventName(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (c == '_') c = ' ';
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{
      "Plan a dual-arm needle regrasp, execute it in MuJoCo, verify it, render key frames."};
  std::string problem_path = defaultProblemPath(), plan_path, out = "out";
  std::optional<unsigned> seed;
  std::optional<double> time_limit;
  bool no_render = false;
  app.add_option("--problem", problem_path, "problem file (JSON)")->capture_default_str();
  app.add_option("--plan", plan_path, "skip planning: execute and verify this plan file");
  app.add_option("--out", out, "directory for plan.json, report.json and frames/")
      ->capture_default_str();
  app.add_option("--seed", seed, "override the problem's seed");
  app.add_option("--time-limit", time_limit, "override the problem's time limit (s)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-render", no_render, "skip the PNG key frames");
  int planner_threads = 1;
  app.add_option("--planner-threads", planner_threads,
                 "threads on one solve, each drawing its own samples into one pair of RRT-Connect "
                 "trees; the first to connect them wins (one thread is deterministic given the "
                 "seed)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  std::string video_path, video_camera = "endoscope", size_text = "640x480";
  double video_speed = 1;
  app.add_option("--video", video_path,
                 "also film the whole execution as an H.264 MP4 (30 fps, captioned; needs ffmpeg)");
  app.add_option("--video-camera", video_camera, "camera of the video: endoscope or overview")
      ->capture_default_str();
  app.add_option("--video-speed", video_speed, "playback speed of the video (2: twice real time)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--size", size_text, "size of the frames and the video, WIDTHxHEIGHT")
      ->capture_default_str();
  app.footer(
      "Exit status: 0 verified, 1 executed but not verified, 2 bad input, 3 no plan within the "
      "time limit, 4 internal error.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  const bool problem_given = app.count("--problem") > 0;
  const auto [width, height] = parseSize(size_text);
  if (video_path.empty()) {
    for (const char* f : {"--video-camera", "--video-speed"})
      if (app.count(f) > 0) throw InputError(f, "", "only applies with --video FILE.mp4");
  } else {
    if (!std::isfinite(video_speed))
      throw InputError("--video-speed", "", "must be a number in [0.01, 100]");
    const std::string why = VideoEncoder::unavailable();
    if (!why.empty()) throw InputError("--video", "", "cannot make a video: " + why);
    if (fs::path(video_path).extension() != ".mp4")
      throw InputError(video_path, "--video", "must name an .mp4 file");
    // Its folder is made as --out's is (a fresh clone has no out/ yet).
    makeWritableFolder(fs::absolute(video_path).parent_path(), video_path, "--video");
    std::error_code ec;
    if (fs::exists(video_path, ec) && !fs::is_regular_file(video_path, ec))
      throw InputError(video_path, "--video", "names something that is not a file");
  }

  // Inputs first: everything that can be refused is refused before any work.
  std::optional<Problem> problem;
  if (!plan_path.empty() && !problem_given) {
    // Replaying a plan alone: the goal is its last waypoint.
  } else {
    problem = loadProblem(problem_path, GraspSet::paper().size());
    if (seed) problem->seed = *seed;
    if (time_limit) problem->time_limit_s = *time_limit;
  }
  std::optional<Plan> loaded;
  std::string scene_path = problem ? problem->scene : defaultScenePath();
  if (!plan_path.empty()) {
    loaded = loadPlan(plan_path, GraspSet::paper().size());
    if (!problem && !loaded->scene.empty()) scene_path = sceneOfPlan(plan_path, loaded->scene);
  }
  std::shared_ptr<const SceneModel> scene;
  try {
    scene = SceneModel::load(scene_path);
  } catch (const InputError& e) {
    // Name the file that pointed at the scene as well as the scene's own fault.
    throw InputError(problem ? problem->file : plan_path, "scene", e.what());
  }
  World world(scene, GraspSet::paper());
  if (!video_path.empty() && mj_name2id(scene->model(), mjOBJ_CAMERA, video_camera.c_str()) < 0)
    throw InputError(
        "--video-camera", "",
        "the scene has no camera named \"" + video_camera + "\" (endoscope, overview)");
  makeWritableFolder(out, out, "--out");
  if (!no_render) makeWritableFolder(fs::path(out) / "frames", out, "--out");

  // Every renderer is made before planning: a size the off-screen buffer cannot hold is bad
  // input, refused before any work.
  std::unique_ptr<OffscreenRenderer> renderer, cell_renderer;
  try {
    if (!no_render || !video_path.empty())
      renderer = std::make_unique<OffscreenRenderer>(scene, width, height);
    // The contact sheet's cells: half size, captioned at a size that reads there.
    if (!no_render)
      cell_renderer = std::make_unique<OffscreenRenderer>(scene, width / 2, height / 2);
  } catch (const std::invalid_argument& e) {
    throw InputError("--size", "", e.what());
  }
  std::vector<std::string> frames;
  std::vector<Image> sheet_cells;
  PipelineHooks hooks;
  if (!no_render) {
    hooks.frames = [&](const std::string& label, const mjData* d) {
      for (const char* cam : {"endoscope", "overview"}) {
        const std::string rel = "frames/" + label + "_" + cam + ".png";
        writePng((fs::path(out) / rel).string(), renderer->render(d, cam));
        frames.push_back(rel);
      }
      char caption[96];
      std::snprintf(caption, sizeof(caption), "%s   t %.2f s", eventName(label).c_str(), d->time);
      sheet_cells.push_back(cell_renderer->render(d, "endoscope", caption));
    };
  }
  std::unique_ptr<VideoEncoder> encoder;
  std::unique_ptr<ExecutionVideo> video;
  if (!video_path.empty()) {
    hooks.steps = [&](const mjData* d, const TrajectorySample& planned) {
      video->step(d, planned);
    };
  }
  hooks.planned = [&](const Plan& plan) {
    if (!loaded) savePlan((fs::path(out) / "plan.json").string(), plan);
    std::cerr << "plan: " << plan.handoffs << " handoffs (Table I needs " << plan.handoffs_needed
              << "), " << plan.motions.size() << " motions, planned in " << plan.planning_time_s
              << " s\n";
    std::cerr << "re-checking and executing in MuJoCo...\n";
    if (!video_path.empty()) {
      encoder = std::make_unique<VideoEncoder>(video_path, width, height, 30.0);
      video =
          std::make_unique<ExecutionVideo>(plan, *renderer, *encoder, video_camera, video_speed);
    }
  };

  PlannerConfig config = PlannerConfig::defaults();
  config.planner_threads = planner_threads;
  Pipeline pipeline(world, config);
  PipelineRun run;
  if (loaded) {
    if (loaded->waypoints.empty()) throw InputError(plan_path, "waypoints", "is empty");
    // A stitch's goal holder is the one its drive holds with: the plan's last waypoint.
    const HeldBy goal = problem && !problem->stitch ? HeldBy{problem->goal.arm, problem->goal.grasp}
                                                    : loaded->waypoints.back().held;
    hooks.planned(*loaded);
    run = pipeline.replay(*loaded, goal, hooks);
  } else {
    // Said once the problem is accepted: a refused one never reads "planning".
    hooks.validated = [](const Problem& p) {
      std::cerr << "planning (seed " << p.seed << ", limit " << p.time_limit_s << " s)...\n";
    };
    run = pipeline.run(*problem, sceneNameForPlan(scene_path), hooks);
  }
  if (!sheet_cells.empty()) {
    const std::string rel = "frames/contact_sheet.png";
    writePng((fs::path(out) / rel).string(), contactSheet(sheet_cells, 4));
    frames.push_back(rel);
  }
  Report report = run.report();
  report.frames = frames;
  if (report.stitch) {
    const StitchReport& st = *report.stitch;
    std::cerr << "stitch: PSM" << st.chosen.arm << " grasp " << st.chosen.grasp
              << " drives it (drive margin " << st.chosen.drive_margin << "; "
              << st.candidates_feasible << " of the holders allowed can)\n";
  }
  if (!run.plan) {
    report.failures.push_back("no plan found within " + std::to_string(problem->time_limit_s) +
                              " s");
    saveReport((fs::path(out) / "report.json").string(), report);
    std::cerr << "no plan found within the time limit\n";
    return kExitNoPlan;
  }
  saveReport((fs::path(out) / "report.json").string(), report);
  // The video last: an encoder that failed (a full disk, ffmpeg gone) loses nothing else.
  if (encoder) {
    if (!video->failure().empty())
      throw std::runtime_error("the video failed: " + video->failure());
    encoder->finish();
    std::cerr << "wrote " << video_path << ": " << encoder->frames() << " frames at 30 fps, "
              << encoder->frames() / 30.0 << " s\n";
  }

  const Verdict& verdict = *run.verdict;
  std::cerr << "simulated " << verdict.sim_time_s << " s: tracking error "
            << verdict.max_tracking_error_mm << " mm, needle error " << verdict.max_needle_error_mm
            << " mm / " << verdict.max_needle_error_deg << " deg, final grasp error "
            << verdict.final_grasp_error_mm << " mm / " << verdict.final_grasp_error_deg
            << " deg\n";
  if (report.stitch)
    std::cerr << "stitch as executed: tip " << verdict.entry_error_mm << " mm from the entry, "
              << verdict.exit_error_mm << " mm from the exit; needle at most "
              << verdict.max_off_circle_mm << " mm off its circle in the tissue\n";
  if (!report.failures.empty()) {
    std::cerr << "NOT VERIFIED:\n";
    for (const std::string& f : report.failures) std::cerr << "  - " << f << "\n";
    return kExitNotVerified;
  }
  std::cerr << "verified; wrote " << out << "/" << (loaded ? "" : "plan.json, ") << "report.json"
            << (!no_render ? " and " + std::to_string(report.frames.size()) + " frames" : "")
            << "\n";
  return kExitVerified;
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return runGuarded([&] { return run(argc, argv); }, std::cerr);
}
