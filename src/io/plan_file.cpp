#include "io/plan_file.h"

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/problem.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"

namespace nr {

using nlohmann::json;

namespace {

json sampleJson(const TrajectorySample& s) {
  json j{{"t", s.t}};
  for (int a : kArmNumbers) {
    json q = toJson(s.joints(a));
    q.push_back(s.jawOf(a));
    const std::string arm = "psm" + std::to_string(a);
    j[arm] = q;
    j[arm + "_grasp"] = s.graspOf(a) >= 0 ? json(s.graspOf(a)) : json(nullptr);
    if (s.atNeedle(a)) j[arm + "_at_needle"] = true;
  }
  if (s.needle_in_tissue) j["needle_in_tissue"] = true;
  if (s.needle) j["needle"] = toJson(toPoseData(*s.needle));
  return j;
}

// A drive's and a pull's turn of the needle (a pull's part, or the whole).
void psiRange(const Motion& m, json* mj) {
  if (m.type != Motion::Type::kDrive && m.type != Motion::Type::kPull) return;
  if (m.type == Motion::Type::kPull && !m.wholePull()) {
    (*mj)["psi_from"] = m.psi_from;
    (*mj)["psi_to"] = m.psi_to;
    return;
  }
  try {
    const NeedleDrive d = trackOf(m);
    const bool drive = m.type == Motion::Type::kDrive;
    (*mj)["psi_from"] = drive ? d.psiStart() : d.psiEnd();
    (*mj)["psi_to"] = drive ? d.psiEnd() : d.psiPull();
  } catch (const std::invalid_argument&) {
    // no track: nothing to say (the plan check says why)
  }
}

json motionJson(const Motion& m) {
  auto vec = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
  json mj{{"type", m.typeName()}, {"from", m.from}, {"to", m.to}};
  if (m.isHandoff()) {
    mj["giver"] = m.giver.arm;
    mj["receiver"] = m.receiver.arm;
    mj["giver_grasp"] = m.giver.grasp;
    mj["receiver_grasp"] = m.receiver.grasp;
  }
  if (m.type == Motion::Type::kRegrip) {
    mj["arm"] = m.held.arm;
    mj["from_grasp"] = m.giver.grasp;
    mj["to_grasp"] = m.receiver.grasp;
    mj["holder_during"] = m.holder_during;
  } else if (m.type != Motion::Type::kHandoff) {
    mj["arm"] = m.held.arm;
    mj["grasp"] = m.held.grasp;
  }
  if (m.inTissue()) {
    mj["entry"] = vec(m.stitch.entry);
    mj["exit"] = vec(m.stitch.exit);
    mj["normal"] = vec(m.stitch.normal);
    mj["psi_out"] = m.psi_out;
    if (!m.track_offset.isApprox(Pose::Identity(), 0))
      mj["needle_offset"] = toJson(toPoseData(m.track_offset));
    psiRange(m, &mj);
  }
  if (m.throw_number > 0) mj["throw"] = m.throw_number;
  json traj = json::array();
  for (const TrajectorySample& s : m.trajectory) traj.push_back(sampleJson(s));
  mj["trajectory"] = traj;
  if (!m.events.empty()) {
    json ev = json::array();
    for (const auto& [t, name] : m.events) ev.push_back({{"t", t}, {"name", name}});
    mj["events"] = ev;
  }
  return mj;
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
  for (const Motion& m : plan.motions) ms.push_back(motionJson(m));
  j["motions"] = ms;
  return j.dump(1) + "\n";
}

void savePlan(const std::string& path, const Plan& plan) {
  writeFileAtomically(path, planToJson(plan));
}

namespace {

// The fields of a plan file that are read as a plan's (path names the field in errors).
class PlanReader {
 public:
  PlanReader(const JsonReader& r, int grasp_count) : r_(r), grasps_(grasp_count) {}
  Plan plan(const json& j);

 private:
  void header(const json& j, Plan* p) const;
  HybridState waypoint(const json& w, const std::string& at) const;
  Motion motion(const json& mj, const std::string& at, long waypoints);
  void holders(const json& mj, const std::string& at, Motion* m) const;
  void stitch(const json& mj, const std::string& at, Motion* m) const;
  void psiRange(const json& mj, const std::string& at, Motion* m) const;
  TrajectorySample sample(const json& sj, const std::string& at);
  void readArm(const json& sj, const std::string& at, int arm, TrajectorySample* s) const;
  void events(const json& mj, const std::string& at, Motion* m) const;
  int grasp(const json& mj, const std::string& at, const char* key) const {
    return static_cast<int>(r_.integer(r_.field(mj, at, key), at + "." + key, 0, grasps_ - 1));
  }
  int arm(const json& mj, const std::string& at, const char* key) const {
    return static_cast<int>(r_.integer(r_.field(mj, at, key), at + "." + key, 1, 2));
  }
  Eigen::Vector3d point(const json& mj, const std::string& at, const char* key) const;
  const JsonReader& r_;
  int grasps_;
  double last_t_ = -1;  // samples' times never go backwards, across motions
};

Plan PlanReader::plan(const json& j) {
  r_.object(j, "");
  Plan p;
  header(j, &p);
  const json& wps = r_.array(r_.field(j, "", "waypoints"), "waypoints", 0);
  if (wps.empty()) r_.fail("waypoints", "is empty");
  for (size_t i = 0; i < wps.size(); ++i)
    p.waypoints.push_back(waypoint(wps[i], "waypoints[" + std::to_string(i) + "]"));
  const json& ms = r_.array(r_.field(j, "", "motions"), "motions", 0);
  for (size_t i = 0; i < ms.size(); ++i)
    p.motions.push_back(motion(ms[i], "motions[" + std::to_string(i) + "]",
                               static_cast<long>(p.waypoints.size()) - 1));
  return p;
}

void PlanReader::header(const json& j, Plan* p) const {
  if (r_.string(r_.field(j, "", "format"), "format") != kPlanFormat)
    r_.fail("format", std::string("must be \"") + kPlanFormat + "\"");
  if (j.contains("scene")) p->scene = r_.string(j["scene"], "scene");
  // A plan file is a solution: one that says it is not cannot be executed as one.
  if (j.contains("solved") && !r_.boolean(j["solved"], "solved"))
    r_.fail("solved", "is false: the file is not a solution (a plan that reaches its goal)");
  p->solved = true;
  if (j.contains("planning_time_s"))
    p->planning_time_s = r_.number(j["planning_time_s"], "planning_time_s");
  if (j.contains("tree_nodes"))
    p->tree_nodes = static_cast<int>(r_.integer(j["tree_nodes"], "tree_nodes", 0, 1L << 40));
  if (j.contains("handoffs"))
    p->handoffs = static_cast<int>(r_.integer(j["handoffs"], "handoffs", 0, 1L << 40));
  if (j.contains("handoffs_needed"))
    // Table I's count (at most 3) for each regrasp of the plan: one, or one per suture throw.
    p->handoffs_needed =
        static_cast<int>(r_.integer(j["handoffs_needed"], "handoffs_needed", 0, 3 * kMaxThrows));
}

HybridState PlanReader::waypoint(const json& w, const std::string& at) const {
  r_.object(w, at);
  HybridState s;
  s.held.arm = arm(w, at, "arm");
  s.held.grasp = grasp(w, at, "grasp");
  s.needle = toPose(r_.pose(r_.field(w, at, "needle"), at + ".needle"));
  return s;
}

Eigen::Vector3d PlanReader::point(const json& mj, const std::string& at, const char* key) const {
  const std::string path = at + "." + key;
  const json& a = r_.array(r_.field(mj, at, key), path, 3);
  Eigen::Vector3d v;
  for (int c = 0; c < 3; ++c)
    v[c] = r_.number(a[static_cast<size_t>(c)], path + "[" + std::to_string(c) + "]");
  return v;
}

Motion PlanReader::motion(const json& mj, const std::string& at, long waypoints) {
  r_.object(mj, at);
  Motion m;
  const std::string type = r_.string(r_.field(mj, at, "type"), at + ".type");
  m.from = static_cast<int>(r_.integer(r_.field(mj, at, "from"), at + ".from", 0, waypoints));
  m.to = static_cast<int>(r_.integer(r_.field(mj, at, "to"), at + ".to", 0, waypoints));
  const std::map<std::string, Motion::Type> types{
      {"transfer", Motion::Type::kTransfer}, {"handoff", Motion::Type::kHandoff},
      {"drive", Motion::Type::kDrive},       {"tip_handoff", Motion::Type::kTipHandoff},
      {"pull", Motion::Type::kPull},         {"regrip", Motion::Type::kRegrip},
      {"tighten", Motion::Type::kTighten}};
  const auto it = types.find(type);
  if (it == types.end())
    r_.fail(at + ".type",
            "must be \"transfer\", \"handoff\", \"drive\", \"tip_handoff\", \"pull\", "
            "\"regrip\" or \"tighten\"");
  m.type = it->second;
  holders(mj, at, &m);
  if (m.inTissue()) stitch(mj, at, &m);
  if (m.inTissue()) psiRange(mj, at, &m);
  if (mj.contains("throw"))
    m.throw_number = static_cast<int>(r_.integer(mj["throw"], at + ".throw", 1, kMaxThrows));
  const json& traj = r_.array(r_.field(mj, at, "trajectory"), at + ".trajectory", 0);
  if (traj.empty()) r_.fail(at + ".trajectory", "is empty");
  for (size_t k = 0; k < traj.size(); ++k)
    m.trajectory.push_back(sample(traj[k], at + ".trajectory[" + std::to_string(k) + "]"));
  if (mj.contains("events")) events(mj, at, &m);
  return m;
}

void PlanReader::holders(const json& mj, const std::string& at, Motion* m) const {
  if (m->isHandoff()) {
    m->giver = HeldBy{arm(mj, at, "giver"), grasp(mj, at, "giver_grasp")};
    m->receiver = HeldBy{arm(mj, at, "receiver"), grasp(mj, at, "receiver_grasp")};
    if (m->giver.arm == m->receiver.arm)
      r_.fail(at + ".receiver", "must be the other arm than the giver");
  }
  if (m->type == Motion::Type::kRegrip) {
    const int a = arm(mj, at, "arm");
    m->giver = HeldBy{a, grasp(mj, at, "from_grasp")};
    m->held = m->receiver = HeldBy{a, grasp(mj, at, "to_grasp")};
    m->holder_during = static_cast<int>(
        r_.integer(r_.field(mj, at, "holder_during"), at + ".holder_during", 0, 2));
    if (m->holder_during != 0)
      r_.fail(at + ".holder_during",
              "must be 0: the tissue holds the needle while its arm re-grips");
  } else if (m->type == Motion::Type::kTipHandoff)
    m->held = m->receiver;
  else if (m->type != Motion::Type::kHandoff)
    m->held = HeldBy{arm(mj, at, "arm"), grasp(mj, at, "grasp")};
}

void PlanReader::psiRange(const json& mj, const std::string& at, Motion* m) const {
  const bool has = mj.contains("psi_from") || mj.contains("psi_to");
  if (!has) return;  // a plan from before parts: every drive and pull whole
  if (m->type != Motion::Type::kDrive && m->type != Motion::Type::kPull)
    r_.fail(at + ".psi_from", "only a drive or a pull turns the needle");
  const double from = r_.number(r_.field(mj, at, "psi_from"), at + ".psi_from");
  const double to = r_.number(r_.field(mj, at, "psi_to"), at + ".psi_to");
  std::optional<NeedleDrive> track;
  try {
    track.emplace(trackOf(*m));
  } catch (const std::invalid_argument&) {
    return;  // no track to hold them to: the plan check says why
  }
  const NeedleDrive& d = *track;
  constexpr double kRounding = 1e-9;  // rad, as the file writes them
  const bool drive = m->type == Motion::Type::kDrive;
  const double lo = drive ? d.psiStart() : d.psiEnd(), hi = drive ? d.psiEnd() : d.psiPull();
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "] rad";
  const bool from_bad = drive ? std::abs(from - lo) > kRounding : !(from >= lo - kRounding);
  const bool to_bad = drive ? std::abs(to - hi) > kRounding : !(to <= hi + kRounding && to > from);
  if (from_bad || to_bad)
    r_.fail(at + (from_bad ? ".psi_from" : ".psi_to"),
            drive ? "a drive turns the needle over " + range + ", its pre-drive angle to psi_end"
                  : "a pull's part lies in [psi_end, psi_pull] = " + range +
                        ", psi_from before psi_to");
  if (drive) return;
  if (std::abs(from - lo) > kRounding || std::abs(to - hi) > kRounding) {
    m->psi_from = from;
    m->psi_to = to;
  }
}

void PlanReader::stitch(const json& mj, const std::string& at, Motion* m) const {
  m->stitch.entry = point(mj, at, "entry");
  m->stitch.exit = point(mj, at, "exit");
  if (mj.contains("normal")) m->stitch.normal = point(mj, at, "normal");
  if (mj.contains("needle_offset"))
    m->track_offset = toPose(r_.pose(mj["needle_offset"], at + ".needle_offset"));
  if (!mj.contains("psi_out")) return;
  m->psi_out = r_.number(mj["psi_out"], at + ".psi_out");
  if (!(m->psi_out > 0 && m->psi_out < NeedleDrive::kPi))
    r_.fail(at + ".psi_out", "must be in (0, pi) rad");
}

TrajectorySample PlanReader::sample(const json& sj, const std::string& at) {
  r_.object(sj, at);
  TrajectorySample s;
  s.t = r_.number(r_.field(sj, at, "t"), at + ".t");
  if (s.t < last_t_) r_.fail(at + ".t", "time goes backwards");
  if (s.t > 1e6) r_.fail(at + ".t", "is more than 1e6 s");
  last_t_ = s.t;
  for (int a = 1; a <= 2; ++a) readArm(sj, at, a, &s);
  if (sj.contains("needle_in_tissue"))
    s.needle_in_tissue = r_.boolean(sj["needle_in_tissue"], at + ".needle_in_tissue");
  if (sj.contains("needle")) s.needle = toPose(r_.pose(sj["needle"], at + ".needle"));
  return s;
}

void PlanReader::readArm(const json& sj, const std::string& at, int arm,
                         TrajectorySample* s) const {
  const std::string key = "psm" + std::to_string(arm);
  const std::string path = at + "." + key;
  const json& qj = r_.array(r_.field(sj, at, key), path, 7);
  Joints& q = s->joints(arm);
  for (int j = 0; j < 6; ++j)
    q[j] = r_.number(qj[static_cast<size_t>(j)], path + "[" + std::to_string(j) + "]");
  s->jawOf(arm) = r_.number(qj[6], path + "[6]");
  int bad = -1;
  if (!PsmKinematics::withinLimits(q, &bad))
    r_.fail(path + "[" + std::to_string(bad) + "]",
            std::string(PsmKinematics::jointName(bad)) + " is outside its joint limits");
  constexpr double kRounding = 1e-9;  // rad: a jaw written at its widest, up to rounding
  if (s->jawOf(arm) < 0 || s->jawOf(arm) > PsmKinematics::kJawOpen + kRounding)
    r_.fail(path + "[6]", "jaw must be in [0, 1]");
  const json& g = r_.field(sj, at, key + "_grasp");
  s->graspOf(arm) =
      g.is_null() ? -1 : static_cast<int>(r_.integer(g, path + "_grasp", 0, grasps_ - 1));
  if (sj.contains(key + "_at_needle"))
    s->atNeedle(arm) = r_.boolean(sj[key + "_at_needle"], path + "_at_needle");
}

void PlanReader::events(const json& mj, const std::string& at, Motion* m) const {
  const json& ev = r_.array(mj["events"], at + ".events", 0);
  for (size_t k = 0; k < ev.size(); ++k) {
    const std::string eat = at + ".events[" + std::to_string(k) + "]";
    const json& e = r_.object(ev[k], eat);
    const std::string name = r_.string(r_.field(e, eat, "name"), eat + ".name");
    // It names a frame file: lower-case letters, digits and underscores only.
    if (name.empty() || name.size() > 40 ||
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      r_.fail(eat + ".name", "must be 1-40 of a-z, 0-9 and _");
    m->events.emplace_back(r_.number(r_.field(e, eat, "t"), eat + ".t"), name);
  }
}

Plan planFromJson(const JsonReader& r, const json& j, int grasp_count) {
  return PlanReader(r, grasp_count).plan(j);
}

}  // namespace

Plan loadPlan(const std::string& path, int grasp_count) {
  JsonReader r(path);
  return planFromJson(r, r.parseFile(), grasp_count);
}

Plan parsePlan(const std::string& text, const std::string& path, int grasp_count) {
  JsonReader r(path);
  return planFromJson(r, r.parseText(text), grasp_count);
}

}  // namespace nr
