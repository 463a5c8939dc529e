// simulate-and-verify against a hostile user: a plan is verified against the problem it is run
// for (cut short, started elsewhere, without its drive, broken in the middle: exit 1 naming the
// check; not a solution: exit 2); an output folder is one transaction (never a mix of two runs,
// locked while a run writes it, left as it was by a stop or a failure, a user's file never
// touched); and what the system refuses (a full disk, a file-size limit) is exit 5 with the
// system's reason.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "io/paths.h"
#include "leftovers.h"
#include "read_file.h"
#include "rendering/video_encoder.h"

namespace nr {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct ToolRun {
  int code;
  std::string err;
};

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tool() { return std::string(NR_TOOL_DIR) + "/simulate-and-verify"; }

ToolRun runTool(const std::string& args, const std::string& tag) {
  const std::string err = tag + ".stderr";
  const int code = sh("timeout 300 " + tool() + " " + args + " > /dev/null 2> " + err);
  return ToolRun{code, test::readFile(err)};
}

json readJson(const fs::path& p) { return json::parse(test::readFile(p)); }
void writeJson(const fs::path& p, const json& j) { std::ofstream(p) << j.dump(); }

// Every regular file under `dir`, relative to it.
std::set<std::string> filesUnder(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::set<std::string> listedFiles(const fs::path& dir) {
  std::set<std::string> out;
  const json report = readJson(dir / "report.json");
  for (const auto& f : report["files"]) out.insert(f.get<std::string>());
  return out;
}

using test::leftovers;

std::string failures(const fs::path& out) {
  return readJson(out / "report.json")["failures"].dump();
}

json problemFile(const std::string& name) {
  json p = readJson(sourceDir() + "/scenes/problems/" + name);
  p["scene"] = (fs::path(sourceDir()) / "scenes" /
                (name == "paper_example.json" ? "dual_psm_needle.xml" : "suture_pad.xml"))
                   .string();
  return p;
}

// Each test is a process of its own (in a folder of its own): the runs it builds on are made on
// first use, once per process, without frames where none are needed.
class OutputTest : public ::testing::Test {
 protected:
  // A verified run of the paper example, in folder "base".
  static void needBase() {
    static const ToolRun base = runTool("--no-render --out base", "base");
    ASSERT_EQ(base.code, 0) << base.err;
  }
  // A verified run of the shipped stitch, in folder "stitch".
  static void needStitch() {
    static const ToolRun stitch =
        runTool("--problem " + sourceDir() +
                    "/scenes/problems/stitch_example.json --no-render --out stitch",
                "stitch");
    ASSERT_EQ(stitch.code, 0) << stitch.err;
  }
  void SetUp() override { ASSERT_NO_FATAL_FAILURE(needBase()); }
};

TEST_F(OutputTest, TheReportListsEveryFileOfItsRunAndNothingIsLeftBehind) {
  EXPECT_EQ(filesUnder("base"), listedFiles("base"));
  const ToolRun rendered = runTool("--out rendered", "rendered");
  ASSERT_EQ(rendered.code, 0) << rendered.err;
  EXPECT_EQ(filesUnder("rendered"), listedFiles("rendered"));
  EXPECT_TRUE(listedFiles("rendered").count("frames/contact_sheet.png"));
  EXPECT_TRUE(leftovers(".").empty()) << leftovers(".").front();
}

TEST_F(OutputTest, APlanCutShortFailsAtItsGoalWithOrWithoutTheProblem) {
  const json plan = readJson("base/plan.json");
  json cut = plan;
  cut["motions"].erase(cut["motions"].size() - 1);
  writeJson("cut.json", cut);
  json five = plan;
  auto& last = five["motions"].back()["trajectory"];
  last.erase(last.begin() + 5, last.end());
  writeJson("five.json", five);
  for (const char* f : {"cut.json", "five.json"})
    for (const std::string& problem :
         {std::string(), "--problem " + sourceDir() + "/scenes/problems/paper_example.json"}) {
      const ToolRun r =
          runTool(std::string("--plan ") + f + " " + problem + " --no-render --out cut_out", "cut");
      EXPECT_EQ(r.code, 1) << f << " " << problem << ": " << r.err;
      EXPECT_NE(failures("cut_out").find("does not end at the goal"), std::string::npos)
          << failures("cut_out");
      EXPECT_NE(failures("cut_out").find("from the goal pose"), std::string::npos)
          << "the executed end is judged too: " << failures("cut_out");
    }
}

TEST_F(OutputTest, APlanRunForAnotherStartOrGoalFailsNamingIt) {
  json moved = problemFile("paper_example.json");
  moved["start"]["needle"]["position"][0] =
      moved["start"]["needle"]["position"][0].get<double>() + 0.025;
  writeJson("moved.json", moved);
  ToolRun r =
      runTool("--plan base/plan.json --problem moved.json --no-render --out moved_out", "moved");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("moved_out").find("does not start at the problem's start"), std::string::npos)
      << failures("moved_out");
  json goal = problemFile("paper_example.json");
  goal["goal"]["joints"][0] = goal["goal"]["joints"][0].get<double>() + 0.05;
  writeJson("goal.json", goal);
  r = runTool("--plan base/plan.json --problem goal.json --no-render --out goal_out", "goal");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("goal_out").find("does not end at the goal"), std::string::npos)
      << failures("goal_out");
}

TEST_F(OutputTest, ABrokenChainOfMotionsFailsAndAnUnsolvedPlanIsRefused) {
  json plan = readJson("base/plan.json");
  json dropped = plan;
  dropped["motions"].erase(2);
  writeJson("dropped.json", dropped);
  ToolRun r = runTool("--plan dropped.json --no-render --out dropped_out", "dropped");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("dropped_out").find("motion 2 goes from waypoint 3"), std::string::npos)
      << failures("dropped_out");
  // Renumbered to hide the gap, the samples still jump where the motion was dropped.
  for (size_t i = 0; i < dropped["motions"].size(); ++i) {
    dropped["motions"][i]["from"] = i;
    dropped["motions"][i]["to"] = i + 1;
  }
  dropped["waypoints"].erase(3);
  writeJson("renumbered.json", dropped);
  r = runTool("--plan renumbered.json --no-render --out renumbered_out", "renumbered");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("renumbered_out").find("does not start where motion 1 ended"),
            std::string::npos)
      << failures("renumbered_out");
  json unsolved = plan;
  unsolved["solved"] = false;
  writeJson("unsolved.json", unsolved);
  r = runTool("--plan unsolved.json --no-render --out unsolved_out", "unsolved");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("unsolved.json: solved: is false"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("unsolved_out"));
}

TEST_F(OutputTest, AStitchIsDrivenWholeOrTheRunFailsNamingTheStitch) {
  ASSERT_NO_FATAL_FAILURE(needStitch());
  const std::string problem = "--problem " + sourceDir() + "/scenes/problems/stitch_example.json";
  json plan = readJson("stitch/plan.json");
  json no_drive = plan;
  no_drive["motions"].erase(no_drive["motions"].size() - 1);
  no_drive["waypoints"].erase(no_drive["waypoints"].size() - 1);
  writeJson("no_drive.json", no_drive);
  ToolRun r =
      runTool("--plan no_drive.json " + problem + " --no-render --out no_drive_out", "nodrive");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("no_drive_out").find("does not drive the problem's stitch"), std::string::npos)
      << failures("no_drive_out");
  // A regrasp plan run for the stitch: the same.
  r = runTool("--plan base/plan.json " + problem + " --no-render --out regrasp_out", "regrasp");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("regrasp_out").find("does not drive the problem's stitch"), std::string::npos)
      << failures("regrasp_out");
  // A drive stopped early fails against its own stitch, problem or not.
  json short_drive = plan;
  auto& t = short_drive["motions"].back()["trajectory"];
  t.erase(t.begin() + 40, t.end());
  writeJson("short.json", short_drive);
  r = runTool("--plan short.json --no-render --out short_out", "short");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(failures("short_out").find("the drive does not reach its end"), std::string::npos)
      << failures("short_out");
  // The plan as it was, for its problem: verified, with the stitch checks in the report.
  r = runTool("--plan stitch/plan.json " + problem + " --no-render --out whole_out", "whole");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(OutputTest, ARunThatFindsNoPlanReplacesTheWholeFolder) {
  fs::copy("base", "noplan", fs::copy_options::recursive);
  const ToolRun r = runTool("--time-limit 0.000001 --out noplan", "noplan");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(filesUnder("noplan"), std::set<std::string>{"report.json"});
  EXPECT_EQ(listedFiles("noplan"), std::set<std::string>{"report.json"});
}

TEST_F(OutputTest, AVerifiedRunLeavesNoFrameOfTheRunBefore) {
  fs::copy("base", "again", fs::copy_options::recursive);
  const ToolRun r = runTool("--no-render --out again", "again");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(filesUnder("again"), (std::set<std::string>{"plan.json", "report.json"}));
  EXPECT_EQ(filesUnder("again"), listedFiles("again"));
}

TEST_F(OutputTest, ASecondRunOnABusyFolderIsRefusedAndTheFirstCompletes) {
  const pid_t first = fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    execl("/bin/sh", "sh", "-c", (tool() + " --out busy 2> busy_first.stderr").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // The first holds the lock from before it plans until it has committed its folder.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(".busy.lock") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(".busy.lock"));
  const ToolRun second = runTool("--no-render --seed 7 --out busy", "busy_second");
  int status = 0;
  waitpid(first, &status, 0);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find("is in use by PID"), std::string::npos) << second.err;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << test::readFile("busy_first.stderr");
  // The folder is the first run's, whole: rendered frames, and every file listed.
  EXPECT_EQ(filesUnder("busy"), listedFiles("busy"));
  EXPECT_TRUE(fs::exists("busy/frames/contact_sheet.png"));
  EXPECT_TRUE(leftovers(".").empty()) << leftovers(".").front();
}

// Starts the tool, signals it after `after_s`, and returns its exit status.
int signalledRun(const std::string& args, int sig, double after_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c",
          ("exec " + tool() + " " + args + " > /dev/null 2> sig.stderr").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1000 - WTERMSIG(status);
}

TEST_F(OutputTest, ASignalWhileExecutingOrRenderingKeepsThePreviousOutputsAndNoTemporary) {
  if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
  // The previous run rendered its frames: none of the stopped runs' may join them.
  const ToolRun previous = runTool("--out kept", "kept");
  ASSERT_EQ(previous.code, 0) << previous.err;
  std::ofstream("kept_video.mp4") << "the previous video";
  const std::string report = test::readFile("kept/report.json");
  const std::set<std::string> files = filesUnder("kept");
  // SIGINT while the video is filmed (a run with it takes over 10 s); SIGTERM while the frames
  // are rendered.
  EXPECT_EQ(signalledRun("--seed 3 --out kept --video kept_video.mp4", SIGINT, 3.0), 130)
      << test::readFile("sig.stderr");
  EXPECT_EQ(signalledRun("--seed 3 --out kept", SIGTERM, 1.5), 143) << test::readFile("sig.stderr");
  EXPECT_EQ(test::readFile("kept/report.json"), report);
  EXPECT_EQ(filesUnder("kept"), files);
  EXPECT_EQ(test::readFile("kept_video.mp4"), "the previous video");
  EXPECT_TRUE(leftovers(".").empty()) << leftovers(".").front();
}

TEST_F(OutputTest, AUsersFileInTheFolderIsNeverTouched) {
  fs::copy("base", "mine", fs::copy_options::recursive);
  std::ofstream("mine/.write_test") << "my notes";
  const ToolRun r = runTool("--no-render --out mine", "mine");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(".write_test"), std::string::npos) << r.err;
  EXPECT_EQ(test::readFile("mine/.write_test"), "my notes");
  EXPECT_EQ(filesUnder("mine").size(), filesUnder("base").size() + 1);
  EXPECT_TRUE(leftovers(".").empty()) << leftovers(".").front();
}

// A file-size limit (bash's ulimit -f, in KiB) stands in for a full disk anywhere: a write past
// it fails with EFBIG, as it fails with ENOSPC on a full one.
TEST(FullDisk, AWriteTheSystemRefusesIsExitFiveWithItsReasonAndLeavesNothing) {
  // plan.json (about 530 kB) does not fit: named where the user asked for it, with the system's
  // reason.
  const int code = sh("bash -c 'ulimit -f 100; exec timeout 300 " + tool() +
                      " --no-render --out tiny' > /dev/null 2> tiny.stderr");
  const std::string err = test::readFile("tiny.stderr");
  EXPECT_EQ(code, 5) << err;
  EXPECT_NE(
      err.find("could not write " + fs::absolute("tiny/plan.json").string() + ": File too large"),
      std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists("tiny"));
  EXPECT_TRUE(leftovers(".").empty()) << leftovers(".").front();
}

// A real full disk: a small tmpfs, mounted in a user namespace of the test's own (skipped where
// the machine allows none). ffmpeg exits 0 there and leaves an MP4 without its index.
TEST(FullDisk, OnASmallTmpfsTheVideoAndTheFramesAreRefusedWhole) {
  if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
  if (sh("unshare -rm true 2> /dev/null") != 0) GTEST_SKIP() << "no user namespaces here";
  const std::string mount =
      "unshare -rm sh -c 'mkdir -p /tmp/nr_full && mount -t tmpfs -o size=SIZE tmpfs "
      "/tmp/nr_full && timeout 300 " +
      tool() +
      " ARGS > /dev/null 2> full.stderr; echo $? > full.code; ls -A /tmp/nr_full > "
      "full.left'";
  auto inTmpfs = [&](const std::string& size, const std::string& args) {
    std::string cmd = mount;
    cmd.replace(cmd.find("SIZE"), 4, size);
    cmd.replace(cmd.find("ARGS"), 4, args);
    sh(cmd);
    return std::atoi(test::readFile("full.code").c_str());
  };
  // Filmed at 8x (60 frames, about 80 kB): the video is what fills the disk.
  EXPECT_EQ(inTmpfs("40k", "--no-render --out full_out --video /tmp/nr_full/x.mp4 --video-speed 8"),
            5)
      << test::readFile("full.stderr");
  EXPECT_NE(test::readFile("full.stderr").find("not whole"), std::string::npos)
      << test::readFile("full.stderr");
  EXPECT_EQ(test::readFile("full.left"), "");
  // The run's folder there: plan.json fits, the frames do not.
  EXPECT_EQ(inTmpfs("1m", "--out /tmp/nr_full/run"), 5) << test::readFile("full.stderr");
  EXPECT_NE(test::readFile("full.stderr").find("No space left on device"), std::string::npos)
      << test::readFile("full.stderr");
  EXPECT_EQ(test::readFile("full.left"), "");
}

}  // namespace
}  // namespace nr
