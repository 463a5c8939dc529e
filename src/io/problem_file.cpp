#include "io/problem_file.h"

#include <filesystem>
#include <stdexcept>

#include "core/input_file.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/paths.h"

namespace nr {

using nlohmann::json;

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

json stateJson(const StateSpec& s) {
  json j{{"arm", s.arm}, {"grasp", s.grasp}};
  if (s.needle) j["needle"] = toJson(*s.needle);
  if (s.joints) j["joints"] = toJson(*s.joints);
  return j;
}

namespace {

// The codec of the goal: the one whose key the goal has, else the one with no key.
const GoalCodec& codecOf(const JsonReader& r, const json& goal, const GoalCodecs& goals) {
  const GoalCodec* fallback = nullptr;
  for (const GoalCodec& c : goals) {
    if (c.key.empty()) fallback = &c;
    if (!c.key.empty() && goal.contains(c.key)) return c;
  }
  if (!fallback) r.fail("goal", "is no task's goal");
  return *fallback;
}

const GoalCodec& codecOf(const TaskGoal& goal, const GoalCodecs& goals) {
  for (const GoalCodec& c : goals)
    if (c.task == goal.task()) return c;
  throw std::invalid_argument(std::string("no codec writes a ") + goal.task() + " goal");
}

Problem parseProblemJson(const JsonReader& r, const json& j, const GoalCodecs& goals,
                         int grasp_count) {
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
  const json& goal = r.object(r.field(j, "", "goal"), "goal");
  p.goal = codecOf(r, goal, goals).read(r, goal, grasp_count);
  if (j.contains("time_limit_s")) {
    p.time_limit_s = r.number(j["time_limit_s"], "time_limit_s");
    if (!validTimeLimit(p.time_limit_s)) r.fail("time_limit_s", kTimeLimitRule);
  }
  if (j.contains("seed"))
    p.seed = static_cast<unsigned>(r.integer(j["seed"], "seed", 0, 4294967295L));
  return p;
}

}  // namespace

Problem loadProblem(const std::string& path, const GoalCodecs& goals, int grasp_count) {
  JsonReader r(path);
  return parseProblemJson(r, r.parseFile(), goals, grasp_count);
}

Problem parseProblem(const std::string& text, const std::string& path, const GoalCodecs& goals,
                     int grasp_count) {
  JsonReader r(path);
  return parseProblemJson(r, r.parseText(text), goals, grasp_count);
}

std::string problemToJson(const Problem& p, const GoalCodecs& goals) {
  if (!p.goal) throw std::invalid_argument("the problem has no goal");
  json j{{"scene", p.scene},
         {"start", stateJson(p.start)},
         {"goal", codecOf(*p.goal, goals).write(*p.goal)},
         {"time_limit_s", p.time_limit_s},
         {"seed", p.seed}};
  return j.dump(2) + "\n";
}

void saveProblem(const std::string& path, const Problem& p, const GoalCodecs& goals) {
  writeFileAtomically(path, problemToJson(p, goals));
}

}  // namespace nr
