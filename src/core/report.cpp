#include "core/report.h"

namespace nr {

const FieldTable<Verdict>& verdictFields() {
  static const FieldTable<Verdict> t =
      FieldTable<Verdict>()
          .add("verified", &Verdict::verified)
          .add("needle_dropped", &Verdict::needle_dropped)
          .add("max_tracking_error_mm", &Verdict::max_tracking_error_mm)
          .add("max_needle_error_mm", &Verdict::max_needle_error_mm)
          .add("max_needle_error_deg", &Verdict::max_needle_error_deg)
          .add("final_grasp_error_mm", &Verdict::final_grasp_error_mm)
          .add("final_grasp_error_deg", &Verdict::final_grasp_error_deg)
          .add("final_needle_error_mm", &Verdict::final_needle_error_mm)
          .add("final_needle_error_deg", &Verdict::final_needle_error_deg)
          .add("unexpected_contacts", &Verdict::unexpected_contacts)
          .add("sim_time_s", &Verdict::sim_time_s);
  return t;
}

const FieldTable<Report>& Report::planningFields() {
  static const FieldTable<Report> t =
      FieldTable<Report>()
          .add("solved", &Report::solved)
          .add("time_s", &Report::planning_time_s)
          .add("handoffs", &Report::handoffs)
          .add("handoffs_needed", &Report::handoffs_needed)
          .add("motions", &Report::motions)
          .add("tree_nodes", &Report::tree_nodes)
          .add("state_checks", &Report::state_checks)
          .add("motion_checks", &Report::motion_checks)
          .add("plan_samples_rechecked", &Report::plan_samples_checked);
  return t;
}

}  // namespace nr
