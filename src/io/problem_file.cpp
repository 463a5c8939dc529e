#include "io/problem_file.h"

#include <filesystem>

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
    std::error_code ec;  // a hostile name (too long, bad bytes) is an answer, not an exception
    if (!std::filesystem::is_regular_file(p.scene, ec)) r.fail("scene", "no such file: " + p.scene);
  }
  p.start = readState(r, r.field(j, "", "start"), "start", grasp_count);
  p.goal = readState(r, r.field(j, "", "goal"), "goal", grasp_count);
  if (j.contains("time_limit_s")) {
    p.time_limit_s = r.number(j["time_limit_s"], "time_limit_s");
    if (!(p.time_limit_s > 0 && p.time_limit_s <= 86400))
      r.fail("time_limit_s", "must be in (0, 86400] s");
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
  json j{{"scene", p.scene},
         {"start", state(p.start)},
         {"goal", state(p.goal)},
         {"time_limit_s", p.time_limit_s},
         {"seed", p.seed}};
  writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace nr
