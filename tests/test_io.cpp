// The io layer directly: the strict JSON reader (types, ranges, unknown and duplicate keys,
// nesting) and files written whole or not at all.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/exit_cleanup.h"
#include "core/input_error.h"
#include "core/input_file.h"
#include "core/run_errors.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/plan_file.h"
#include "io/run_folder.h"
#include "read_file.h"
#include "tasks/goals.h"
#include "tasks/stitch/stitch_goal.h"

namespace nr {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, RefusesWrongTypesRangesAndNamesTheFileAndField) {
  const JsonReader r("file.json");
  const json j = r.parseText(R"({"a": 1, "b": 2.5, "s": "x", "t": true, "arr": [1, 2]})");
  EXPECT_EQ(r.integer(j["a"], "a", 0, 5), 1);
  EXPECT_DOUBLE_EQ(r.number(j["b"], "b"), 2.5);
  EXPECT_EQ(r.string(j["s"], "s"), "x");
  EXPECT_TRUE(r.boolean(j["t"], "t"));
  EXPECT_EQ(messageOf([&] { r.integer(j["a"], "a", 2, 5); }),
            "file.json: a: must be in [2, 5], is 1");
  EXPECT_EQ(messageOf([&] { r.integer(j["b"], "b", 0, 5); }), "file.json: b: must be an integer");
  EXPECT_EQ(messageOf([&] { r.number(j["s"], "s"); }), "file.json: s: must be a number");
  EXPECT_EQ(messageOf([&] { r.array(j["arr"], "arr", 3); }),
            "file.json: arr: must have 3 elements, has 2");
  EXPECT_EQ(messageOf([&] { r.field(j, "", "missing"); }), "file.json: missing: is missing");
  EXPECT_EQ(messageOf([&] {
              r.onlyKnownKeys(j, "", {"a", "b", "s", "t"});
            }),
            "file.json: arr: is not a known field");
}

TEST(JsonReader, RefusesAKeyGivenTwiceNamingItsPath) {
  const JsonReader r("p.json");
  EXPECT_EQ(messageOf([&] { r.parseText(R"({"seed": 1, "seed": 2})"); }),
            "p.json: seed: is given twice");
  EXPECT_EQ(messageOf([&] { r.parseText(R"({"start": {"arm": 1, "grasp": 0, "arm": 2}})"); }),
            "p.json: start.arm: is given twice");
  // The same key in two different objects is fine.
  EXPECT_NO_THROW(
      r.parseText(R"({"start": {"arm": 1}, "goal": {"arm": 2}, "x": [{"a": 1}, {"a": 2}]})"));
}

TEST(JsonReader, RefusesBrokenOrDeeplyNestedText) {
  const JsonReader r("p.json");
  EXPECT_NE(messageOf([&] { r.parseText("{\"a\": "); }).find("not valid JSON"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              r.parseText(std::string(100, '[') + std::string(100, ']'));
            }).find("deeper than 64"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { r.parseText("[1e999]"); }).find("not valid JSON"), std::string::npos);
}

TEST(JsonReader, ReadsPosesNormalisingTheQuaternion) {
  const JsonReader r("p.json");
  const PoseData p = r.pose(
      r.parseText(R"({"position": [0.01, 0, 0], "orientation_wxyz": [2, 0, 0, 0]})"), "needle");
  EXPECT_DOUBLE_EQ(p.orientation_wxyz[0], 1.0);
  EXPECT_NE(messageOf([&] {
              r.pose(r.parseText(R"({"position": [0, 0, 0], "orientation_wxyz": [0, 0, 0, 0]})"),
                     "needle");
            }).find("needle.orientation_wxyz: quaternion has zero length"),
            std::string::npos);
}

TEST(ProblemFile, RefusesADuplicateKeyInAProblem) {
  const std::string text = R"({"start": {"arm": 2, "grasp": 0, "joints": [0, 0, 0.1, 0, 0, 0]},
    "goal": {"arm": 1, "grasp": 3, "joints": [0, 0, 0.1, 0, 0, 0]}, "seed": 1, "seed": 7})";
  EXPECT_EQ(messageOf([&] { readProblemText(text, "dup.json"); }),
            "dup.json: seed: is given twice");
}

TEST(ProblemFile, AStitchGoalSurvivesSaveAndLoad) {
  const std::string text = R"({"start": {"arm": 2, "grasp": 0, "joints": [0, 0, 0.1, 0, 0, 0]},
    "goal": {"stitch": {"entry": [-0.006, 0.01, -0.03], "exit": [0.006, 0.012, -0.03],
                        "normal": [0, 0, 2]}, "arm": 2, "grasp": 100}, "seed": 3})";
  const Problem p = readProblemText(text, "stitch.json");
  ASSERT_EQ(std::string(p.goal->task()), "stitch");
  const StitchGoal& g = p.goalAs<StitchGoal>();
  EXPECT_EQ(g.arm, 2);
  EXPECT_EQ(g.grasp, 100);
  // Kept as given: the drive normalises it, and a zero one is refused with the stitch checks.
  EXPECT_TRUE(g.spec.normal.isApprox(Eigen::Vector3d(0, 0, 2)));
  const fs::path f = fs::temp_directory_path() / ("nr_stitch_" + std::to_string(::getpid()));
  writeProblem(f.string(), p);
  const Problem q = readProblem(f.string());
  fs::remove(f);
  const StitchGoal& h = q.goalAs<StitchGoal>();
  EXPECT_EQ(h.arm, 2);
  EXPECT_EQ(h.grasp, 100);
  EXPECT_TRUE(h.spec.entry.isApprox(g.spec.entry, 1e-12));
  EXPECT_TRUE(h.spec.exit.isApprox(g.spec.exit, 1e-12));
  EXPECT_TRUE(h.spec.normal.isApprox(g.spec.normal, 1e-12));
  EXPECT_EQ(q.seed, 3u);
}

TEST(PlanFile, ADriveMotionSurvivesWriteAndRead) {
  Plan plan;
  plan.solved = true;
  plan.handoffs_needed = 0;
  HybridState a, b;
  a.held = b.held = HeldBy{2, 106};
  b.needle.translation() = Eigen::Vector3d(0.001, 0.002, -0.03);
  plan.waypoints = {a, b};
  Motion m;
  m.type = Motion::Type::kDrive;
  m.from = 0;
  m.to = 1;
  m.held = a.held;
  m.stitch.entry = Eigen::Vector3d(-0.006, 0.01, -0.03);
  m.stitch.exit = Eigen::Vector3d(0.006, 0.01, -0.03);
  for (int k = 0; k < 3; ++k) {
    TrajectorySample s;
    s.t = 0.1 * k;
    s.grasp[1] = 106;
    s.needle_in_tissue = k == 1;
    m.trajectory.push_back(s);
  }
  m.events = {{0.0, "pre_drive"}, {0.1, "tip_at_exit"}};
  plan.motions = {m};
  const Plan back = parsePlan(planToJson(plan), "plan.json", 148);
  ASSERT_EQ(back.motions.size(), 1u);
  const Motion& d = back.motions[0];
  EXPECT_EQ(d.type, Motion::Type::kDrive);
  EXPECT_EQ(d.held, m.held);
  EXPECT_TRUE(d.stitch.entry.isApprox(m.stitch.entry));
  EXPECT_TRUE(d.stitch.exit.isApprox(m.stitch.exit));
  ASSERT_EQ(d.trajectory.size(), 3u);
  EXPECT_FALSE(d.trajectory[0].needle_in_tissue);
  EXPECT_TRUE(d.trajectory[1].needle_in_tissue);
  ASSERT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.events[1].second, "tip_at_exit");
  EXPECT_DOUBLE_EQ(d.events[1].first, 0.1);
}

using test::readFile;

TEST(AtomicFile, CommitReplacesTheFileWholeAndAnAbandonedWriteLeavesItAlone) {
  const fs::path dir = "atomic_test_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  writeFileAtomically(path, "first");
  EXPECT_EQ(readFile(path), "first");
  {
    AtomicFile f(path);
    std::ofstream(f.tempPath()) << "half-written";
    // Destroyed without commit(): as if the writer failed part-way.
  }
  EXPECT_EQ(readFile(path), "first") << "the old file is untouched";
  size_t entries = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1u) << "no temporary file left behind";
  {
    AtomicFile f(path);
    std::ofstream(f.tempPath()) << "second";
    f.commit();
  }
  EXPECT_EQ(readFile(path), "second");
  // What the system refuses is an environment error with its reason, not a bug.
  try {
    writeFileAtomically((dir / "no_such_dir" / "x.txt").string(), "x");
    ADD_FAILURE() << "a file in a missing folder was written";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/x.txt: No such file or directory"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(AtomicFile, WritabilityIsProbedWithoutTouchingTheUsersFiles) {
  fs::create_directories("probe_dir");
  std::ofstream("probe_dir/r.json") << "mine";
  std::ofstream("probe_dir/r.json.probe") << "mine too";
  EXPECT_EQ(unwritableFileProblem("probe_dir/r.json"), "");
  EXPECT_EQ(readFile("probe_dir/r.json"), "mine");
  EXPECT_EQ(readFile("probe_dir/r.json.probe"), "mine too");
  size_t entries = 0;
  for (auto it = fs::directory_iterator("probe_dir"); it != fs::directory_iterator(); ++it)
    ++entries;
  EXPECT_EQ(entries, 2u);
  EXPECT_EQ(unwritableFileProblem("probe_dir"), "is a folder, not a file");
  EXPECT_NE(unwritableFileProblem("probe_dir/r.json/under_a_file"), "");
  EXPECT_EQ(unwritableFolderProblem("probe_dir/made/here"), "");
  EXPECT_TRUE(fs::is_directory("probe_dir/made/here"));
}

TEST(InputFile, OnlyRegularFilesWithinTheBoundAreRead) {
  EXPECT_EQ(inputFileProblem("/dev/zero"), "is not a regular file (a device, a pipe or a socket)");
  ASSERT_EQ(::mkfifo("input_fifo", 0644), 0);
  // Opened without blocking: a FIFO with no writer is refused at once.
  EXPECT_EQ(inputFileProblem("input_fifo"), "is not a regular file (a device, a pipe or a socket)");
  EXPECT_EQ(inputFileProblem("."), "is a folder, not a file");
  EXPECT_EQ(inputFileProblem("no_such_input"), "no such file");
  std::ofstream("input_small") << "0123456789";
  EXPECT_EQ(inputFileProblem("input_small"), "");
  EXPECT_EQ(readInputFile("input_small"), "0123456789");
  EXPECT_EQ(inputFileProblem("input_small", 9), "is 0.0 MiB; an input file may be at most 0.0 MiB");
  try {
    readInputFile("/dev/urandom");
    ADD_FAILURE() << "a device was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/urandom: is not a regular file (a device, a pipe or a socket)");
  }
}

// A run's folder is replaced whole or not at all, never while another run writes it, and never
// when it holds something no run wrote.
TEST(RunFolder, ACommittedRunReplacesTheFolderWholeAndAnAbandonedOneLeavesIt) {
  fs::remove_all("runs");
  {
    RunFolder first("runs/out", "--out");
    EXPECT_TRUE(fs::is_directory(first.staging()));
    EXPECT_FALSE(fs::exists("runs/out"));  // nothing in place before the commit
    std::ofstream(first.staging() / "plan.json") << "first";
    std::ofstream(first.staging() / "report.json") << "{\"files\": [\"plan.json\", \"notes.txt\"]}";
    std::ofstream(first.staging() / "notes.txt") << "listed";
    first.commit();
  }
  EXPECT_EQ(readFile("runs/out/plan.json"), "first");
  {
    RunFolder second("runs/out", "--out");
    std::ofstream(second.staging() / "plan.json") << "second";
    // Abandoned (an error, a signal): the first run stays, whole.
  }
  EXPECT_EQ(readFile("runs/out/plan.json"), "first");
  EXPECT_EQ(readFile("runs/out/notes.txt"), "listed");
  {
    RunFolder third("runs/out", "--out");
    std::ofstream(third.staging() / "report.json") << "{}";
    third.commit();
  }
  EXPECT_FALSE(fs::exists("runs/out/plan.json")) << "nothing of the first run is left";
  EXPECT_EQ(readFile("runs/out/report.json"), "{}");
  size_t entries = 0;
  for (auto it = fs::directory_iterator("runs"); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1u) << "no staged folder or lock left beside it";
}

TEST(RunFolder, ABusyOrForeignFolderIsRefusedAndLeftAsItIs) {
  fs::remove_all("runs2");
  {
    RunFolder holder("runs2/out", "--out");
    try {
      RunFolder second("runs2/out", "--out");
      ADD_FAILURE() << "two runs hold one folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is in use by PID " + std::to_string(::getpid())),
                std::string::npos)
          << e.what();
    }
  }
  fs::create_directories("runs2/mine");
  std::ofstream("runs2/mine/thesis.tex") << "years of work";
  EXPECT_EQ(foreignEntries("runs2/mine"), std::vector<std::string>{"thesis.tex"});
  try {
    RunFolder refused("runs2/mine", "--out");
    ADD_FAILURE() << "a folder of the user's was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thesis.tex"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readFile("runs2/mine/thesis.tex"), "years of work");
  std::ofstream("runs2/a_file") << "x";
  EXPECT_THROW(RunFolder("runs2/a_file", "--out"), InputError);
  EXPECT_THROW(RunFolder("runs2/a_file/under", "--out"), InputError);
}

// An output is renamed into place, which replaces whatever has its name: a device, a FIFO or a
// link there is refused (bad input) and left as it is, when the run begins and again at commit.
TEST(AtomicFile, ADeviceAFifoOrALinkIsNeverReplaced) {
  fs::remove_all("special");
  fs::create_directories("special");
  ASSERT_EQ(::mkfifo("special/fifo", 0644), 0);
  fs::create_symlink("/proc/self/fd/1", "special/stdout_link");
  fs::create_symlink("fifo", "special/fifo_link");
  std::vector<std::string> names = {"special/fifo", "special/stdout_link", "special/fifo_link"};
  // Root may make a device node of its own (/dev/null's numbers); others skip that part.
  if (::mknod("special/null", S_IFCHR | 0666, ::makedev(1, 3)) == 0)
    names.push_back("special/null");
  for (const std::string& n : names) {
    EXPECT_NE(unwritableFileProblem(n).find("renamed into place"), std::string::npos) << n;
    EXPECT_THROW(writeFileAtomically(n, "x"), InputError) << n;
  }
  struct stat st {};
  ASSERT_EQ(::lstat("special/fifo", &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(fs::is_symlink("special/stdout_link"));
  EXPECT_EQ(fs::read_symlink("special/stdout_link"), "/proc/self/fd/1");
  if (names.size() == 4) {
    ASSERT_EQ(::lstat("special/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
  EXPECT_NE(unwritableFileProblem("/dev/null"), "");
  size_t entries = 0;
  for (auto it = fs::directory_iterator("special"); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, names.size()) << "no temporary left beside them";
}

// A run inside a folder that another run writes now would be deleted by that run's commit.
TEST(RunFolder, AFolderInsideOneInUseIsRefused) {
  fs::remove_all("nest");
  RunFolder outer("nest/A", "--out");
  const std::string inner = messageOf([] { RunFolder("nest/A/sub", "--out"); });
  EXPECT_NE(inner.find("lies inside " + fs::absolute("nest/A").string()), std::string::npos)
      << "a run under a folder in use: " << inner;
  EXPECT_THROW(RunFolder("nest/A/deeper/sub", "--out"), InputError);
  EXPECT_FALSE(fs::exists("nest/A"));
  std::ofstream(outer.staging() / "report.json") << "{}";
  outer.commit();
  // Once the run there has ended, a folder inside is an ordinary (new) one.
}

// Beside the folder, a run removes only what it wrote, or what a dead run's lock says was that
// run's: a user's files of similar names are never touched.
TEST(RunFolder, OnlyARunsOwnLockAndStagedFoldersAreRemoved) {
  fs::remove_all("beside");
  fs::create_directories("beside/.oK.new.123");
  fs::create_directories("beside/.oK.new.77.old");
  std::ofstream("beside/.oK.new.123/notes") << "mine";
  std::ofstream("beside/.oK.lock") << "my lock file";
  const std::string refused = messageOf([] { RunFolder("beside/oK", "--out"); });
  EXPECT_NE(refused.find(".oK.lock exists and is no run's lock"), std::string::npos)
      << "a user's .oK.lock: " << refused;
  EXPECT_EQ(readFile("beside/.oK.lock"), "my lock file");
  fs::remove("beside/.oK.lock");
  // A run killed (SIGKILL) with PID 4242 left its lock and its staged folder.
  std::ofstream("beside/.oK.lock") << "needle-regrasp run lock\n4242\n";
  fs::create_directories("beside/.oK.new.4242/frames");
  {
    RunFolder run("beside/oK", "--out");
    EXPECT_FALSE(fs::exists("beside/.oK.new.4242"));
    EXPECT_NE(readFile("beside/.oK.lock").find(std::to_string(::getpid())), std::string::npos);
    std::ofstream(run.staging() / "report.json") << "{}";
    run.commit();
  }
  EXPECT_EQ(readFile("beside/.oK.new.123/notes"), "mine");
  EXPECT_TRUE(fs::is_directory("beside/.oK.new.77.old"));
  EXPECT_FALSE(fs::exists("beside/.oK.lock"));
  EXPECT_TRUE(fs::exists("beside/oK/report.json"));
}

// A second signal ends the process at once: what it removes is every temporary in use.
TEST(ExitCleanup, RemovesTheRegisteredTemporariesAndOnlyThose) {
  fs::remove_all("cleanup");
  fs::create_directories("cleanup/staged/frames");
  std::ofstream("cleanup/staged/frames/a.png") << "x";
  std::ofstream("cleanup/staged/plan.json") << "x";
  std::ofstream("cleanup/temp") << "x";
  std::ofstream("cleanup/kept") << "x";
  {
    ExitCleanup folder("cleanup/staged", ExitCleanup::Kind::kFolder);
    ExitCleanup file("cleanup/temp", ExitCleanup::Kind::kFile);
    ExitCleanup released("cleanup/kept", ExitCleanup::Kind::kFile);
    released.release();
    ExitCleanup::removeAll();
  }
  EXPECT_FALSE(fs::exists("cleanup/staged"));
  EXPECT_FALSE(fs::exists("cleanup/temp"));
  EXPECT_TRUE(fs::exists("cleanup/kept"));
}

}  // namespace
}  // namespace nr
