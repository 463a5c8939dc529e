// regrasp-bench as a user runs it: a few trials per case, its JSON, OMPL log (read back by
// OMPL's own ompl_benchmark_statistics when installed), figure and problem files; the same
// results with one thread or two; Ctrl-C keeps the finished trials. No timing assertions.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <ompl/config.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "benchmark/trial_runner.h"
#include "grasps/handoff_rules.h"
#include "io/paths.h"
#include "read_file.h"
#include "tasks/goals.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "tasks/regrasp/regrasp_results.h"
#include "tasks/stitch/stitch_bench.h"
#include "tasks/stitch/stitch_task.h"
#include "tasks/suture/suture_bench.h"
#include "tasks/suture/suture_task.h"
#include "world/query_cost.h"

namespace nr {
namespace fs = std::filesystem;
using nlohmann::json;

std::string bench() { return std::string(NR_TOOL_DIR) + "/regrasp-bench"; }

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json readJson(const std::string& p) {
  std::ifstream in(p);
  return json::parse(in);
}

TEST(RegraspBench, SmallRunWritesWellFormedResultsLogFigureAndProblems) {
  fs::remove_all("bench_small");
  fs::create_directories("bench_small");
  ASSERT_EQ(
      sh(bench() + " --trials 2 --handoffs 1,3 --config both --seed 4 --out bench_small/r.json"
                   " --ompl-log bench_small/r.log --plot bench_small/r.svg --write-problems "
                   "bench_small/problems"
                   " > bench_small/stdout.txt 2>&1"),
      0);
  const json r = readJson("bench_small/r.json");
  EXPECT_EQ(r["format"], "needle-regrasp-bench/1");
  EXPECT_EQ(r["config"], "both");
  EXPECT_EQ(r["seed"], 4);
  ASSERT_EQ(r["cases"].size(), 4u);  // 2 configs x 2 cases
  for (const auto& c : r["cases"]) {
    EXPECT_EQ(c["trials"], 2);
    for (const char* k : {"handoffs", "successes", "mean_s", "std_s", "min_s", "median_s", "p95_s",
                          "max_s", "mean_tree_nodes", "mean_validity_checks", "executed_ok"})
      EXPECT_TRUE(c.contains(k)) << k;
    EXPECT_LE(c["successes"].get<int>(), 2);
    // The cost model's overhead: the share of the mean beyond the queries' floor, given only
    // when every trial was solved.
    EXPECT_GT(c["cost_floor_s"].get<double>(), 0);
    if (c["successes"] == c["trials"]) {
      const double mean = c["mean_s"], floor = c["cost_floor_s"];
      EXPECT_NEAR(c["overhead_share"].get<double>(), 1 - floor / mean, 1e-12);
    } else {
      EXPECT_TRUE(c["overhead_share"].is_null());
    }
  }
  EXPECT_NE(test::readFile("bench_small/stdout.txt").find("% of it beyond the queries"),
            std::string::npos);
  EXPECT_EQ(r["trials"].size(), 8u);
  const std::string svg = test::readFile("bench_small/r.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Problem files written by the generator load and need exactly their case's handoffs.
  int files = 0;
  for (const auto& e : fs::directory_iterator("bench_small/problems")) {
    const Problem p = readProblem(e.path().string());
    const int n = e.path().filename().string()[8] - '0';  // "handoffsN_..."
    EXPECT_EQ(handoffCount(GraspSet::paper(), {p.start.arm, p.start.grasp},
                           {regraspGoalOf(p).arm, regraspGoalOf(p).grasp}),
              n);
    ++files;
  }
  EXPECT_EQ(files, 4);
  // The OMPL log: structure, and OMPL's own reader when it is installed.
  std::ifstream log("bench_small/r.log");
  std::string first;
  std::getline(log, first);
  // The version of the OMPL this was built with, not a number written into the writer.
  EXPECT_EQ(first, "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." +
                       std::to_string(OMPL_MINOR_VERSION) + "." +
                       std::to_string(OMPL_PATCH_VERSION));
  if (fs::exists("/usr/bin/ompl_benchmark_statistics")) {
    fs::remove("bench_small/r.db");
    ASSERT_EQ(sh("ompl_benchmark_statistics bench_small/r.log -d bench_small/r.db > "
                 "bench_small/stats.txt 2>&1"),
              0)
        << "OMPL's reader rejected the log";
    ASSERT_EQ(sh("python3 -c \"import sqlite3,sys; c=sqlite3.connect('bench_small/r.db');"
                 "n=c.execute('select count(*) from runs').fetchone()[0];"
                 "p=c.execute('select count(*) from plannerConfigs').fetchone()[0];"
                 "sys.exit(0 if (n,p)==(8,4) else 1)\""),
              0)
        << "8 runs of 4 planner entries in the database";
  } else {
    GTEST_LOG_(WARNING) << "ompl_benchmark_statistics not installed: log checked structurally only";
  }
}

// The noise sweep: every level closed and open loop on the same problems, its JSON and figure.
TEST(RegraspBench, ANoiseSweepWritesOneEntryPerLevelAndModeAndItsFigure) {
  fs::remove_all("bench_sweep");
  fs::create_directories("bench_sweep");
  ASSERT_EQ(sh(bench() + " --trials 2 --handoffs 1 --execute --noise-sweep 0,2 --out "
                         "bench_sweep/s.json --plot bench_sweep/s.svg > bench_sweep/out.txt "
                         "2> bench_sweep/err.txt"),
            0)
      << test::readFile("bench_sweep/err.txt");
  const json r = readJson("bench_sweep/s.json");
  EXPECT_EQ(r["format"], "needle-regrasp-noise-sweep/1");
  ASSERT_EQ(r["levels"].size(), 4u);
  const std::vector<std::pair<double, std::string>> want{
      {0, "closed"}, {0, "open"}, {2, "closed"}, {2, "open"}};
  for (size_t i = 0; i < 4; ++i) {
    const json& e = r["levels"][i];
    EXPECT_EQ(e["level"].get<double>(), want[i].first);
    EXPECT_EQ(e["mode"], want[i].second);
    EXPECT_EQ(e["grasp_noise"][1].get<double>(), 5 * want[i].first);
    ASSERT_EQ(e["cases"].size(), 1u);
    EXPECT_EQ(e["cases"][0]["trials"], 2);
    for (const char* key : {"misses", "replans", "drops", "mean_replan_s", "executed_ok"})
      EXPECT_TRUE(e["cases"][0].contains(key)) << key;
    // Open loop never replans; closed loop replans at least after the start's observation.
    if (want[i].second == "open") {
      EXPECT_EQ(e["cases"][0]["replans"], 0);
    }
  }
  const std::string svg = test::readFile("bench_sweep/s.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("1 handoffs, closed"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(test::readFile("bench_sweep/out.txt").find("grasp noise sweep"), std::string::npos);
  fs::remove_all("bench_sweep");
}

TEST(RegraspBench, BadFlagsAreRefused) {
  EXPECT_EQ(sh(bench() + " --handoffs 4 > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --config fast > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --trials 0 > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --trials 1 --out /nonexistent/dir/r.json > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --help > /dev/null 2>&1"), 0);
  // The noise is in execution; a sweep sets the grasp noise itself.
  EXPECT_EQ(sh(bench() + " --trials 1 --grasp-noise 0.5,2 > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --trials 1 --noise-sweep 0,1 > /dev/null 2>&1"), 2);
  EXPECT_EQ(sh(bench() + " --trials 1 --execute --noise-sweep 1,0.5 > /dev/null 2>&1"), 2);
  EXPECT_EQ(
      sh(bench() + " --trials 1 --execute --noise-sweep 0,1 --grasp-noise 1,2 > /dev/null 2>&1"),
      2);
  EXPECT_EQ(sh(bench() + " --trials 1 --execute --suture --noise-sweep 0,1 > /dev/null 2>&1"), 2);
  // Time limits that mean nothing, or past a day (a deadline from 1e308 s overflows), are
  // refused as simulate-and-verify refuses them; so are outputs that cannot be written, before
  // the first trial (a folder named as the results file, a folder for problems under a file).
  std::ofstream("bench_a_file") << "x";
  struct Row {
    std::string args, says;
  };
  for (const Row& row : std::vector<Row>{
           {"--time-limit nan", "--time-limit: must be a number of seconds in (0, 86400]"},
           {"--time-limit inf", "(0, 86400]"},
           {"--time-limit 1e10", "(0, 86400]"},
           {"--time-limit -1", "(0, 86400]"},
           {"--out " + fs::current_path().string(), "is a folder, not a file"},
           {"--plot bench_a_file/p.svg", "--plot"},
           {"--write-problems bench_a_file/problems", "--write-problems"}}) {
    const int code =
        sh("timeout 60 " + bench() + " --trials 1 " + row.args + " > /dev/null 2> bench_bad.txt");
    const std::string err = test::readFile("bench_bad.txt");
    EXPECT_EQ(code, 2) << row.args << ": " << err;
    EXPECT_NE(err.find(row.says), std::string::npos) << row.args << ": " << err;
    // Refused before any trial ran: no table printed, nothing written.
    EXPECT_EQ(err.find("trials"), std::string::npos) << row.args << ": " << err;
  }
}

TEST(RegraspBench, TwoThreadsGiveTheSameResultsAsOneApartFromTiming) {
  fs::create_directories("bench_threads");
  const std::string common = " --trials 3 --config default --seed 9 --execute";
  ASSERT_EQ(sh(bench() + common + " --threads 1 --out bench_threads/t1.json > /dev/null 2>&1"), 0);
  ASSERT_EQ(sh(bench() + common + " --threads 2 --out bench_threads/t2.json > /dev/null 2>&1"), 0);
  json a = readJson("bench_threads/t1.json")["trials"],
       b = readJson("bench_threads/t2.json")["trials"];
  ASSERT_EQ(a.size(), 9u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    a[i].erase("time_s");
    b[i].erase("time_s");
    EXPECT_EQ(a[i], b[i]) << i;
  }
}

// A stopped benchmark prints the trials it finished and writes none of its files: each keeps the
// previous complete run's contents, and no temporary file is left beside them.
TEST(RegraspBench, CtrlCOrSigtermStopsCleanlyKeepingThePreviousOutputs) {
  fs::create_directories("bench_sigint");
  ASSERT_EQ(std::system((bench() + " --trials 1 --handoffs 1 --out bench_sigint/r.json --plot "
                                   "bench_sigint/p.svg > /dev/null 2>&1")
                            .c_str()),
            0);
  const std::string before = test::readFile("bench_sigint/r.json");
  const std::string plot_before = test::readFile("bench_sigint/p.svg");
  for (const int sig : {SIGINT, SIGTERM}) {
    fs::remove_all("bench_sigint_problems");
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int fd = ::open("bench_sigint/stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      const std::string b = bench();
      execl(b.c_str(), b.c_str(), "--trials", "100000", "--out", "bench_sigint/r.json", "--plot",
            "bench_sigint/p.svg", "--write-problems", "bench_sigint_problems",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Stop it once a trial has finished, whatever the machine's speed: on one thread, trial k's
    // problem file is written as it starts, so a second file means the first trial is done. (A
    // fixed wait failed under the sanitizers on a loaded machine.)
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    auto started = [] {
      std::error_code ec;
      int n = 0;
      for (auto it = fs::directory_iterator("bench_sigint_problems", ec);
           !ec && it != fs::directory_iterator(); ++it)
        ++n;
      return n;
    };
    while (started() < 3 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_EQ(test::readFile("bench_sigint/r.json"), before);
    EXPECT_EQ(test::readFile("bench_sigint/p.svg"), plot_before);
    // The finished trials are printed: a table row with some successes.
    const std::string printed = test::readFile("bench_sigint/stdout.txt");
    EXPECT_NE(printed.find("default  1 handoff"), std::string::npos) << printed;
    for (const auto& e : fs::directory_iterator("bench_sigint")) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name == "r.json" || name == "p.svg" || name == "stdout.txt") << name;
    }
  }
}

// The cost model's states each carry their own allowed contacts: a state held by PSM2 is queried
// with PSM2's jaws allowed at the needle (once, every state was queried as held by PSM1, so
// nearly every PSM2 state "collided" at its own jaws and the query cost was that of an early
// exit). Both holders' states are mostly collision-free, and the query agrees with the rule.
TEST(CostModel, StatesAreQueriedWithTheirOwnHoldersContacts) {
  auto scene = SceneModel::load(defaultScenePath());
  World world(scene, GraspSet::paper());
  const std::vector<WorldSample> samples = costModelSamples(world, 400, 12345);
  int held[2] = {0, 0}, colliding[2] = {0, 0};
  SceneQuery query(world.scene);
  for (const WorldSample& s : samples) {
    const int h = s.holder();
    ASSERT_NE(h, 0);
    ++held[h - 1];
    const bool hit = query.inCollision(s);
    colliding[h - 1] += hit;
    EXPECT_EQ(hit, world.check(query, s, true).fault == Fault::kCollision);
  }
  for (int a = 0; a < 2; ++a) {
    EXPECT_GT(held[a], 100);
    EXPECT_LT(colliding[a], held[a] / 2) << "PSM" << a + 1 << "'s states";
  }
  const QueryCost cost = measureQueryCost(world, samples);
  EXPECT_GT(cost.clearance_query_us, 0);
  EXPECT_GT(cost.distance_query_us, 0);
  EXPECT_GT(cost.full_query_us, 0);
}

// --problems runs the given files: the same problems as the run that wrote them, each trial
// naming its file; folders and files that cannot be used are refused before any work.
TEST(RegraspBench, GivenProblemFilesAreRunAndBadOnesRefused) {
  fs::remove_all("bench_given");
  fs::create_directories("bench_given");
  ASSERT_EQ(sh(bench() + " --trials 2 --handoffs 1,2 --seed 6 --config default "
                         "--write-problems bench_given/problems --out bench_given/drawn.json"
                         " > /dev/null 2>&1"),
            0);
  ASSERT_EQ(sh(bench() + " --problems bench_given/problems --handoffs 1,2 --config default"
                         " --planner-threads 2 --out bench_given/given.json > bench_given/out.txt"
                         " 2>&1"),
            0);
  const json drawn = readJson("bench_given/drawn.json"), given = readJson("bench_given/given.json");
  ASSERT_EQ(given["trials"].size(), 4u);
  EXPECT_EQ(given["planner_threads"], 2);
  EXPECT_EQ(given["problems"], "bench_given/problems");
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(given["trials"][i]["handoffs_needed"], drawn["trials"][i]["handoffs_needed"]);
    EXPECT_EQ(given["trials"][i]["planner_seed"], drawn["trials"][i]["planner_seed"]) << i;
    EXPECT_NE(given["trials"][i]["problem_file"].get<std::string>().find("bench_given/problems/"),
              std::string::npos);
    EXPECT_TRUE(given["trials"][i]["solved"].get<bool>());
  }
  for (const auto& c : given["cases"]) EXPECT_GT(c["mean_scene_queries"].get<double>(), 0);
  EXPECT_GT(given["scene_query_us"].get<double>(), 0);
  EXPECT_GT(given["full_query_us"].get<double>(), 0);

  EXPECT_EQ(sh(bench() + " --problems bench_given/no_such_dir > bench_given/e1.txt 2>&1"), 2);
  fs::create_directories("bench_given/empty");
  EXPECT_EQ(sh(bench() + " --problems bench_given/empty > bench_given/e2.txt 2>&1"), 2);
  fs::create_directories("bench_given/broken");
  std::ofstream("bench_given/broken/a.json") << "{\"start\": 5}";
  EXPECT_EQ(sh(bench() + " --problems bench_given/broken > bench_given/e3.txt 2>&1"), 2);
  const std::string e3 = test::readFile("bench_given/e3.txt");
  EXPECT_NE(e3.find("bench_given/broken/a.json"), std::string::npos) << e3;
  EXPECT_EQ(sh(bench() + " --planner-threads 0 > /dev/null 2>&1"), 2);
  // A problem that is a link to a device is refused, not read forever.
  fs::create_directories("bench_given/device");
  fs::create_symlink("/dev/zero", "bench_given/device/zero.json");
  EXPECT_EQ(
      sh("timeout 60 " + bench() + " --problems bench_given/device > bench_given/e4.txt 2>&1"), 2);
  const std::string e4 = test::readFile("bench_given/e4.txt");
  EXPECT_NE(e4.find("zero.json: is not a regular file"), std::string::npos) << e4;
}

}  // namespace nr

namespace nr {

TEST(StitchBench, RandomStitchesAreOnThePadWithinTheirBoundsAndRepeatPerSeed) {
  World w(SceneModel::load(sutureScenePath()), GraspSet::paper());
  const TissuePad& pad = *w.scene->tissuePad();
  const Eigen::Vector3d centre = pad.top;
  std::vector<Eigen::Vector3d> first;
  int along_x = 0;
  for (int t = 0; t < 40; ++t) {
    const Problem p = drawStitch(w, 100 + t);
    const StitchGoal& g = p.goalAs<StitchGoal>();
    const StitchSpec& s = g.spec;
    const double bite = (s.exit - s.entry).norm();
    EXPECT_GE(bite, 0.008 - 1e-12);
    EXPECT_LE(bite, 0.016 + 1e-12);
    for (const Eigen::Vector3d& q : {s.entry, s.exit}) {
      EXPECT_NEAR(pad.height(q), 0, 1e-12);
      EXPECT_LE((q - centre).norm(), 0.020 + 1e-12);
    }
    EXPECT_EQ(g.arm, 0);  // the choice is the planner's
    SceneQuery query(w.scene);
    EXPECT_TRUE(
        w.check(query, w.holding(HeldBy{p.start.arm, p.start.grasp}, *p.start.joints,
                                 w.needleFromJoints(p.start.arm, *p.start.joints, p.start.grasp)))
            .ok());
    first.push_back(s.entry);
    along_x += (s.exit - s.entry).x() > 0;
  }
  EXPECT_TRUE(drawStitch(w, 100).goalAs<StitchGoal>().spec.entry.isApprox(first[0]));
  // Directions cover the plane: about half run along +x (a fair coin: 40 draws land within
  // 8..32 with probability above 0.9999).
  EXPECT_GE(along_x, 8);
  EXPECT_LE(along_x, 32);
  World plain(SceneModel::load(defaultScenePath()), GraspSet::paper());
  EXPECT_THROW(drawStitch(plain, 1), std::invalid_argument);
}

TEST(StitchBench, BitesAreDrawnInTheRangeGivenAndARangeOutsideAStitchsIsRefused) {
  fs::remove_all("bench_bites");
  fs::create_directories("bench_bites");
  ASSERT_EQ(sh(bench() + " --stitch --bites 18,20 --trials 4 --seed 1 --out bench_bites/r.json "
                         "> bench_bites/stdout.txt 2>&1"),
            0);
  const json r = readJson("bench_bites/r.json");
  ASSERT_EQ(r["trials"].size(), 4u);
  for (const auto& t : r["trials"]) {
    EXPECT_GE(t["bite_mm"].get<double>(), 18 - 1e-9);
    EXPECT_LE(t["bite_mm"].get<double>(), 20 + 1e-9);
  }
  EXPECT_NE(test::readFile("bench_bites/stdout.txt").find("bites 18-20 mm"), std::string::npos);
  for (const char* f : {" --stitch --bites 5,20", " --stitch --bites 12,10", " --stitch --bites 6",
                        " --stitch --bites 6,21", " --suture --bites 6,20", " --bites 6,20"}) {
    EXPECT_EQ(sh(bench() + " --trials 1" + f + " > /dev/null 2> bench_bites/flag.err"), 2) << f;
    EXPECT_NE(test::readFile("bench_bites/flag.err").find("--bites"), std::string::npos) << f;
  }
}

TEST(StitchBench, SmallRunPlansExecutesVerifiesAndWritesItsResults) {
  fs::remove_all("bench_stitch");
  fs::create_directories("bench_stitch");
  ASSERT_EQ(sh(bench() + " --stitch --trials 3 --seed 2 --execute --out bench_stitch/r.json "
                         "--write-problems bench_stitch/problems > bench_stitch/stdout.txt 2>&1"),
            0);
  const json r = readJson("bench_stitch/r.json");
  EXPECT_EQ(r["format"], "needle-regrasp-stitch-bench/1");
  ASSERT_EQ(r["trials"].size(), 3u);
  int verified = 0;
  for (const auto& t : r["trials"]) {
    if (t["infeasible"].get<bool>()) {
      EXPECT_NE(t["failure"].get<std::string>().find("no arm and grasp can drive"),
                std::string::npos);
      continue;
    }
    EXPECT_GE(t["holders_feasible"].get<int>(), 1);
    EXPECT_GT(t["drive_margin"].get<double>(), 0);
    EXPECT_NEAR(
        t["time_s"].get<double>(),
        t["choice_s"].get<double>() + t["regrasp_s"].get<double>() + t["drive_s"].get<double>(),
        1e-9);
    EXPECT_TRUE(t["solved"].get<bool>());
    if (t.value("verified", false)) {
      ++verified;
      for (const char* k : {"entry_error_mm", "exit_error_mm", "max_off_circle_mm"}) {
        EXPECT_GT(t[k].get<double>(), 0) << k;
        EXPECT_LE(t[k].get<double>(), 0.5) << k;
      }
    }
  }
  EXPECT_GE(verified, 2);
  EXPECT_EQ(r["verified"], verified);
  // The problems written replay as stitch problems.
  int files = 0;
  for (const auto& e : fs::directory_iterator("bench_stitch/problems")) {
    EXPECT_EQ(std::string(readProblem(e.path().string()).goal->task()), "stitch");
    ++files;
  }
  EXPECT_EQ(files, 3);
  const std::string out = test::readFile("bench_stitch/stdout.txt");
  for (const char* says : {"holders feasible per stitch", "chosen drive margin",
                           "planning time, ms", "tip from the entry", "executed and verified"})
    EXPECT_NE(out.find(says), std::string::npos) << says;
}

TEST(StitchBench, FlagsThatDoNotApplyAreRefused) {
  for (const char* f :
       {" --problems .", " --config both", " --handoffs 1", " --plot x.svg", " --ompl-log x.log"}) {
    EXPECT_EQ(sh(bench() + " --stitch --trials 1" + f + " > /dev/null 2> bench_stitch_flag.err"), 2)
        << f;
    const std::string err = test::readFile("bench_stitch_flag.err");
    EXPECT_NE(err.find("does not apply with --stitch"), std::string::npos) << f << err;
  }
}

TEST(StitchBench, GivenProblemsRefuseAStitchProblem) {
  fs::remove_all("bench_stitch_given");
  fs::create_directories("bench_stitch_given");
  fs::copy_file(sourceDir() + "/scenes/problems/stitch_example.json", "bench_stitch_given/a.json");
  // Its scene is named relative to its own folder: give it whole.
  std::ifstream in("bench_stitch_given/a.json");
  json p = json::parse(in);
  in.close();
  p["scene"] = sutureScenePath();
  std::ofstream("bench_stitch_given/a.json") << p.dump();
  EXPECT_EQ(sh(bench() + " --problems bench_stitch_given > /dev/null 2> bench_stitch_given.err"),
            2);
  const std::string err = test::readFile("bench_stitch_given.err");
  EXPECT_NE(err.find("is a stitch problem"), std::string::npos) << err;
}

TEST(SutureBench, RandomWoundsAreOnThePadWithinTheirBoundsAndRepeatPerSeed) {
  World w(SceneModel::load(sutureScenePath()), GraspSet::paper());
  const TissuePad& pad = *w.scene->tissuePad();
  int along_x = 0;
  for (int t = 0; t < 40; ++t) {
    const Problem p = drawSuture(w, 300 + t);
    const SutureGoal& g = p.goalAs<SutureGoal>();
    ASSERT_TRUE(g.wound);
    const SutureGoal::Wound& wound = *g.wound;
    const std::vector<ThrowGoal>& throws = g.throws;
    ASSERT_EQ(throws.size(), 4u);
    const Eigen::Vector3d mid = 0.5 * (wound.from + wound.to);
    EXPECT_LE((mid - pad.top).norm(), 0.015 + 1e-12);
    EXPECT_GE(wound.bite, 0.008 - 1e-12);
    EXPECT_LE(wound.bite, 0.012 + 1e-12);
    const Eigen::Vector3d d = (wound.to - wound.from).normalized(), side = pad.normal.cross(d);
    for (size_t i = 0; i < throws.size(); ++i) {
      const StitchSpec& s = throws[i].spec;
      const Eigen::Vector3d centre = 0.5 * (s.entry + s.exit);
      EXPECT_NEAR((s.exit - s.entry).norm(), wound.bite, 1e-12);
      EXPECT_GT(side.dot(s.entry - centre), 0) << "every entry on one side of the wound";
      for (const Eigen::Vector3d& q : {s.entry, s.exit}) EXPECT_NEAR(pad.height(q), 0, 1e-12);
      if (i == 0) continue;
      const double spacing =
          (centre - 0.5 * (throws[i - 1].spec.entry + throws[i - 1].spec.exit)).norm();
      EXPECT_GE(spacing, 0.004 - 1e-12);
      EXPECT_LE(spacing, 0.008 + 1e-12);
    }
    along_x += std::abs(d.x()) > std::abs(d.y());
  }
  EXPECT_TRUE(drawSuture(w, 300).goalAs<SutureGoal>().wound->from.isApprox(
      drawSuture(w, 300).goalAs<SutureGoal>().wound->from));
  // Directions cover the plane (a fair coin: 40 draws land within 8..32 with probability above
  // 0.9999).
  EXPECT_GE(along_x, 8);
  EXPECT_LE(along_x, 32);
}

TEST(SutureBench, SmallRunPlansExecutesVerifiesAndWritesItsResults) {
  fs::remove_all("bench_suture");
  fs::create_directories("bench_suture");
  ASSERT_EQ(sh(bench() + " --suture --throws 2 --trials 3 --seed 3 --execute --out "
                         "bench_suture/r.json --write-problems bench_suture/problems > "
                         "bench_suture/stdout.txt 2>&1"),
            0);
  const json r = readJson("bench_suture/r.json");
  EXPECT_EQ(r["format"], "needle-regrasp-suture-bench/1");
  ASSERT_EQ(r["trials"].size(), 3u);
  int verified = 0, infeasible = 0, regrips = 0;
  for (const auto& t : r["trials"]) {
    EXPECT_EQ(t["throws"], 2);
    regrips += t.value("regrips", 0);
    if (t["infeasible"].get<bool>()) {
      ++infeasible;
      EXPECT_GE(t["infeasible_throw"].get<int>(), 1);
      EXPECT_NE(t["failure"].get<std::string>().find("no (driver, puller) pair"),
                std::string::npos);
      continue;
    }
    EXPECT_TRUE(t["solved"].get<bool>());
    EXPECT_EQ(t["psi_out"].size(), 2u);
    EXPECT_NEAR(t["time_s"].get<double>(),
                t["choice_s"].get<double>() + t["regrasp_s"].get<double>() +
                    t["drive_s"].get<double>() + t["pull_s"].get<double>(),
                1e-9);
    if (!t.value("verified", false)) continue;
    ++verified;
    EXPECT_EQ(t["throws_verified"], 2);
    for (const char* k :
         {"entry_error_mm", "exit_error_mm", "max_off_circle_mm", "pull_max_off_circle_mm"}) {
      EXPECT_GT(t[k].get<double>(), 0) << k;
      EXPECT_LE(t[k].get<double>(), 0.5) << k;
    }
    EXPECT_GE(t["pulled_height_mm"].get<double>(), 2.0);
  }
  // Seed 3's three wounds: two the arms can make (one of them only with re-grips in the tissue),
  // one with a throw they cannot.
  EXPECT_EQ(verified, 2);
  EXPECT_EQ(infeasible, 1);
  EXPECT_GE(regrips, 1);
  EXPECT_EQ(r["verified"], verified);
  EXPECT_EQ(r["infeasible"], infeasible);
  const std::string out = test::readFile("bench_suture/stdout.txt");
  for (const char* says : {"sutures: 2 feasible (1 infeasible wounds)", "throws completed 4 of 4",
                           "handoffs per throw", "planning time per suture, ms",
                           "infeasible wounds", "lowest needle point after a pull",
                           "re-grips per throw", "needle moved, the tissue holding"})
    EXPECT_NE(out.find(says), std::string::npos) << says;
  // The problems written run again, given, to the same choices.
  ASSERT_EQ(sh(bench() + " --suture --problems bench_suture/problems --out bench_suture/again.json"
                         " > /dev/null 2>&1"),
            0);
  const json again = readJson("bench_suture/again.json");
  ASSERT_EQ(again["trials"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again["trials"][i]["infeasible"], r["trials"][i]["infeasible"]) << i;
    EXPECT_EQ(again["trials"][i].value("psi_out", json()), r["trials"][i].value("psi_out", json()));
  }
}

TEST(SutureBench, FlagsThatDoNotApplyAreRefused) {
  for (const char* f :
       {" --suture --config both", " --suture --handoffs 1", " --suture --plot x.svg",
        " --suture --ompl-log x.log", " --suture --stitch", " --throws 3", " --suture --throws 9",
        " --suture --throws 0"}) {
    EXPECT_EQ(sh(bench() + " --trials 1" + f + " > /dev/null 2> bench_suture_flag.err"), 2) << f;
    EXPECT_FALSE(test::readFile("bench_suture_flag.err").empty()) << f;
  }
  // Given problems must be sutures, and a suture is no regrasp problem.
  fs::remove_all("bench_suture_given");
  fs::create_directories("bench_suture_given");
  for (const char* name : {"running_suture_example.json", "paper_example.json"}) {
    std::ifstream in(sourceDir() + "/scenes/problems/" + name);
    json p = json::parse(in);
    p["scene"] = sutureScenePath();
    fs::create_directories(std::string("bench_suture_given/") + name);
    std::ofstream(std::string("bench_suture_given/") + name + "/a.json") << p.dump();
  }
  EXPECT_EQ(sh(bench() + " --suture --problems bench_suture_given/paper_example.json > /dev/null "
                         "2> bench_suture_given.err"),
            2);
  EXPECT_NE(test::readFile("bench_suture_given.err").find("is not a suture goal"),
            std::string::npos);
  EXPECT_EQ(sh(bench() + " --problems bench_suture_given/running_suture_example.json > /dev/null "
                         "2> bench_suture_given.err"),
            2);
  EXPECT_NE(test::readFile("bench_suture_given.err").find("is a suture problem"),
            std::string::npos);
}

}  // namespace nr

namespace nr {

TrialResult trial(const std::string& config, int n, bool solved, double t, int handoffs = -1) {
  TrialResult r;
  r.config = config;
  r.handoffs_needed = n;
  r.finished = true;
  r.solved = solved;
  r.time_s = t;
  r.plan_handoffs = handoffs < 0 ? n : handoffs;
  r.tree_nodes = 10;
  r.state_checks = 100;
  r.motion_checks = 20;
  r.scene_queries = 1000;
  return r;
}

TEST(Summarize, GroupsByConfigAndCaseAndCountsOnlyFinishedTrials) {
  std::vector<TrialResult> results = {
      trial("default", 1, true, 0.01), trial("default", 1, true, 0.03, 3),
      trial("default", 1, false, 60.0), trial("paper", 1, true, 0.5),
      trial("default", 2, true, 0.02)};
  TrialResult unfinished = trial("default", 1, true, 99.0);
  unfinished.finished = false;
  results.push_back(unfinished);
  results[0].executed = results[1].executed = true;
  results[0].executed_ok = true;

  const std::vector<CaseStats> s = summarize(results);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].config, "default");
  EXPECT_EQ(s[0].handoffs, 1);
  EXPECT_EQ(s[0].trials, 3) << "the unfinished trial is not counted";
  EXPECT_EQ(s[0].successes, 2);
  EXPECT_DOUBLE_EQ(s[0].mean_s, 0.02) << "times of solved trials only";
  EXPECT_NEAR(s[0].std_s, std::sqrt(0.0002), 1e-15);  // sample deviation of {0.01, 0.03}
  EXPECT_DOUBLE_EQ(s[0].min_s, 0.01);
  EXPECT_DOUBLE_EQ(s[0].max_s, 0.03);
  EXPECT_DOUBLE_EQ(s[0].median_s, 0.02);
  EXPECT_EQ(s[0].extra_handoff_plans, 1);
  EXPECT_EQ(s[0].executed, 2);
  EXPECT_EQ(s[0].executed_ok, 1);
  EXPECT_DOUBLE_EQ(s[0].mean_validity_checks, 120.0);
  EXPECT_DOUBLE_EQ(s[0].mean_scene_queries, 1000.0);
  EXPECT_EQ(s[1].config, "paper");
  EXPECT_EQ(s[1].std_s, 0.0) << "one time has no spread";
  EXPECT_EQ(s[2].handoffs, 2);

  const std::vector<CaseStats> none = summarize({trial("default", 3, false, 60.0)});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(std::isnan(none[0].mean_s));
  EXPECT_TRUE(std::isnan(none[0].median_s));
}

// The benchmarks' worker pool: every job runs once; an error on a worker thread comes back to
// the caller instead of ending the process, and the others stop taking jobs.
TEST(RunJobs, EveryJobRunsOnceAndAnErrorOnAWorkerIsRethrown) {
  std::vector<std::atomic<int>> ran(50);
  const std::atomic<bool> stop{false};
  int last_done = 0;
  runJobs(
      ran.size(), 2, stop, [&](int done, int) { last_done = std::max(last_done, done); },
      [&] { return [&](size_t i) { ++ran[i]; }; });
  for (const auto& r : ran) EXPECT_EQ(r.load(), 1);
  EXPECT_EQ(last_done, 50);

  // On a worker thread (two threads): the error reaches the caller.
  auto failing = [](std::atomic<int>& taken) {
    return [&taken] {
      return [&taken](size_t i) {
        ++taken;
        if (i == 3) throw std::runtime_error("job 3 fails");
      };
    };
  };
  std::atomic<int> taken{0};
  EXPECT_THROW(runJobs(1000, 2, stop, {}, failing(taken)), std::runtime_error);
  // On one thread the order is fixed: nothing runs after the failing job.
  taken = 0;
  EXPECT_THROW(runJobs(1000, 1, stop, {}, failing(taken)), std::runtime_error);
  EXPECT_EQ(taken.load(), 4);
}

}  // namespace nr

namespace nr {

// regrasp-bench --tracking: the tracker's results file in its fixed format, the table, the
// figure; the flags it does not take refused before any state is drawn.
TEST(TrackingBench, SmallRunWritesItsResultsAndRefusesWhatDoesNotApply) {
  const fs::path dir = "tracking_small";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(sh(bench() + " --tracking 6 --seed 2 --out " + (dir / "t.json").string() + " --plot " +
               (dir / "t.svg").string() + " > " + (dir / "stdout.txt").string() + " 2>&1"),
            0)
      << test::readFile(dir / "stdout.txt");
  const json t = readJson((dir / "t.json").string());
  EXPECT_EQ(t["format"], "needle-regrasp-tracking/1");
  EXPECT_EQ(t["states"], 6);
  EXPECT_EQ(t["occluded"]["states"].get<int>() <= 2, true);
  for (const char* k :
       {"seen_fraction", "tip_error_mm", "middle_error_mm", "base_error_mm", "slide_error_mm",
        "roll_error_deg", "time_s", "occluded", "decided_fraction", "decided"})
    EXPECT_TRUE(t.contains(k)) << k;
  // The decided states are some of those seen.
  EXPECT_LE(t["decided"]["states"].get<int>(), 6);
  EXPECT_GE(t["decided_fraction"].get<double>(), 0.0);
  EXPECT_LE(t["decided_fraction"].get<double>(), 1.0);
  for (const char* k : {"median", "p95", "max"}) EXPECT_TRUE(t["tip_error_mm"].contains(k)) << k;
  EXPECT_GT(t["seen_fraction"].get<double>(), 0.5);
  EXPECT_NE(test::readFile(dir / "t.svg").find("</svg>"), std::string::npos);
  EXPECT_NE(test::readFile(dir / "stdout.txt").find("time per observation"), std::string::npos);
  for (const std::string bad :
       {"--tracking 3 --execute", "--tracking 3 --stitch", "--tracking 3 --observer oracle",
        "--tracking 0", "--tracking 3 --camera-size 9"})
    EXPECT_EQ(sh(bench() + " " + bad + " > /dev/null 2>&1"), 2) << bad;
  fs::remove_all(dir);
}

}  // namespace nr
