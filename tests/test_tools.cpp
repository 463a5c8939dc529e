// The executables as a user runs them: exit codes, files written whole, messages that name the
// field, and report numbers equal to what an in-process execution measures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/input_error.h"
#include "io/paths.h"
#include "io/plan_file.h"
#include "pipeline/pipeline.h"
#include "read_file.h"
#include "rendering/png_io.h"
#include "simulation/verifier.h"

namespace nr {
namespace fs = std::filesystem;
using nlohmann::json;

struct ToolRun {
  int code;
  std::string err;
};

ToolRun runTool(const std::string& args, const std::string& tag) {
  const std::string err = "tool_" + tag + ".stderr";
  const std::string cmd =
      std::string(NR_TOOL_DIR) + "/simulate-and-verify " + args + " > /dev/null 2> " + err;
  const int status = std::system(cmd.c_str());
  return ToolRun{WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::readFile(err)};
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

class ToolTest : public ::testing::Test {
 protected:
  // One planned run of the paper example shared by the tests: they read or edit its plan.
  // CTest runs each test in its own process, possibly two at once: one folder per process.
  static void SetUpTestSuite() {
    out_ = "tool_test_out_" + std::to_string(::getpid());
    fs::remove_all(out_);
    first_ = runTool("--out " + out_.string(), "default");
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }
  static fs::path out_;
  static ToolRun first_;
};
fs::path ToolTest::out_;
ToolRun ToolTest::first_;

TEST_F(ToolTest, DefaultRunPlansExecutesVerifiesAndWritesEverything) {
  ASSERT_EQ(first_.code, 0) << first_.err;
  // Said after the problem is accepted (a refused one never says it: test_bad_inputs).
  EXPECT_NE(first_.err.find("planning (seed 1, limit 60 s)"), std::string::npos) << first_.err;
  const json report = readJson(out_ / "report.json");
  EXPECT_EQ(report["format"], "needle-regrasp-report/1");
  EXPECT_TRUE(report["planning"]["solved"].get<bool>());
  EXPECT_EQ(report["planning"]["handoffs"], 3);
  EXPECT_EQ(report["planning"]["handoffs_needed"], 3);  // Table I, beside what the plan spends
  EXPECT_TRUE(report["execution"]["verified"].get<bool>());
  EXPECT_TRUE(report["failures"].empty());
  const json plan = readJson(out_ / "plan.json");
  EXPECT_EQ(plan["format"], "needle-regrasp-plan/1");
  EXPECT_EQ(plan["handoffs_needed"], 3);
  EXPECT_EQ(plan["motions"].size(), report["planning"]["motions"].get<size_t>());
  // Frames: listed, present, decodable, not blank, the asked size.
  ASSERT_GE(report["frames"].size(), 4u);
  for (const auto& f : report["frames"]) {
    const Image img = readPng((out_ / f.get<std::string>()).string());
    if (f == "frames/contact_sheet.png") continue;  // its own size (test_video)
    EXPECT_EQ(img.width, 640);
    EXPECT_EQ(img.height, 480);
    long distinct = 0;
    for (size_t i = 3; i < img.rgb.size(); i += 3) distinct += img.rgb[i] != img.rgb[0];
    EXPECT_GT(distinct, 1000) << f;
  }
  for (const auto& e : fs::recursive_directory_iterator(out_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temporary file";
}

TEST_F(ToolTest, ReportNumbersAreTheMeasuredOnes) {
  ASSERT_EQ(first_.code, 0) << first_.err;
  auto scene = SceneModel::load(defaultScenePath());
  const Plan plan = loadPlan((out_ / "plan.json").string(), GraspSet::paper().size());
  Executor executor(scene);
  const Verdict v = executeAndVerify(executor, plan, plan.waypoints.back().held, GraspSet::paper());
  const json e = readJson(out_ / "report.json")["execution"];
  // The plan file rounds nothing that matters (doubles printed in full), and execution is
  // deterministic: the same numbers to 1e-9.
  EXPECT_NEAR(e["final_grasp_error_mm"].get<double>(), v.final_grasp_error_mm, 1e-9);
  EXPECT_NEAR(e["max_tracking_error_mm"].get<double>(), v.max_tracking_error_mm, 1e-9);
  EXPECT_NEAR(e["sim_time_s"].get<double>(), v.sim_time_s, 1e-9);
}

TEST_F(ToolTest, ReplayingTheSavedPlanVerifies) {
  ASSERT_EQ(first_.code, 0);
  const ToolRun r = runTool(
      "--plan " + (out_ / "plan.json").string() + " --no-render --out tool_replay", "replay");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists("tool_replay/frames"));
}

TEST_F(ToolTest, BadPlansFailVerificationWithExitOneAndTheRightSentence) {
  ASSERT_EQ(first_.code, 0);
  const json plan = readJson(out_ / "plan.json");
  {
    // The receiver never closes before the giver lets go.
    json bad = plan;
    for (auto& m : bad["motions"]) {
      if (m["type"] != "handoff") continue;
      const std::string r = "psm" + std::to_string(m["receiver"].get<int>()) + "_grasp";
      const std::string g = "psm" + std::to_string(m["giver"].get<int>()) + "_grasp";
      int after_release = -1;
      for (auto& s : m["trajectory"]) {
        if (s[g].is_null() && after_release < 0) after_release = 0;
        if (after_release >= 0 && after_release++ > 60) break;
        s[r] = nullptr;
      }
      break;
    }
    writeText("tool_late_receiver.json", bad.dump());
    const ToolRun run =
        runTool("--plan tool_late_receiver.json --no-render --out tool_bad1", "late");
    EXPECT_EQ(run.code, 1) << run.err;
    const json rep = readJson("tool_bad1/report.json");
    EXPECT_FALSE(rep["execution"]["verified"].get<bool>());
    EXPECT_TRUE(rep["execution"]["needle_dropped"].get<bool>());
    EXPECT_NE(rep["failures"].dump().find("needle dropped"), std::string::npos)
        << rep["failures"].dump();
  }
  {
    // The plan ends in the wrong grasp.
    json bad = plan;
    bad["waypoints"].back()["grasp"] = 146;
    writeText("tool_wrong_goal.json", bad.dump());
    const ToolRun run = runTool("--plan tool_wrong_goal.json --no-render --out tool_bad2", "wrong");
    EXPECT_EQ(run.code, 1) << run.err;
    EXPECT_NE(readJson("tool_bad2/report.json")["failures"].dump().find("final grasp is off"),
              std::string::npos);
  }
}

TEST_F(ToolTest, BadInputExitsTwoNamingFileAndField) {
  const fs::path dir = "tool_bad_inputs";
  fs::create_directories(dir);
  json p = readJson(defaultProblemPath());
  p["scene"] = defaultScenePath();
  auto expectRefused = [&](const json& problem, const std::string& tag, const std::string& field) {
    const fs::path f = dir / (tag + ".json");
    writeText(f, problem.dump());
    const ToolRun r =
        runTool("--problem " + f.string() + " --no-render --out " + (dir / "out").string(), tag);
    EXPECT_EQ(r.code, 2) << tag << ": " << r.err;
    EXPECT_NE(r.err.find(f.string()), std::string::npos) << tag << " names the file: " << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << tag << " names " << field << ": " << r.err;
  };
  json q = p;
  q["start"]["arm"] = 3;
  expectRefused(q, "arm3", "start.arm");
  q = p;
  q["goal"]["grasp"] = 148;
  expectRefused(q, "grasp148", "goal.grasp");
  q = p;
  q["start"]["needle"]["orientation_wxyz"] = {0, 0, 0, 0};
  expectRefused(q, "zeroquat", "start.needle.orientation_wxyz");
  q = p;
  q["scene"] = "no_such_scene.xml";
  expectRefused(q, "noscene", "scene");
  q = p;
  q["start"]["needle"]["position"] = {0, 0, -0.5};
  expectRefused(q, "unreachable", "start.needle");
  q = p;
  q["goal"]["joints"] = {-0.2, 0.6, 0.2, 0, 0, 0};
  expectRefused(q, "collision", "endoscope_column");
  const ToolRun help = runTool("--help", "help");
  EXPECT_EQ(help.code, 0);
  const ToolRun flag = runTool("--no-such-flag", "flag");
  EXPECT_EQ(flag.code, 2);
}

TEST_F(ToolTest, NoPlanWithinTheTimeLimitExitsThree) {
  const ToolRun r = runTool("--time-limit 0.000001 --no-render --out tool_noplan", "noplan");
  EXPECT_EQ(r.code, 3) << r.err;
  const json rep = readJson("tool_noplan/report.json");
  EXPECT_FALSE(rep["planning"]["solved"].get<bool>());
  EXPECT_FALSE(rep["failures"].empty());
}

// Both tools' main runs through this guard: bad input is exit 2, anything else is a bug and
// says so with exit 4, never passed off as bad input.
TEST(StitchTool, TheShippedStitchExampleVerifiesAndReportsTheStitch) {
  const fs::path out = "tool_stitch_" + std::to_string(::getpid());
  fs::remove_all(out);
  const ToolRun r = runTool(
      "--problem " + sourceDir() + "/scenes/problems/stitch_example.json --out " + out.string(),
      "stitch");
  ASSERT_EQ(r.code, 0) << r.err;
  const json report = readJson(out / "report.json");
  EXPECT_TRUE(report["execution"]["verified"].get<bool>());
  const json& st = report["stitch"];
  EXPECT_EQ(st["arm"], 2);  // driven along +x: only PSM2 can (see test_stitch)
  EXPECT_GE(st["candidates_feasible"].get<int>(), 1);
  EXPECT_GE(st["ranking"].size(), 1u);
  EXPECT_LE(st["ranking"].size(), 5u);
  EXPECT_EQ(st["ranking"][0]["grasp"], st["grasp"]);
  for (const char* k : {"entry_error_mm", "exit_error_mm", "max_off_circle_mm"}) {
    EXPECT_GT(st[k].get<double>(), 0) << k;
    EXPECT_LE(st[k].get<double>(), 0.5) << k;
  }
  const json plan = readJson(out / "plan.json");
  EXPECT_EQ(plan["motions"].back()["type"], "drive");
  // The stitch's key frames: the pre-drive pose, the tip at the exit, the end of the drive.
  for (const char* f : {"pre_drive", "tip_at_exit", "end"}) {
    bool found = false;
    for (const auto& e : fs::directory_iterator(out / "frames"))
      found |= e.path().filename().string().find(std::string("_") + f + "_endoscope.png") !=
               std::string::npos;
    EXPECT_TRUE(found) << f;
  }
  fs::remove_all(out);
}

TEST(RunGuarded, BadInputExitsTwoAndAnyOtherErrorIsAnInternalErrorExitingFour) {
  std::ostringstream err;
  EXPECT_EQ(runGuarded([] { return 0; }, err), 0);
  EXPECT_EQ(runGuarded([] { return 3; }, err), 3);
  EXPECT_EQ(err.str(), "");
  EXPECT_EQ(runGuarded([]() -> int { throw InputError("p.json", "seed", "bad"); }, err),
            kExitBadInput);
  EXPECT_EQ(err.str(), "error: p.json: seed: bad\n");
  err.str("");
  EXPECT_EQ(runGuarded([]() -> int { throw std::runtime_error("step 3 is not a motion"); }, err),
            kExitInternal);
  EXPECT_EQ(err.str(), "internal error: step 3 is not a motion\n");
  EXPECT_EQ(kExitInternal, 4);
}

}  // namespace nr

namespace nr {

// The grasp-error model as a user runs it: the report's section, and the flags refused before
// any planning. The oracle observes: what is tested is the tool's section and flags, not the
// tracker, whose rolls of 0.5 rad are not all found (the camera's figures are regrasp-bench's).
TEST(NoiseFlags, APerturbedRunReportsItsUncertaintyAndBadFlagsAreRefused) {
  const std::string out = "noise_out_" + std::to_string(::getpid());
  fs::remove_all(out);
  const ToolRun run =
      runTool("--no-render --grasp-perturbation 0.5 --observer oracle --out " + out, "noise");
  ASSERT_EQ(run.code, 0) << run.err;
  const json u = readJson(fs::path(out) / "report.json")["uncertainty"];
  EXPECT_TRUE(u["closed_loop"].get<bool>());
  EXPECT_EQ(u["perturbation_rad"], 0.5);
  EXPECT_GE(u["closures"].get<int>(), 4);
  EXPECT_GE(u["replans"].get<int>(), 1);
  EXPECT_FALSE(u["dropped"].get<bool>());
  for (const char* key :
       {"misses", "corrections", "replan_time_s", "max_belief_error_mm", "max_belief_error_deg",
        "final_grasp_error_mm", "final_grasp_error_deg", "grasp_noise", "observe_noise"})
    EXPECT_TRUE(u.contains(key)) << key;
  fs::remove_all(out);
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--grasp-noise 0.5", "--grasp-noise"},
           {"--grasp-noise -1,2", "--grasp-noise"},
           {"--grasp-noise 0.5,nan", "--grasp-noise"},
           {"--grasp-noise 0.5,2 --grasp-perturbation 0.5", "--grasp-perturbation"},
           {"--grasp-perturbation 4", "--grasp-perturbation"},
           {"--open-loop", "--open-loop"},
           {"--observe-noise 0.3,2", "--observe-noise"},
           {"--noise-seed 3", "--noise-seed"},
           {"--observer camera", "--observer"},
           {"--grasp-noise 0.5,2 --observer sonar", "--observer"},
           {"--grasp-noise 0.5,2 --camera-noise -1", "--camera-noise"},
           {"--grasp-noise 0.5,2 --camera-noise 1e9", "--camera-noise"},
           {"--grasp-noise 0.5,2 --camera-size 640", "--camera-size"},
           {"--grasp-noise 0.5,2 --camera-size 8x8", "--camera-size"},
           {"--grasp-noise 0.5,2 --observer oracle --camera-size 320x240", "--camera-size"},
           {"--grasp-noise 0.5,2 --observer camera --observe-noise 0.3,2", "--observe-noise"}}) {
    const ToolRun bad = runTool(args + " --out " + out, "noise_bad");
    EXPECT_EQ(bad.code, 2) << args << ": " << bad.err;
    EXPECT_NE(bad.err.find(says), std::string::npos) << args << ": " << bad.err;
    EXPECT_EQ(bad.err.find("planning"), std::string::npos) << args << ": " << bad.err;
  }
}

// A suture's plan given with --plan runs under noise as a planned one does: each drive made for
// its driver's belief, the looks, the throws judged with the noise tolerances (with the oracle,
// whose looks fused reach the tissue's tolerance; the camera's accuracy is regrasp-bench's).
TEST(NoiseFlags, ASuturePlanGivenWholeRunsUnderNoise) {
  const fs::path dir = "noise_suture_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  json problem = readJson(sourceDir() + "/scenes/problems/running_suture_example.json");
  problem["scene"] = sourceDir() + "/scenes/suture_pad.xml";
  problem["goal"]["suture"]["throws"] = 1;
  writeText(dir / "one.json", problem.dump());
  const ToolRun planned = runTool(
      "--problem " + (dir / "one.json").string() + " --no-render --out " + (dir / "a").string(),
      "suture_planned");
  ASSERT_EQ(planned.code, 0) << planned.err;
  const ToolRun noisy =
      runTool("--plan " + (dir / "a" / "plan.json").string() +
                  " --grasp-noise 0.5,2.5 --noise-seed 1 --observer oracle --no-render --out " +
                  (dir / "b").string(),
              "suture_noisy");
  ASSERT_EQ(noisy.code, 0) << noisy.err;
  const json report = readJson(dir / "b" / "report.json");
  const json u = report["uncertainty"];
  EXPECT_GT(u["looks"].get<int>(), u["closures"].get<int>());
  ASSERT_EQ(report["suture"]["throws"].size(), 1u);
  EXPECT_LE(report["suture"]["throws"][0]["entry_error_mm"].get<double>(), 1.0);
  fs::remove_all(dir);
}

}  // namespace nr
