#include "io/report_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/json_fields.h"

namespace nr {

using nlohmann::json;

namespace {

json holderJson(const HolderRank& h, const char* margin) {
  return json{{"arm", h.arm},
              {"grasp", h.grasp},
              {margin, finiteOrNull(h.margin)},
              {"manipulability", finiteOrNull(h.manipulability)}};
}

// One throw: as planned, and as executed (the verdict's throw of that number, if it ran).
json throwJson(const ThrowReport& t, const Verdict::Throw* ran) {
  json ranking = json::array();
  for (const ThrowReport::Pair& p : t.ranking)
    ranking.push_back({{"driver", holderJson(p.driver, "drive_margin")},
                       {"puller", holderJson(p.puller, "pull_margin")},
                       {"score", finiteOrNull(p.score)}});
  const double nan = std::nan("");
  return json{{"throw", t.number},
              {"entry", {t.entry.x(), t.entry.y(), t.entry.z()}},
              {"exit", {t.exit.x(), t.exit.y(), t.exit.z()}},
              {"driver", holderJson(t.driver, "drive_margin")},
              {"puller", holderJson(t.puller, "pull_margin")},
              {"psi_out", t.psi_out},
              {"planned", t.planned},
              {"handoffs_before", t.handoffs_before},
              {"entry_error_mm", finiteOrNull(ran ? ran->entry_error_mm : nan)},
              {"exit_error_mm", finiteOrNull(ran ? ran->exit_error_mm : nan)},
              {"max_off_circle_mm", finiteOrNull(ran ? ran->max_off_circle_mm : nan)},
              {"pull_max_off_circle_mm", finiteOrNull(ran ? ran->pull_max_off_circle_mm : nan)},
              {"pulled_height_mm", finiteOrNull(ran ? ran->pulled_height_mm : nan)},
              {"pulled_out", ran && ran->pulled_out},
              {"verified", ran && ran->verified},
              {"choice_time_s", t.choice_time_s},
              {"regrasp_time_s", t.regrasp_time_s},
              {"drive_time_s", t.drive_time_s},
              {"pull_time_s", t.pull_time_s},
              {"ranking", ranking}};
}

json sutureJson(const Report& r) {
  json throws = json::array();
  int planned = 0, verified = 0;
  for (const ThrowReport& t : r.suture) {
    const Verdict::Throw* ran = nullptr;
    if (r.execution)
      for (const Verdict::Throw& v : r.execution->throws)
        if (v.number == t.number) ran = &v;
    planned += t.planned;
    verified += ran && ran->verified;
    throws.push_back(throwJson(t, ran));
  }
  return json{{"throws_planned", planned}, {"throws_verified", verified}, {"throws", throws}};
}

}  // namespace

json uncertaintyJson(const UncertaintyReport& u) {
  json j = {{"grasp_noise", {u.grasp_noise[0], u.grasp_noise[1]}},
            {"observe_noise", {u.observe_noise[0], u.observe_noise[1]}},
            {"perturbation_rad", u.perturbation_rad ? json(*u.perturbation_rad) : json(nullptr)},
            {"closed_loop", u.closed_loop},
            {"closures", u.closures},
            {"misses", u.misses},
            {"replans", u.replans},
            {"corrections", u.corrections},
            {"replans_failed", u.replans_failed},
            {"replan_time_s", u.replan_time_s},
            {"max_belief_error_mm", u.max_belief_error_mm},
            {"max_belief_error_deg", u.max_belief_error_deg},
            {"final_grasp_error_mm", finiteOrNull(u.final_grasp_error_mm)},
            {"final_grasp_error_deg", finiteOrNull(u.final_grasp_error_deg)},
            {"dropped", u.dropped}};
  if (!u.gave_up.empty()) j["gave_up"] = u.gave_up;
  return j;
}

std::string reportToJson(const Report& r) {
  json j{{"format", "needle-regrasp-report/1"},
         {"planning",
          {{"solved", r.solved},
           {"time_s", r.planning_time_s},
           {"handoffs", r.handoffs},
           {"handoffs_needed", r.handoffs_needed},
           {"motions", r.motions},
           {"tree_nodes", r.tree_nodes},
           {"state_checks", r.state_checks},
           {"motion_checks", r.motion_checks},
           {"plan_samples_rechecked", r.plan_samples_checked}}},
         {"frames", r.frames},
         {"files", r.files},
         {"failures", r.failures}};
  if (r.execution) {
    const Verdict& v = *r.execution;
    j["execution"] = {{"verified", v.verified},
                      {"needle_dropped", v.needle_dropped},
                      {"max_tracking_error_mm", finiteOrNull(v.max_tracking_error_mm)},
                      {"max_needle_error_mm", finiteOrNull(v.max_needle_error_mm)},
                      {"max_needle_error_deg", finiteOrNull(v.max_needle_error_deg)},
                      {"final_grasp_error_mm", finiteOrNull(v.final_grasp_error_mm)},
                      {"final_grasp_error_deg", finiteOrNull(v.final_grasp_error_deg)},
                      {"final_needle_error_mm", finiteOrNull(v.final_needle_error_mm)},
                      {"final_needle_error_deg", finiteOrNull(v.final_needle_error_deg)},
                      {"unexpected_contacts", v.unexpected_contacts},
                      {"sim_time_s", v.sim_time_s}};
  } else {
    j["execution"] = nullptr;
  }
  if (r.stitch) {
    const StitchReport& s = *r.stitch;
    json ranking = json::array();
    for (const HolderRank& h : s.ranking) ranking.push_back(holderJson(h, "drive_margin"));
    // The errors are the executed run's; null when nothing was executed.
    const bool ran = r.execution.has_value();
    j["stitch"] = {{"arm", s.chosen.arm},
                   {"grasp", s.chosen.grasp},
                   {"drive_margin", finiteOrNull(s.chosen.margin)},
                   {"manipulability", finiteOrNull(s.chosen.manipulability)},
                   {"candidates_feasible", s.candidates_feasible},
                   {"entry_error_mm", finiteOrNull(ran ? r.execution->entry_error_mm : NAN)},
                   {"exit_error_mm", finiteOrNull(ran ? r.execution->exit_error_mm : NAN)},
                   {"max_off_circle_mm", finiteOrNull(ran ? r.execution->max_off_circle_mm : NAN)},
                   {"choice_time_s", s.choice_time_s},
                   {"drive_time_s", s.drive_time_s},
                   {"ranking", ranking}};
  }
  if (!r.suture.empty()) j["suture"] = sutureJson(r);
  if (r.uncertainty) j["uncertainty"] = uncertaintyJson(*r.uncertainty);
  return j.dump(2) + "\n";
}

void saveReport(const std::string& path, const Report& r) {
  writeFileAtomically(path, reportToJson(r));
}

}  // namespace nr
