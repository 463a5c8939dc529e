#include "io/problem_file.h"

#include <filesystem>
#include <tuple>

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

// A holder limit of a throw: {"arm": 1|2, "grasp": i}, either optional.
void readHolderLimit(const JsonReader& r, const json& j, const std::string& path, int grasp_count,
                     int* arm, int* grasp) {
  r.object(j, path);
  r.onlyKnownKeys(j, path, {"arm", "grasp"});
  if (j.contains("arm")) *arm = static_cast<int>(r.integer(j["arm"], path + ".arm", 1, 2));
  if (j.contains("grasp"))
    *grasp = static_cast<int>(r.integer(j["grasp"], path + ".grasp", 0, grasp_count - 1));
}

ThrowGoal readThrow(const JsonReader& r, const json& j, const std::string& path, int grasp_count,
                    const Eigen::Vector3d& normal) {
  r.object(j, path);
  r.onlyKnownKeys(j, path, {"entry", "exit", "normal", "driver", "puller"});
  ThrowGoal t;
  t.spec.entry = point(r, r.field(j, path, "entry"), path + ".entry");
  t.spec.exit = point(r, r.field(j, path, "exit"), path + ".exit");
  t.spec.normal = j.contains("normal") ? point(r, j["normal"], path + ".normal") : normal;
  if (j.contains("driver"))
    readHolderLimit(r, j["driver"], path + ".driver", grasp_count, &t.driver_arm, &t.driver_grasp);
  if (j.contains("puller"))
    readHolderLimit(r, j["puller"], path + ".puller", grasp_count, &t.puller_arm, &t.puller_grasp);
  return t;
}

SutureGoal readSutureGoal(const JsonReader& r, const json& goal, int grasp_count) {
  r.onlyKnownKeys(goal, "goal", {"suture"});
  const json& j = r.object(goal["suture"], "goal.suture");
  r.onlyKnownKeys(j, "goal.suture", {"stitches", "wound", "throws", "bite", "normal"});
  SutureGoal g;
  if (j.contains("normal")) g.normal = point(r, j["normal"], "goal.suture.normal");
  if (j.contains("stitches") == j.contains("wound"))
    r.fail("goal.suture", "must give exactly one of \"stitches\" or \"wound\"");
  const std::string limit = "at most " + std::to_string(kMaxThrows) + " throws";
  if (j.contains("stitches")) {
    for (const char* k : {"throws", "bite"})
      if (j.contains(k)) r.fail(std::string("goal.suture.") + k, "only applies with \"wound\"");
    const json& list = r.array(j["stitches"], "goal.suture.stitches", 0);
    if (list.empty() || list.size() > static_cast<size_t>(kMaxThrows))
      r.fail("goal.suture.stitches", "must hold 1 to " + std::to_string(kMaxThrows) + " stitches");
    for (size_t i = 0; i < list.size(); ++i)
      g.throws.push_back(readThrow(r, list[i], "goal.suture.stitches[" + std::to_string(i) + "]",
                                   grasp_count, g.normal));
    return g;
  }
  const json& w = r.object(j["wound"], "goal.suture.wound");
  r.onlyKnownKeys(w, "goal.suture.wound", {"from", "to"});
  SutureGoal::Wound wound;
  wound.from = point(r, r.field(w, "goal.suture.wound", "from"), "goal.suture.wound.from");
  wound.to = point(r, r.field(w, "goal.suture.wound", "to"), "goal.suture.wound.to");
  wound.throws = static_cast<int>(
      r.integer(r.field(j, "goal.suture", "throws"), "goal.suture.throws", 1, kMaxThrows));
  wound.bite = r.number(r.field(j, "goal.suture", "bite"), "goal.suture.bite");
  // The wound's direction puts every throw's entry on one side: it needs one, with one throw too.
  if (!((wound.to - wound.from).norm() > 0))
    r.fail("goal.suture.wound", "from and to are one point: the wound has no direction");
  g.wound = wound;
  g.throws = throwsAlong(wound, g.normal);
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
  else if (goal.contains("suture"))
    p.suture = readSutureGoal(r, goal, grasp_count);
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

namespace {

json vec3(const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; }

json sutureJson(const SutureGoal& g) {
  json out{{"normal", vec3(g.normal)}};
  if (g.wound) {
    out["wound"] = {{"from", vec3(g.wound->from)}, {"to", vec3(g.wound->to)}};
    out["throws"] = g.wound->throws;
    out["bite"] = g.wound->bite;
    return out;
  }
  json stitches = json::array();
  for (const ThrowGoal& t : g.throws) {
    json s{{"entry", vec3(t.spec.entry)},
           {"exit", vec3(t.spec.exit)},
           {"normal", vec3(t.spec.normal)}};
    for (const auto& [key, arm, grasp] :
         {std::make_tuple("driver", t.driver_arm, t.driver_grasp),
          std::make_tuple("puller", t.puller_arm, t.puller_grasp)}) {
      json limit = json::object();
      if (arm != 0) limit["arm"] = arm;
      if (grasp >= 0) limit["grasp"] = grasp;
      if (!limit.empty()) s[key] = limit;
    }
    stitches.push_back(s);
  }
  out["stitches"] = stitches;
  return out;
}

}  // namespace

std::string problemToJson(const Problem& p) {
  auto state = [](const StateSpec& s) {
    json j{{"arm", s.arm}, {"grasp", s.grasp}};
    if (s.needle) j["needle"] = toJson(*s.needle);
    if (s.joints) j["joints"] = toJson(*s.joints);
    return j;
  };
  auto vec = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
  json goal = state(p.goal);
  if (p.suture) goal = {{"suture", sutureJson(*p.suture)}};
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
  return j.dump(2) + "\n";
}

void saveProblem(const std::string& path, const Problem& p) {
  writeFileAtomically(path, problemToJson(p));
}

}  // namespace nr
