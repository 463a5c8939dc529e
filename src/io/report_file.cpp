#include "io/report_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace nr {

using nlohmann::json;

namespace {
// JSON has no NaN: an unmeasured number is null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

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
                      {"max_tracking_error_mm", num(v.max_tracking_error_mm)},
                      {"max_needle_error_mm", num(v.max_needle_error_mm)},
                      {"max_needle_error_deg", num(v.max_needle_error_deg)},
                      {"final_grasp_error_mm", num(v.final_grasp_error_mm)},
                      {"final_grasp_error_deg", num(v.final_grasp_error_deg)},
                      {"final_needle_error_mm", num(v.final_needle_error_mm)},
                      {"final_needle_error_deg", num(v.final_needle_error_deg)},
                      {"unexpected_contacts", v.unexpected_contacts},
                      {"sim_time_s", v.sim_time_s}};
  } else {
    j["execution"] = nullptr;
  }
  if (r.stitch) {
    const StitchReport& s = *r.stitch;
    auto holder = [](const HolderRank& h) {
      return json{{"arm", h.arm},
                  {"grasp", h.grasp},
                  {"drive_margin", num(h.drive_margin)},
                  {"manipulability", num(h.manipulability)}};
    };
    json ranking = json::array();
    for (const HolderRank& h : s.ranking) ranking.push_back(holder(h));
    // The errors are the executed run's; null when nothing was executed.
    const bool ran = r.execution.has_value();
    j["stitch"] = {{"arm", s.chosen.arm},
                   {"grasp", s.chosen.grasp},
                   {"drive_margin", num(s.chosen.drive_margin)},
                   {"manipulability", num(s.chosen.manipulability)},
                   {"candidates_feasible", s.candidates_feasible},
                   {"entry_error_mm", num(ran ? r.execution->entry_error_mm : NAN)},
                   {"exit_error_mm", num(ran ? r.execution->exit_error_mm : NAN)},
                   {"max_off_circle_mm", num(ran ? r.execution->max_off_circle_mm : NAN)},
                   {"choice_time_s", s.choice_time_s},
                   {"drive_time_s", s.drive_time_s},
                   {"ranking", ranking}};
  }
  return j.dump(2) + "\n";
}

void saveReport(const std::string& path, const Report& r) {
  writeFileAtomically(path, reportToJson(r));
}

}  // namespace nr
