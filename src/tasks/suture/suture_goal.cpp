#include "tasks/suture/suture_goal.h"

#include <tuple>

namespace nr {

using nlohmann::json;

std::vector<ThrowGoal> throwsAlong(const SutureGoal::Wound& wound, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d line = wound.to - wound.from;
  const Eigen::Vector3d d = line.normalized(), side = normal.normalized().cross(d);
  std::vector<ThrowGoal> out;
  for (int i = 0; i < wound.throws; ++i) {
    const double f = wound.throws > 1 ? static_cast<double>(i) / (wound.throws - 1) : 0.0;
    const Eigen::Vector3d m = wound.from + f * line;
    ThrowGoal t;
    t.spec.entry = m + 0.5 * wound.bite * side;
    t.spec.exit = m - 0.5 * wound.bite * side;
    t.spec.normal = normal;
    out.push_back(t);
  }
  return out;
}

namespace {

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
  t.spec.entry = r.point(r.field(j, path, "entry"), path + ".entry");
  t.spec.exit = r.point(r.field(j, path, "exit"), path + ".exit");
  t.spec.normal = j.contains("normal") ? r.point(j["normal"], path + ".normal") : normal;
  if (j.contains("driver"))
    readHolderLimit(r, j["driver"], path + ".driver", grasp_count, &t.driver_arm, &t.driver_grasp);
  if (j.contains("puller"))
    readHolderLimit(r, j["puller"], path + ".puller", grasp_count, &t.puller_arm, &t.puller_grasp);
  return t;
}

std::shared_ptr<const TaskGoal> readSutureGoal(const JsonReader& r, const json& goal,
                                               int grasp_count) {
  r.onlyKnownKeys(goal, "goal", {"suture"});
  const json& j = r.object(goal["suture"], "goal.suture");
  r.onlyKnownKeys(j, "goal.suture", {"stitches", "wound", "throws", "bite", "normal"});
  auto out = std::make_shared<SutureGoal>();
  SutureGoal& g = *out;
  if (j.contains("normal")) g.normal = r.point(j["normal"], "goal.suture.normal");
  if (j.contains("stitches") == j.contains("wound"))
    r.fail("goal.suture", "must give exactly one of \"stitches\" or \"wound\"");
  if (j.contains("stitches")) {
    for (const char* k : {"throws", "bite"})
      if (j.contains(k)) r.fail(std::string("goal.suture.") + k, "only applies with \"wound\"");
    const json& list = r.array(j["stitches"], "goal.suture.stitches", 0);
    if (list.empty() || list.size() > static_cast<size_t>(kMaxThrows))
      r.fail("goal.suture.stitches", "must hold 1 to " + std::to_string(kMaxThrows) + " stitches");
    for (size_t i = 0; i < list.size(); ++i)
      g.throws.push_back(readThrow(r, list[i], "goal.suture.stitches[" + std::to_string(i) + "]",
                                   grasp_count, g.normal));
    return out;
  }
  const json& w = r.object(j["wound"], "goal.suture.wound");
  r.onlyKnownKeys(w, "goal.suture.wound", {"from", "to"});
  SutureGoal::Wound wound;
  wound.from = r.point(r.field(w, "goal.suture.wound", "from"), "goal.suture.wound.from");
  wound.to = r.point(r.field(w, "goal.suture.wound", "to"), "goal.suture.wound.to");
  wound.throws = static_cast<int>(
      r.integer(r.field(j, "goal.suture", "throws"), "goal.suture.throws", 1, kMaxThrows));
  wound.bite = r.number(r.field(j, "goal.suture", "bite"), "goal.suture.bite");
  // The wound's direction puts every throw's entry on one side: it needs one, with one throw too.
  if (!((wound.to - wound.from).norm() > 0))
    r.fail("goal.suture.wound", "from and to are one point: the wound has no direction");
  g.wound = wound;
  g.throws = throwsAlong(wound, g.normal);
  return out;
}

json sutureGoalJson(const TaskGoal& goal) {
  const SutureGoal& g = dynamic_cast<const SutureGoal&>(goal);
  json out{{"normal", toJson(g.normal)}};
  if (g.wound) {
    out["wound"] = {{"from", toJson(g.wound->from)}, {"to", toJson(g.wound->to)}};
    out["throws"] = g.wound->throws;
    out["bite"] = g.wound->bite;
    return {{"suture", out}};
  }
  json stitches = json::array();
  for (const ThrowGoal& t : g.throws) {
    json s{{"entry", toJson(t.spec.entry)},
           {"exit", toJson(t.spec.exit)},
           {"normal", toJson(t.spec.normal)}};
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
  return {{"suture", out}};
}

}  // namespace

GoalCodec sutureGoalCodec() {
  return GoalCodec{SutureGoal::kTask, "suture", &readSutureGoal, &sutureGoalJson};
}

}  // namespace nr
