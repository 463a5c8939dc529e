#include "io/plan_file.h"

#include "io/atomic_file.h"
#include "io/json_fields.h"

namespace nr {

using nlohmann::json;

namespace {

json sampleJson(const TrajectorySample& s) {
  json j{{"t", s.t}};
  for (int a = 0; a < 2; ++a) {
    json q = toJson(s.q[a]);
    q.push_back(s.jaw[a]);
    const std::string arm = "psm" + std::to_string(a + 1);
    j[arm] = q;
    j[arm + "_grasp"] = s.grasp[a] >= 0 ? json(s.grasp[a]) : json(nullptr);
    if (s.at_needle[a]) j[arm + "_at_needle"] = true;
  }
  if (s.needle_in_tissue) j["needle_in_tissue"] = true;
  return j;
}

}  // namespace

std::string planToJson(const Plan& plan) {
  json j{{"format", kPlanFormat},
         {"scene", plan.scene},
         {"solved", plan.solved},
         {"planning_time_s", plan.planning_time_s},
         {"tree_nodes", plan.tree_nodes},
         {"handoffs", plan.handoffs},
         {"handoffs_needed", plan.handoffs_needed}};
  json wps = json::array();
  for (const HybridState& w : plan.waypoints)
    wps.push_back(
        {{"arm", w.held.arm}, {"grasp", w.held.grasp}, {"needle", toJson(toPoseData(w.needle))}});
  j["waypoints"] = wps;
  json ms = json::array();
  for (const Motion& m : plan.motions) {
    json mj;
    if (m.type == Motion::Type::kTransfer) {
      mj = {{"type", "transfer"},
            {"from", m.from},
            {"to", m.to},
            {"arm", m.held.arm},
            {"grasp", m.held.grasp}};
    } else if (m.type == Motion::Type::kDrive) {
      auto vec = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
      mj = {{"type", "drive"},
            {"from", m.from},
            {"to", m.to},
            {"arm", m.held.arm},
            {"grasp", m.held.grasp},
            {"entry", vec(m.stitch.entry)},
            {"exit", vec(m.stitch.exit)},
            {"normal", vec(m.stitch.normal)}};
    } else {
      mj = {{"type", "handoff"},
            {"from", m.from},
            {"to", m.to},
            {"giver", m.giver.arm},
            {"receiver", m.receiver.arm},
            {"giver_grasp", m.giver.grasp},
            {"receiver_grasp", m.receiver.grasp}};
    }
    json traj = json::array();
    for (const TrajectorySample& s : m.trajectory) traj.push_back(sampleJson(s));
    mj["trajectory"] = traj;
    if (!m.events.empty()) {
      json ev = json::array();
      for (const auto& [t, name] : m.events) ev.push_back({{"t", t}, {"name", name}});
      mj["events"] = ev;
    }
    ms.push_back(mj);
  }
  j["motions"] = ms;
  return j.dump(1) + "\n";
}

void savePlan(const std::string& path, const Plan& plan) {
  writeFileAtomically(path, planToJson(plan));
}

static Plan planFromJson(const JsonReader& r, const json& j, int grasp_count);

Plan loadPlan(const std::string& path, int grasp_count) {
  JsonReader r(path);
  return planFromJson(r, r.parseFile(), grasp_count);
}

Plan parsePlan(const std::string& text, const std::string& path, int grasp_count) {
  JsonReader r(path);
  return planFromJson(r, r.parseText(text), grasp_count);
}

static Plan planFromJson(const JsonReader& r, const json& j, int grasp_count) {
  r.object(j, "");
  if (r.string(r.field(j, "", "format"), "format") != kPlanFormat)
    r.fail("format", std::string("must be \"") + kPlanFormat + "\"");
  Plan p;
  if (j.contains("scene")) p.scene = r.string(j["scene"], "scene");
  // A plan file is a solution: one that says it is not cannot be executed as one.
  if (j.contains("solved") && !r.boolean(j["solved"], "solved"))
    r.fail("solved", "is false: the file is not a solution (a plan that reaches its goal)");
  p.solved = true;
  if (j.contains("planning_time_s"))
    p.planning_time_s = r.number(j["planning_time_s"], "planning_time_s");
  if (j.contains("tree_nodes"))
    p.tree_nodes = static_cast<int>(r.integer(j["tree_nodes"], "tree_nodes", 0, 1L << 40));
  if (j.contains("handoffs"))
    p.handoffs = static_cast<int>(r.integer(j["handoffs"], "handoffs", 0, 1L << 40));
  if (j.contains("handoffs_needed"))
    p.handoffs_needed = static_cast<int>(r.integer(j["handoffs_needed"], "handoffs_needed", 0, 3));
  const json& wps = r.array(r.field(j, "", "waypoints"), "waypoints", 0);
  if (wps.empty()) r.fail("waypoints", "is empty");
  for (size_t i = 0; i < wps.size(); ++i) {
    const std::string at = "waypoints[" + std::to_string(i) + "]";
    r.object(wps[i], at);
    HybridState w;
    w.held.arm = static_cast<int>(r.integer(r.field(wps[i], at, "arm"), at + ".arm", 1, 2));
    w.held.grasp = static_cast<int>(
        r.integer(r.field(wps[i], at, "grasp"), at + ".grasp", 0, grasp_count - 1));
    w.needle = toPose(r.pose(r.field(wps[i], at, "needle"), at + ".needle"));
    p.waypoints.push_back(w);
  }
  const json& ms = r.array(r.field(j, "", "motions"), "motions", 0);
  double last_t = -1;
  for (size_t i = 0; i < ms.size(); ++i) {
    const std::string at = "motions[" + std::to_string(i) + "]";
    const json& mj = r.object(ms[i], at);
    Motion m;
    const std::string type = r.string(r.field(mj, at, "type"), at + ".type");
    const long nw = static_cast<long>(p.waypoints.size()) - 1;
    m.from = static_cast<int>(r.integer(r.field(mj, at, "from"), at + ".from", 0, nw));
    m.to = static_cast<int>(r.integer(r.field(mj, at, "to"), at + ".to", 0, nw));
    auto grasp = [&](const char* key) {
      return static_cast<int>(r.integer(r.field(mj, at, key), at + "." + key, 0, grasp_count - 1));
    };
    auto arm = [&](const char* key) {
      return static_cast<int>(r.integer(r.field(mj, at, key), at + "." + key, 1, 2));
    };
    auto point = [&](const char* key) {
      const std::string path = at + "." + key;
      const json& a = r.array(r.field(mj, at, key), path, 3);
      Eigen::Vector3d v;
      for (int c = 0; c < 3; ++c)
        v[c] = r.number(a[static_cast<size_t>(c)], path + "[" + std::to_string(c) + "]");
      return v;
    };
    if (type == "transfer") {
      m.type = Motion::Type::kTransfer;
      m.held = HeldBy{arm("arm"), grasp("grasp")};
    } else if (type == "drive") {
      m.type = Motion::Type::kDrive;
      m.held = HeldBy{arm("arm"), grasp("grasp")};
      m.stitch.entry = point("entry");
      m.stitch.exit = point("exit");
      if (mj.contains("normal")) m.stitch.normal = point("normal");
    } else if (type == "handoff") {
      m.type = Motion::Type::kHandoff;
      m.giver = HeldBy{arm("giver"), grasp("giver_grasp")};
      m.receiver = HeldBy{arm("receiver"), grasp("receiver_grasp")};
      if (m.giver.arm == m.receiver.arm)
        r.fail(at + ".receiver", "must be the other arm than the giver");
    } else {
      r.fail(at + ".type", "must be \"transfer\", \"handoff\" or \"drive\"");
    }
    const json& traj = r.array(r.field(mj, at, "trajectory"), at + ".trajectory", 0);
    if (traj.empty()) r.fail(at + ".trajectory", "is empty");
    for (size_t k = 0; k < traj.size(); ++k) {
      const std::string sat = at + ".trajectory[" + std::to_string(k) + "]";
      const json& sj = r.object(traj[k], sat);
      TrajectorySample s;
      s.t = r.number(r.field(sj, sat, "t"), sat + ".t");
      if (s.t < last_t) r.fail(sat + ".t", "time goes backwards");
      if (s.t > 1e6) r.fail(sat + ".t", "is more than 1e6 s");
      last_t = s.t;
      for (int a = 0; a < 2; ++a) {
        const std::string key = "psm" + std::to_string(a + 1);
        const json& qj = r.array(r.field(sj, sat, key), sat + "." + key, 7);
        for (int q = 0; q < 6; ++q)
          s.q[a][q] =
              r.number(qj[static_cast<size_t>(q)], sat + "." + key + "[" + std::to_string(q) + "]");
        s.jaw[a] = r.number(qj[6], sat + "." + key + "[6]");
        int bad = -1;
        if (!PsmKinematics::withinLimits(s.q[a], &bad))
          r.fail(sat + "." + key + "[" + std::to_string(bad) + "]",
                 std::string(PsmKinematics::jointName(bad)) + " is outside its joint limits");
        if (s.jaw[a] < 0 || s.jaw[a] > PsmKinematics::kJawOpen + 1e-9)
          r.fail(sat + "." + key + "[6]", "jaw must be in [0, 1]");
        const json& g = r.field(sj, sat, key + "_grasp");
        s.grasp[a] =
            g.is_null()
                ? -1
                : static_cast<int>(r.integer(g, sat + "." + key + "_grasp", 0, grasp_count - 1));
        if (sj.contains(key + "_at_needle"))
          s.at_needle[a] = r.boolean(sj[key + "_at_needle"], sat + "." + key + "_at_needle");
      }
      if (sj.contains("needle_in_tissue"))
        s.needle_in_tissue = r.boolean(sj["needle_in_tissue"], sat + ".needle_in_tissue");
      m.trajectory.push_back(s);
    }
    if (mj.contains("events")) {
      const json& ev = r.array(mj["events"], at + ".events", 0);
      for (size_t k = 0; k < ev.size(); ++k) {
        const std::string eat = at + ".events[" + std::to_string(k) + "]";
        const json& e = r.object(ev[k], eat);
        const std::string name = r.string(r.field(e, eat, "name"), eat + ".name");
        // It names a frame file: lower-case letters, digits and underscores only.
        if (name.empty() || name.size() > 40 ||
            name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
          r.fail(eat + ".name", "must be 1-40 of a-z, 0-9 and _");
        m.events.emplace_back(r.number(r.field(e, eat, "t"), eat + ".t"), name);
      }
    }
    p.motions.push_back(std::move(m));
  }
  return p;
}

}  // namespace nr
