#include "io/problem_file.h"

#include <filesystem>

#include "core/input_file.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/paths.h"

namespace nr {

using nlohmann::json;

namespace {

StateSpec readState(const JsonReader& r, const json& j, const std::string& path, int grasp_count) {
  r.object(j, path);
  r.onlyKnownKeys(j, path, {"arm", "grasp", "needle", "joints"});
  StateSpec s;
  s.arm = static_cast<int>(r.integer(r.field(j, path, "arm"), path + ".arm", 1, 2));
  s.grasp =
      static_cast<int>(r.integer(r.field(j, path, "grasp"), path + ".grasp", 0, grasp_count - 1));
  const bool has_needle = j.contains("needle"), has_joints = j.contains("joints");
  if (has_needle == has_joints) r.fail(path, "must give exactly one of \"needle\" or \"joints\"");
  if (has_needle) s.needle = r.pose(j["needle"], path + ".needle");
  if (has_joints) s.joints = r.joints(j["joints"], path + ".joints");
  return s;
}

Eigen::Vector3d point(const JsonReader& r, const json& j, const std::string& path) {
  const json& a = r.array(j, path, 3);
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i)
    p[i] = r.number(a[static_cast<size_t>(i)], path + "[" + std::to_string(i) + "]");
  return p;
}

StitchGoal readStitchGoal(const JsonReader& r, const json& j, int grasp_count) {
  r.onlyKnownKeys(j, "goal", {"stitch", "arm", "grasp"});
  StitchGoal g;
  const json& s = r.object(j["stitch"], "goal.stitch");
  r.onlyKnownKeys(s, "goal.stitch", {"entry", "exit", "normal"});
  g.spec.entry = point(r, r.field(s, "goal.stitch", "entry"), "goal.stitch.entry");
  g.spec.exit = point(r, r.field(s, "goal.stitch", "exit"), "goal.stitch.exit");
  if (s.contains("normal")) g.spec.normal = point(r, s["normal"], "goal.stitch.normal");
  if (j.contains("arm")) g.arm = static_cast<int>(r.integer(j["arm"], "goal.arm", 1, 2));
  if (j.contains("grasp"))
    g.grasp = static_cast<int>(r.integer(j["grasp"], "goal.grasp", 0, grasp_count - 1));
  return g;
}

}  // namespace

static Problem parseProblemJson(const JsonReader& r, const json& j, int grasp_count);

Problem loadProblem(const std::string& path, int grasp_count) {
  JsonReader r(path);
  return parseProblemJson(r, r.parseFile(), grasp_count);
}

Problem parseProblem(const std::string& text, const std::string& path, int grasp_count) {
  JsonReader r(path);
  return parseProblemJson(r, r.parseText(text), grasp_count);
}

static Problem parseProblemJson(const JsonReader& r, const json& j, int grasp_count) {
  const std::string& path = r.file();
  r.object(j, "");
  r.onlyKnownKeys(j, "", {"scene", "start", "goal", "time_limit_s", "seed"});
  Problem p;
  p.file = path;
  p.scene = defaultScenePath();
  if (j.contains("scene")) {
    std::filesystem::path scene = r.string(j["scene"], "scene");
    if (scene.empty()) r.fail("scene", "is empty");
    if (scene.is_relative()) scene = std::filesystem::path(path).parent_path() / scene;
    p.scene = scene.lexically_normal().string();
    const std::string why = inputFileProblem(p.scene);
    if (!why.empty()) r.fail("scene", p.scene + " " + why);
  }
  p.start = readState(r, r.field(j, "", "start"), "start", grasp_count);
  const json& goal = r.field(j, "", "goal");
  if (r.object(goal, "goal").contains("stitch"))
    p.stitch = readStitchGoal(r, goal, grasp_count);
  else
    p.goal = readState(r, goal, "goal", grasp_count);
  if (j.contains("time_limit_s")) {
    p.time_limit_s = r.number(j["time_limit_s"], "time_limit_s");
    if (!validTimeLimit(p.time_limit_s)) r.fail("time_limit_s", kTimeLimitRule);
  }
  if (j.contains("seed"))
    p.seed = static_cast<unsigned>(r.integer(j["seed"], "seed", 0, 4294967295L));
  return p;
}

void saveProblem(const std::string& path, const Problem& p) {
  auto state = [](const StateSpec& s) {
    json j{{"arm", s.arm}, {"grasp", s.grasp}};
    if (s.needle) j["needle"] = toJson(*s.needle);
    if (s.joints) j["joints"] = toJson(*s.joints);
    return j;
  };
  auto vec = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
  json goal = state(p.goal);
  if (p.stitch) {
    goal = {{"stitch",
             {{"entry", vec(p.stitch->spec.entry)},
              {"exit", vec(p.stitch->spec.exit)},
              {"normal", vec(p.stitch->spec.normal)}}}};
    if (p.stitch->arm != 0) goal["arm"] = p.stitch->arm;
    if (p.stitch->grasp >= 0) goal["grasp"] = p.stitch->grasp;
  }
  json j{{"scene", p.scene},
         {"start", state(p.start)},
         {"goal", goal},
         {"time_limit_s", p.time_limit_s},
         {"seed", p.seed}};
  writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace nr
