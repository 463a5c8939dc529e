// The bad-input table: malformed and hostile inputs to simulate-and-verify, each refused with
// the right exit status and a message naming the file, the field and the reason. Never a crash,
// a hang or a silent default.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/input_error.h"
#include "io/paths.h"
#include "io/plan_file.h"
#include "read_file.h"
#include "tasks/goals.h"

namespace nr {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Outcome {
  int code;
  std::string err;
};

Outcome run(const std::string& args, const std::string& tag) {
  const std::string err = "bad_" + tag + ".stderr";
  const int status = std::system((std::string(NR_TOOL_DIR) + "/simulate-and-verify " + args +
                                  " --no-render --out bad_out > /dev/null 2> " + err)
                                     .c_str());
  return Outcome{WIFEXITED(status) ? WEXITSTATUS(status) : -1000 - WTERMSIG(status),
                 test::readFile(err)};
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

json baseProblem() {
  std::ifstream in(defaultProblemPath());
  json p = json::parse(in);
  p["scene"] = defaultScenePath();
  return p;
}

struct BadProblem {
  std::string name;
  std::function<std::string()> text;  // file contents
  std::string field;                  // must appear in the message
};

std::string edit(const std::function<void(json&)>& f) {
  json p = baseProblem();
  f(p);
  return p.dump();
}

// The shipped stitch example, edited.
std::string stitch(const std::function<void(json&)>& f) {
  std::ifstream in(sourceDir() + "/scenes/problems/stitch_example.json");
  json p = json::parse(in);
  p["scene"] = sourceDir() + "/scenes/suture_pad.xml";
  f(p);
  return p.dump();
}

// The shipped running-suture example, edited.
std::string suture(const std::function<void(json&)>& f) {
  std::ifstream in(sourceDir() + "/scenes/problems/running_suture_example.json");
  json p = json::parse(in);
  p["scene"] = sourceDir() + "/scenes/suture_pad.xml";
  f(p);
  return p.dump();
}

// A suture given throw by throw: the example's first two, then `third`.
std::string stitches(const json& third) {
  return suture([&](json& p) {
    p["goal"]["suture"] = {{"stitches",
                            {{{"entry", {0.0075, 0.005, -0.03}}, {"exit", {0.0075, 0.015, -0.03}}},
                             {{"entry", {0.0025, 0.005, -0.03}}, {"exit", {0.0025, 0.015, -0.03}}},
                             third}}};
  });
}

json wound(double from_x, double to_x) {
  return {{"from", {from_x, 0.01, -0.03}}, {"to", {to_x, 0.01, -0.03}}};
}

}  // namespace

TEST(BadInputTable, ProblemFilesAreRefusedWithExitTwoNamingFileAndField) {
  fs::create_directories("bad_inputs");
  write("bad_inputs/broken_scene.xml",
        "<mujoco><worldbody><body><geom type=\"nonsense\"/></body></worldbody></mujoco>");
  const std::string broken_scene = fs::absolute("bad_inputs/broken_scene.xml").string();
  const std::vector<BadProblem> table = {
      {"truncated", [] { return baseProblem().dump().substr(0, 60); }, "not valid JSON"},
      {"empty", [] { return std::string(); }, "not valid JSON"},
      {"array", [] { return std::string("[1, 2, 3]"); }, "must be an object"},
      {"nan_literal", [] { return edit([](json&) {}).replace(0, 1, "{\"seed\": NaN, "); },
       "not valid JSON"},
      {"no_start", [] { return edit([](json& p) { p.erase("start"); }); }, "start"},
      {"duplicate_key", [] { return edit([](json&) {}).replace(0, 1, "{\"seed\": 5, "); },
       "seed: is given twice"},
      {"duplicate_nested_key",
       [] {
         std::string t = edit([](json&) {});
         return t.replace(t.find("\"start\":{") + 9, 0, "\"arm\":1,");
       },
       "start.arm: is given twice"},
      {"no_goal", [] { return edit([](json& p) { p.erase("goal"); }); }, "goal"},
      {"no_arm", [] { return edit([](json& p) { p["start"].erase("arm"); }); }, "start.arm"},
      {"arm_3", [] { return edit([](json& p) { p["start"]["arm"] = 3; }); }, "start.arm"},
      {"arm_0", [] { return edit([](json& p) { p["goal"]["arm"] = 0; }); }, "goal.arm"},
      {"arm_string", [] { return edit([](json& p) { p["start"]["arm"] = "1"; }); }, "start.arm"},
      {"arm_float", [] { return edit([](json& p) { p["start"]["arm"] = 1.5; }); }, "start.arm"},
      {"grasp_minus1", [] { return edit([](json& p) { p["start"]["grasp"] = -1; }); },
       "start.grasp"},
      {"grasp_148", [] { return edit([](json& p) { p["goal"]["grasp"] = 148; }); }, "goal.grasp"},
      {"grasp_huge",
       [] { return edit([](json& p) { p["goal"]["grasp"] = 18446744073709551615ull; }); },
       "goal.grasp"},
      {"both_needle_joints",
       [] { return edit([](json& p) { p["start"]["joints"] = {0, 0, 0.1, 0, 0, 0}; }); }, "start"},
      {"neither", [] { return edit([](json& p) { p["goal"].erase("joints"); }); }, "goal"},
      {"position_short",
       [] { return edit([](json& p) {
              p["start"]["needle"]["position"] = {0, 0};
            }); },
       "start.needle.position"},
      {"position_huge",
       [] { return edit([](json& p) {
              p["start"]["needle"]["position"] = {1e308, 0, 0};
            }); },
       "start.needle.position"},
      {"position_string",
       [] { return edit([](json& p) { p["start"]["needle"]["position"][1] = "x"; }); },
       "start.needle.position[1]"},
      {"quat_zero",
       [] {
         return edit([](json& p) { p["start"]["needle"]["orientation_wxyz"] = {0, 0, 0, 0}; });
       },
       "start.needle.orientation_wxyz"},
      {"quat_short",
       [] { return edit([](json& p) {
              p["start"]["needle"]["orientation_wxyz"] = {1, 0, 0};
            }); },
       "start.needle.orientation_wxyz"},
      {"joints_short",
       [] { return edit([](json& p) {
              p["goal"]["joints"] = {0, 0, 0.1, 0, 0};
            }); },
       "goal.joints"},
      {"joints_past_limits", [] { return edit([](json& p) { p["goal"]["joints"][2] = 0.5; }); },
       "goal.joints[2]"},
      {"unknown_field", [] { return edit([](json& p) { p["tiem_limit_s"] = 5; }); },
       "tiem_limit_s"},
      {"unknown_state_field", [] { return edit([](json& p) { p["start"]["grip"] = 1; }); },
       "start.grip"},
      {"time_negative", [] { return edit([](json& p) { p["time_limit_s"] = -1; }); },
       "time_limit_s"},
      {"time_string", [] { return edit([](json& p) { p["time_limit_s"] = "60"; }); },
       "time_limit_s"},
      {"seed_negative", [] { return edit([](json& p) { p["seed"] = -4; }); }, "seed"},
      {"scene_missing", [] { return edit([](json& p) { p["scene"] = "/nonexistent/scene.xml"; }); },
       "scene"},
      {"scene_broken", [&] { return edit([&](json& p) { p["scene"] = broken_scene; }); },
       "does not compile"},
      {"scene_without_psms",
       [] { return edit([](json& p) { p["scene"] = sourceDir() + "/models/needle.xml"; }); },
       "psm1_outer_yaw"},
      {"unreachable",
       [] { return edit([](json& p) {
              p["start"]["needle"]["position"] = {0, 0, -0.5};
            }); },
       "start.needle"},
      {"in_collision",
       [] { return edit([](json& p) { p["goal"]["joints"] = {-0.2, 0.6, 0.2, 0, 0, 0}; }); },
       "endoscope_column"},
      // Stitch goals (docs/INTERFACES.md, "Stitches").
      {"stitch_off_surface",
       [] { return stitch([](json& p) { p["goal"]["stitch"]["entry"][2] = -0.028; }); },
       "goal.stitch.entry"},
      {"stitch_off_pad",
       [] { return stitch([](json& p) { p["goal"]["stitch"]["exit"][0] = 0.05; }); },
       "outside the tissue pad"},
      {"stitch_bite_short",
       [] { return stitch([](json& p) { p["goal"]["stitch"]["exit"][0] = -0.002; }); },
       "[6, 20] mm"},
      {"stitch_bite_long",
       [] { return stitch([](json& p) { p["goal"]["stitch"]["exit"][0] = 0.018; }); },
       "[6, 20] mm"},
      {"stitch_entry_is_exit",
       [] {
         return stitch([](json& p) { p["goal"]["stitch"]["exit"] = p["goal"]["stitch"]["entry"]; });
       },
       "same point as the entry"},
      {"stitch_normal_zero",
       [] { return stitch([](json& p) {
              p["goal"]["stitch"]["normal"] = {0, 0, 0};
            }); },
       "goal.stitch.normal"},
      {"stitch_point_short",
       [] { return stitch([](json& p) {
              p["goal"]["stitch"]["entry"] = {0, 0};
            }); },
       "goal.stitch.entry"},
      {"stitch_unknown_field",
       [] { return stitch([](json& p) {
              p["goal"]["stitch"]["exitt"] = {0, 0, 0};
            }); },
       "goal.stitch.exitt"},
      {"stitch_without_pad",
       [] { return stitch([](json& p) { p["scene"] = defaultScenePath(); }); }, "no tissue_pad"},
      // Driven along +x only PSM2 can; forcing PSM1 names why the best of its grasps cannot.
      {"stitch_arm_cannot", [] { return stitch([](json& p) { p["goal"]["arm"] = 1; }); },
       "no arm and grasp can drive this stitch; the best candidate, PSM1"},
      {"stitch_grasp_unusable", [] { return stitch([](json& p) { p["goal"]["grasp"] = 6; }); },
       "jaws would reach the tissue"},
      // A running suture: every throw is checked before anything is planned.
      {"suture_nine_throws",
       [] { return suture([](json& p) { p["goal"]["suture"]["throws"] = 9; }); },
       "goal.suture.throws"},
      {"suture_spacing_short",
       [] { return suture([](json& p) { p["goal"]["suture"]["wound"] = wound(0.003, -0.003); }); },
       "goal.suture throw 2: lies 2.00 mm from throw 1"},
      {"suture_spacing_long",
       [] { return suture([](json& p) { p["goal"]["suture"]["wound"] = wound(0.024, -0.024); }); },
       "goal.suture throw 2: lies 16.00 mm from throw 1"},
      {"suture_bite_short",
       [] { return suture([](json& p) { p["goal"]["suture"]["bite"] = 0.004; }); },
       "goal.suture throw 1 exit: the bite (entry to exit) is 4 mm"},
      {"suture_throw_off_pad",
       [] {
         return suture([](json& p) {
           p["goal"]["suture"] = {
               {"stitches", {{{"entry", {0.0, 0.052, -0.03}}, {"exit", {0.0, 0.042, -0.03}}}}}};
         });
       },
       "goal.suture throw 1 entry: lies outside the tissue pad's top face"},
      {"suture_both_forms",
       [] { return suture([](json& p) { p["goal"]["suture"]["stitches"] = json::array(); }); },
       "goal.suture: must give exactly one of"},
      {"suture_wound_one_point",
       [] { return suture([](json& p) { p["goal"]["suture"]["wound"] = wound(0.0, 0.0); }); },
       "goal.suture.wound"},
      {"suture_driver_arm",
       [] {
         json t{{"entry", {-0.0025, 0.005, -0.03}}, {"exit", {-0.0025, 0.015, -0.03}}};
         t["driver"] = {{"arm", 3}};
         return stitches(t);
       },
       "goal.suture.stitches[2].driver.arm"},
      {"suture_unknown_field",
       [] { return suture([](json& p) { p["goal"]["suture"]["throwz"] = 4; }); },
       "goal.suture.throwz"},
      {"suture_without_pad",
       [] { return suture([](json& p) { p["scene"] = defaultScenePath(); }); }, "no tissue_pad"},
      // A wound along x whose first throw no chain of holders can make, with re-grips in the
      // tissue or without (no driver can give the tip to a grasp that holds it there): that
      // throw is named, with why.
      {"suture_wound_infeasible_throw",
       [] {
         return suture([](json& p) {
           p["goal"]["suture"] = {
               {"wound", {{"from", {-0.0148, -0.0025, -0.03}}, {"to", {0.0006, -0.0027, -0.03}}}},
               {"throws", 4},
               {"bite", 0.0103}};
         });
       },
       "goal.suture throw 1: no (driver, puller) pair on different arms can make this throw"},
      // Its driver limited to a grasp that runs out of joint range within the drive at every
      // psi_out: no chain of re-grips helps, and the throw is named, with where and why.
      {"suture_infeasible_throw",
       [] {
         json t{{"entry", {-0.0025, 0.005, -0.03}}, {"exit", {-0.0025, 0.015, -0.03}}};
         t["driver"] = {{"arm", 2}, {"grasp", 15}};
         return stitches(t);
       },
       "goal.suture throw 3: no (driver, puller) pair on different arms can make this throw"},
  };
  ASSERT_GE(table.size(), 30u);
  for (const BadProblem& b : table) {
    const fs::path f = fs::path("bad_inputs") / (b.name + ".json");
    write(f, b.text());
    const Outcome o = run("--problem " + f.string(), b.name);
    EXPECT_EQ(o.code, 2) << b.name << ": " << o.err;
    EXPECT_NE(o.err.find(f.string()), std::string::npos)
        << b.name << " must name the file: " << o.err;
    EXPECT_NE(o.err.find(b.field), std::string::npos)
        << b.name << " must name " << b.field << ": " << o.err;
    EXPECT_EQ(o.err.find("planning"), std::string::npos) << b.name << " refused after planning";
  }
  EXPECT_EQ(run("--problem bad_inputs/does_not_exist.json", "missing").code, 2);
}

TEST(BadInputTable, PlanFilesAreRefusedOrFailVerification) {
  fs::create_directories("bad_plans");
  ASSERT_EQ(std::system((std::string(NR_TOOL_DIR) +
                         "/simulate-and-verify --no-render --out bad_plans/good > /dev/null 2>&1")
                            .c_str()),
            0);
  std::ifstream in("bad_plans/good/plan.json");
  const json good = json::parse(in);
  struct BadPlan {
    std::string name;
    std::function<void(json&)> edit;
    int code;
    std::string says;
  };
  const std::vector<BadPlan> table = {
      {"format", [](json& p) { p["format"] = "something-else/9"; }, 2, "format"},
      {"no_waypoints", [](json& p) { p.erase("waypoints"); }, 2, "waypoints"},
      {"empty_waypoints", [](json& p) { p["waypoints"] = json::array(); }, 2, "waypoints"},
      {"motion_type", [](json& p) { p["motions"][0]["type"] = "teleport"; }, 2, "motions[0].type"},
      {"joint_past_limit", [](json& p) { p["motions"][0]["trajectory"][3]["psm1"][1] = 2.0; }, 2,
       "motions[0].trajectory[3].psm1[1]"},
      {"jaw_past_limit", [](json& p) { p["motions"][0]["trajectory"][3]["psm2"][6] = 3.0; }, 2,
       "motions[0].trajectory[3].psm2[6]"},
      {"time_backwards", [](json& p) { p["motions"][0]["trajectory"][3]["t"] = -1.0; }, 2,
       "time goes backwards"},
      {"grasp_out_of_range", [](json& p) { p["motions"][0]["trajectory"][0]["psm2_grasp"] = 200; },
       2, "psm2_grasp"},
      {"sample_not_object", [](json& p) { p["motions"][0]["trajectory"][1] = 5; }, 2,
       "trajectory[1]"},
      {"jump", [](json& p) { p["motions"][0]["trajectory"][20]["psm2"][0] = 0.9; }, 1, "jumps"},
  };
  for (const BadPlan& b : table) {
    json p = good;
    b.edit(p);
    const fs::path f = fs::path("bad_plans") / (b.name + ".json");
    write(f, p.dump());
    const Outcome o = run("--plan " + f.string(), "plan_" + b.name);
    EXPECT_EQ(o.code, b.code) << b.name << ": " << o.err;
    if (b.code == 2) {
      EXPECT_NE(o.err.find(f.string()), std::string::npos) << b.name << ": " << o.err;
    }
    const std::string where = b.code == 2 ? o.err : test::readFile("bad_out/report.json");
    EXPECT_NE(where.find(b.says), std::string::npos)
        << b.name << " must say " << b.says << ": " << where;
  }
  write("bad_plans/truncated.json", good.dump().substr(0, 200));
  EXPECT_EQ(run("--plan bad_plans/truncated.json", "plan_truncated").code, 2);
  EXPECT_EQ(run("--plan bad_plans/nope.json", "plan_missing").code, 2);
}

TEST(BadInputTable, FlagsAndOutputDirectories) {
  EXPECT_EQ(run("--time-limit -1", "neg_limit").code, 2);
  EXPECT_EQ(run("--seed abc", "seed_abc").code, 2);
  EXPECT_EQ(run("--frobnicate", "unknown_flag").code, 2);
  // Time limits that mean nothing, or past a day (a deadline from 1e308 s overflows).
  for (const char* limit : {"nan", "inf", "-inf", "1e10", "1e308", "0"}) {
    const Outcome o = run(std::string("--time-limit ") + limit, "limit");
    EXPECT_EQ(o.code, 2) << limit << ": " << o.err;
    EXPECT_NE(o.err.find("--time-limit: must be a number of seconds in (0, 86400]"),
              std::string::npos)
        << limit << ": " << o.err;
  }
  // The thread's length without the thread: turned off, or a regrasp goal (the default
  // problem), which has none unless asked; and a length outside [0.02, 1] m.
  for (const char* flags :
       {"--no-thread --thread-length 0.2", "--thread-length 0.2", "--thread --thread-length 5"}) {
    const Outcome o = run(flags, "thread_length");
    EXPECT_EQ(o.code, 2) << flags << ": " << o.err;
    EXPECT_NE(o.err.find("--thread-length: "), std::string::npos) << flags << ": " << o.err;
  }
  const Outcome empty_video = run("--video ''", "empty_video");
  EXPECT_EQ(empty_video.code, 2) << empty_video.err;
  EXPECT_NE(empty_video.err.find("--video: must name an .mp4 file"), std::string::npos)
      << empty_video.err;
  // A directory that cannot be written: a path under a regular file.
  write("bad_inputs_file", "x");
  const int status = std::system((std::string(NR_TOOL_DIR) +
                                  "/simulate-and-verify --no-render --out bad_inputs_file/sub > "
                                  "/dev/null 2> bad_outdir.stderr")
                                     .c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = test::readFile("bad_outdir.stderr");
  EXPECT_NE(err.find("--out"), std::string::npos) << err;
}

}  // namespace nr

namespace nr {
// Inputs the fuzzers once crashed on stay refused with InputError (no other exception).
TEST(FuzzRegressions, KeptInputsAreRefusedCleanly) {
  int n = 0;
  for (const char* kind : {"problem_file", "plan_file"}) {
    const fs::path dir = fs::path(sourceDir()) / "tests/fuzz/regressions" / kind;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string text = test::readFile(e.path());
      if (std::string(kind) == "problem_file")
        EXPECT_THROW(readProblemText(text, e.path().string()), InputError) << e.path();
      else
        EXPECT_THROW(parsePlan(text, e.path().string(), 148), InputError) << e.path();
      ++n;
    }
  }
  EXPECT_GE(n, 1);
}
}  // namespace nr

namespace nr {
namespace {

// A binary STL of `faces` triangles (all degenerate: only their count matters here).
void writeStl(const fs::path& p, uint32_t faces) {
  std::ofstream out(p, std::ios::binary);
  const std::string header(80, '\0');
  out.write(header.data(), 80);
  out.write(reinterpret_cast<const char*>(&faces), 4);
  const std::string face(50, '\0');
  for (uint32_t i = 0; i < faces; ++i) out.write(face.data(), 50);
}

// The default scene with `edit` applied to its text.
fs::path sceneWith(const std::string& name, const std::function<void(std::string&)>& edit) {
  std::string xml = test::readFile(defaultScenePath());
  edit(xml);
  const fs::path p = fs::absolute(fs::path("bad_scenes") / name);
  write(p, xml);
  return p;
}

}  // namespace

// Files that are no files (devices, pipes), or too big, and scenes that would hang MuJoCo: each
// refused at once with exit 2, naming the file and why; never read forever or loaded for minutes.
TEST(BadInputTable, HostileFilesAndScenesAreRefusedWithoutHanging) {
  fs::create_directories("bad_scenes");
  ASSERT_EQ(::mkfifo("bad_scenes/fifo.json", 0644), 0);
  {
    // 65 MiB, past the 64 MiB bound (sparse: it takes no space).
    std::ofstream big("bad_scenes/big.json");
    big.seekp((65 << 20) - 1);
    big << ' ';
  }
  writeStl("bad_scenes/huge.stl", 60000);
  const fs::path no_step = sceneWith("no_step.xml", [](std::string& x) {
    x.replace(x.find("timestep=\"0.001\""), 16, "timestep=\"0\"");
  });
  const fs::path huge_mesh = sceneWith("huge_mesh.xml", [](std::string& x) {
    x.replace(x.find("<worldbody>"), 11,
              "<asset><mesh name=\"huge\" file=\"huge.stl\"/></asset><worldbody><geom "
              "type=\"mesh\" mesh=\"huge\" pos=\"0 0.3 0\" contype=\"0\" conaffinity=\"0\"/>");
  });
  fs::create_symlink("/dev/zero", "bad_scenes/zero.xml");
  auto withScene = [](const std::string& name, const fs::path& scene) {
    json p = baseProblem();
    p["scene"] = scene.string();
    const fs::path f = fs::path("bad_scenes") / name;
    write(f, p.dump());
    return f.string();
  };
  struct Row {
    std::string args, file, says;
  };
  const std::vector<Row> rows = {
      {"--problem /dev/zero", "/dev/zero", "is not a regular file"},
      {"--problem /dev/urandom", "/dev/urandom", "is not a regular file"},
      {"--problem bad_scenes/fifo.json", "fifo.json", "is not a regular file"},
      {"--problem bad_scenes/big.json", "big.json", "an input file may be at most 64.0 MiB"},
      {"--problem bad_scenes", "bad_scenes", "is a folder"},
      {"--plan /dev/zero", "/dev/zero", "is not a regular file"},
      {"--plan bad_scenes/fifo.json", "fifo.json", "is not a regular file"},
      {"--problem " + withScene("p_no_step.json", no_step), "no_step.xml",
       "option.timestep: is 0 s; it must be in [1e-05, 0.01] s"},
      {"--problem " + withScene("p_huge_mesh.json", huge_mesh), "huge_mesh.xml",
       "mesh huge.stl: the scene's meshes have 60000 faces"},
      {"--problem " + withScene("p_zero.json", fs::absolute("bad_scenes/zero.xml")), "zero.xml",
       "is not a regular file"},
  };
  for (const Row& r : rows) {
    const int status =
        std::system(("timeout 60 " + std::string(NR_TOOL_DIR) + "/simulate-and-verify " + r.args +
                     " --no-render --out bad_out > /dev/null 2> bad_hostile.stderr")
                        .c_str());
    const std::string err = test::readFile("bad_hostile.stderr");
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << r.args << ": " << err;
    EXPECT_NE(err.find(r.file), std::string::npos) << r.args << " names " << r.file << ": " << err;
    EXPECT_NE(err.find(r.says), std::string::npos) << r.args << " says " << r.says << ": " << err;
  }
}

}  // namespace nr
