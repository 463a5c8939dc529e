// The holes a hostile user found in both tools, each shown closed: outputs that are devices or
// links, runs inside a folder in use, signals that leave temporaries, empty and repeated flags,
// physics that blows up, a timestep that takes hours, scene files checked where MuJoCo does not
// look, MuJoCo's own error handler, and what the system refuses (exit 5).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/input_error.h"
#include "io/paths.h"
#include "leftovers.h"
#include "pipeline/pipeline.h"
#include "read_file.h"
#include "scene/scene_files.h"

namespace nr {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int code;
  std::string err;
};

int statusCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1000 - WTERMSIG(status);
}

// `tool` with `args`, stderr kept under `tag`; at most 300 s.
Outcome run(const std::string& tool, const std::string& args, const std::string& tag) {
  const std::string err = tag + ".stderr";
  const int status = std::system(("timeout -k 10 300 " + std::string(NR_TOOL_DIR) + "/" + tool +
                                  " " + args + " > /dev/null 2> " + err)
                                     .c_str());
  return Outcome{statusCode(status), test::readFile(err)};
}

bool says(const Outcome& o, const std::string& text) {
  return o.err.find(text) != std::string::npos;
}

using test::leftovers;

// simulate-and-verify on the paper example with its scene replaced by `scene_xml`, both written
// under scenes_here/ as `name`, its outputs in `name`_out.
Outcome runOnScene(const std::string& name, const std::string& scene_xml) {
  fs::create_directories("scenes_here");
  const fs::path scene = fs::absolute("scenes_here/" + name + ".xml");
  std::ofstream(scene) << scene_xml;
  json p = json::parse(test::readFile(defaultProblemPath()));
  p["scene"] = scene.string();
  const std::string file = "scenes_here/" + name + ".json";
  std::ofstream(file) << p.dump();
  return run("simulate-and-verify", "--no-render --out " + name + "_out --problem " + file, name);
}

// The default scene's text with the first `from` replaced by `to`.
std::string defaultSceneWith(const std::string& from, const std::string& to) {
  std::string xml = test::readFile(defaultScenePath());
  xml.replace(xml.find(from), from.size(), to);
  return xml;
}

TEST(HostileOutputs, ADeviceOrALinkNamedAsAnOutputIsRefusedAndLeftAsItIs) {
  fs::create_directories("outs");
  std::vector<std::string> names;
  // Root makes device nodes of /dev/null's numbers; anyone makes links to it and to stdout.
  for (const char* n : {"outs/N", "outs/N2", "outs/N3"})
    if (::mknod(n, S_IFCHR | 0666, ::makedev(1, 3)) == 0) names.push_back(n);
  if (names.empty()) {
    fs::create_symlink("/dev/null", "outs/N");
    fs::create_symlink("/proc/self/fd/1", "outs/N2");
    fs::create_symlink("/dev/null", "outs/N3");
    names = {"outs/N", "outs/N2", "outs/N3"};
  }
  const Outcome o =
      run("regrasp-bench", "--trials 1 --handoffs 1 --out outs/N --ompl-log outs/N2 --plot outs/N3",
          "device_outs");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, "renamed into place, which would replace it")) << o.err;
  for (const std::string& n : names) {
    struct stat st {};
    ASSERT_EQ(::lstat(n.c_str(), &st), 0) << n;
    EXPECT_FALSE(S_ISREG(st.st_mode)) << n << " was replaced by a regular file";
  }
  const Outcome plan =
      run("simulate-and-verify", "--no-render --out outs/run_dev --video outs/N", "device_video");
  EXPECT_EQ(plan.code, 2) << plan.err;
  EXPECT_TRUE(leftovers("outs").empty()) << leftovers("outs").front();
}

TEST(HostileOutputs, EmptyRepeatedAndCollidingFlagsAreRefused) {
  const std::vector<std::pair<std::string, std::string>> sim = {
      {"--plan ''", "--plan: must name a file or folder"},
      {"--problem ''", "--problem: must name a file or folder"},
      {"--out ''", "--out: must name a file or folder"},
  };
  for (const auto& [args, text] : sim) {
    const Outcome o = run("simulate-and-verify", "--no-render " + args, "empty_flag");
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_TRUE(says(o, text)) << args << ": " << o.err;
  }
  const std::vector<std::pair<std::string, std::string>> bench = {
      {"--handoffs 1,1", "--handoffs: case 1 is given twice"},
      {"--out same.json --ompl-log same.json", "is the file --out names too"},
      {"--out ''", "--out: must name a file or folder"},
      {"--problems ''", "--problems: must name a file or folder"},
  };
  for (const auto& [args, text] : bench) {
    const Outcome o = run("regrasp-bench", "--trials 1 " + args, "bench_flag");
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_TRUE(says(o, text)) << args << ": " << o.err;
  }
  EXPECT_FALSE(fs::exists("same.json"));
}

// A bite a hair under 6 mm reads as what it is, not as the bound.
TEST(HostileOutputs, ABiteJustOutsideItsRangeIsReportedWithItsDigits) {
  json p = json::parse(test::readFile(sourceDir() + "/scenes/problems/stitch_example.json"));
  p["scene"] = sutureScenePath();
  const std::vector<double> entry = p["goal"]["stitch"]["entry"];
  p["goal"]["stitch"]["exit"] = {entry[0] + 0.005999999999, entry[1], entry[2]};
  std::ofstream("bite.json") << p.dump();
  const Outcome o =
      run("simulate-and-verify", "--no-render --problem bite.json --out bite_out", "bite");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, "the bite (entry to exit) is 5.999999999 mm")) << o.err;
}

TEST(HostilePhysics, AHugeGravityOrAGraspTurnedOverEndsTheRunWithANamedFailure) {
  const Outcome o =
      runOnScene("grav", defaultSceneWith("gravity=\"0 0 -9.81\"", "gravity=\"0 0 -1e30\""));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_TRUE(says(o, "the simulation diverged at t = ")) << o.err;
  const json report = json::parse(test::readFile("grav_out/report.json"));
  EXPECT_NE(report["failures"].dump().find("diverged"), std::string::npos);
  // A grasp turned half a circle in the jaws: the weld drags the needle through the gripper.
  // The physics holds, the run ends, and the verdict names what went wrong.
  const Outcome roll =
      run("simulate-and-verify", "--no-render --out roll_out --grasp-perturbation 3.14159", "roll");
  EXPECT_EQ(roll.code, 1) << roll.err;
  EXPECT_TRUE(says(roll, "NOT VERIFIED")) << roll.err;
  EXPECT_TRUE(says(roll, "unexpected contact between needle and")) << roll.err;
}

TEST(HostilePhysics, ATimestepThatWouldTakeHoursIsRefused) {
  const Outcome o = runOnScene("step", defaultSceneWith("timestep=\"0.001\"", "timestep=\"1e-7\""));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, "option.timestep: is 1e-07 s; it must be in [1e-05, 0.01] s")) << o.err;
}

// The scene's files are checked where MuJoCo 2.2.2 opens them: a FIFO it would block on is
// refused, wherever the scene's text puts the folder that leads to it.
TEST(HostileScenes, FilesAreCheckedWhereMujocoOpensThem) {
  fs::create_directories("scenes_here/abs/tmp");
  fs::create_directories("scenes_here/late");
  const fs::path here = fs::absolute("scenes_here");
  // An absolute include: MuJoCo opens <scene dir>//abs/path, not /abs/path.
  const std::string inner = "<mujoco><worldbody/></mujoco>";
  std::ofstream("scenes_here/inner.xml") << inner;
  const fs::path shadow = here / here.relative_path() / "inner.xml";
  fs::create_directories(shadow.parent_path());
  ASSERT_EQ(::mkfifo(shadow.c_str(), 0644), 0);
  Outcome o = runOnScene(
      "abs_include",
      defaultSceneWith("<worldbody>",
                       "<include file=\"" + (here / "inner.xml").string() + "\"/><worldbody>"));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, shadow.string() + " is not a regular file")) << o.err;
  // A meshdir given after the mesh still moves it.
  ASSERT_EQ(::mkfifo("scenes_here/late/box.stl", 0644), 0);
  o = runOnScene("late_meshdir",
                 defaultSceneWith("<worldbody>",
                                  "<asset><mesh name=\"box\" file=\"box.stl\"/></asset><compiler "
                                  "meshdir=\"" +
                                      (here / "late").string() + "\"/><worldbody>"));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, "late/box.stl is not a regular file")) << o.err;
}

// A scene named without a folder (nr.scene_of("s.xml")) has its includes in the working folder.
TEST(HostileScenes, AnIncludeOfASceneNamedWithoutAFolderIsLookedForBesideIt) {
  std::ofstream("bare_inner.xml") << "<mujoco><worldbody/></mujoco>";
  std::ofstream("bare.xml") << "<mujoco><include file=\"bare_inner.xml\"/></mujoco>";
  EXPECT_NO_THROW(checkSceneFiles("bare.xml"));
  std::ofstream("bare_missing.xml") << "<mujoco><include file=\"no_such.xml\"/></mujoco>";
  EXPECT_THROW(checkSceneFiles("bare_missing.xml"), InputError);
}

TEST(HostileScenes, ObjFacesAreCountedAsMujocoReadsThem) {
  fs::create_directories("scenes_here");
  {
    std::ofstream obj("scenes_here/tabs.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 60000; ++i) obj << (i % 2 ? "f\t1 2 3\n" : "  f 1 2 3\n");
  }
  const Outcome o = runOnScene(
      "tabs",
      defaultSceneWith("<worldbody>",
                       "<asset><mesh name=\"tabs\" file=\"tabs.obj\"/></asset><worldbody>"));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(says(o, "the scene's meshes have 60000 faces")) << o.err;
}

// MuJoCo's own handler waits for Enter and writes MUJOCO_LOG.TXT into the working folder.
TEST(HostileMujoco, ItsErrorsEndTheProcessWithAMessageAndExitFive) {
  EXPECT_EXIT(
      {
        sendMujocoErrorsToStderr();
        mju_error("Could not allocate memory");
      },
      ::testing::ExitedWithCode(5), "error: MuJoCo: Could not allocate memory");
  EXPECT_EXIT(
      {
        sendMujocoErrorsToStderr();
        mju_error("mj_fwdPosition: something else");
      },
      ::testing::ExitedWithCode(4), "error: MuJoCo: mj_fwdPosition");
  EXPECT_FALSE(fs::exists("MUJOCO_LOG.TXT"));
}

// Starts simulate-and-verify, waits until its lock `lock` is there (the run has begun writing),
// sends `signals` (each after its delay, in s), and returns its status as statusCode gives it.
int signalled(const std::string& args, const std::string& lock,
              const std::vector<std::pair<int, double>>& signals) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c",
          ("exec " + std::string(NR_TOOL_DIR) + "/simulate-and-verify " + args +
           " > /dev/null 2> sig.stderr")
              .c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(lock) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  for (const auto& [sig, after] : signals) {
    std::this_thread::sleep_for(std::chrono::duration<double>(after));
    kill(pid, sig);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return statusCode(status);
}

TEST(HostileSignals, AHangupOrASecondSignalLeavesNoTemporary) {
  fs::create_directories("sig");
  // Rendering the frames takes seconds: the signals come while the staged folder is full.
  EXPECT_EQ(signalled("--out sig/hup", "sig/.hup.lock", {{SIGHUP, 1.0}}), 129)
      << test::readFile("sig.stderr");
  // Two signals of different kinds at once (two of one kind still pending would be one): the
  // second handler finds the stop asked and ends the process by its own signal.
  const int twice =
      signalled("--out sig/twice", "sig/.twice.lock", {{SIGTERM, 1.0}, {SIGINT, 0.0}});
  EXPECT_TRUE(twice == -1000 - SIGINT || twice == -1000 - SIGTERM)
      << twice << ": " << test::readFile("sig.stderr");
  EXPECT_FALSE(fs::exists("sig/hup"));
  EXPECT_FALSE(fs::exists("sig/twice"));
  EXPECT_TRUE(leftovers("sig").empty()) << leftovers("sig").front();
  // A video whose folder the run made: the folder goes with the stopped run.
  EXPECT_EQ(signalled("--no-render --out sig/v --video sig/new/deeper/x.mp4", "sig/.v.lock",
                      {{SIGINT, 1.5}}),
            130)
      << test::readFile("sig.stderr");
  EXPECT_FALSE(fs::exists("sig/new"));
  EXPECT_TRUE(leftovers("sig").empty()) << leftovers("sig").front();
}

// A read-only or inode-full file system is the system refusing (exit 5), not bad input. Both
// are made in a user namespace of the test's own (skipped where the machine allows none).
TEST(HostileOutputs, AReadOnlyOrFullFileSystemIsExitFive) {
  if (std::system("unshare -rm true 2> /dev/null") != 0) GTEST_SKIP() << "no user namespaces";
  for (const std::string opts : {"ro", "size=1m,nr_inodes=2"}) {
    const std::string cmd =
        "unshare -rm sh -c 'mkdir -p /tmp/nr_fs && mount -t tmpfs -o " + opts +
        " tmpfs /tmp/nr_fs && timeout 300 " + std::string(NR_TOOL_DIR) +
        "/simulate-and-verify --no-render --out /tmp/nr_fs/out > /dev/null 2> fs.stderr; echo $? "
        "> fs.code'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(std::atoi(test::readFile("fs.code").c_str()), 5)
        << opts << ": " << test::readFile("fs.stderr");
    EXPECT_NE(test::readFile("fs.stderr").find("could not write /tmp/nr_fs"), std::string::npos)
        << opts << ": " << test::readFile("fs.stderr");
  }
}

}  // namespace
}  // namespace nr
