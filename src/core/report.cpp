#include "core/report.h"

namespace nr {

const FieldTable<Verdict>& verdictFields() {
  using V = Verdict;
  // Errors in millimetres and degrees go together.
  static const FieldTable<V> t =
      FieldTable<V>()
          .add({{"verified", &V::verified}, {"needle_dropped", &V::needle_dropped}})
          .add("max_tracking_error_mm", &V::max_tracking_error_mm)
          .add({{"max_needle_error_mm", &V::max_needle_error_mm},
                {"max_needle_error_deg", &V::max_needle_error_deg}})
          .add({{"final_grasp_error_mm", &V::final_grasp_error_mm},
                {"final_grasp_error_deg", &V::final_grasp_error_deg}})
          .add({{"final_needle_error_mm", &V::final_needle_error_mm},
                {"final_needle_error_deg", &V::final_needle_error_deg}})
          .add({{"unexpected_contacts", &V::unexpected_contacts}, {"sim_time_s", &V::sim_time_s}});
  return t;
}

const FieldTable<Report>& Report::planningFields() {
  static const FieldTable<Report> t =
      FieldTable<Report>()
          .add({{"solved", &Report::solved}, {"time_s", &Report::planning_time_s}})
          .add({{"handoffs", &Report::handoffs}, {"handoffs_needed", &Report::handoffs_needed}})
          .add({{"motions", &Report::motions}, {"tree_nodes", &Report::tree_nodes}})
          .add({{"state_checks", &Report::state_checks}, {"motion_checks", &Report::motion_checks}})
          .add("plan_samples_rechecked", &Report::plan_samples_checked);
  return t;
}

}  // namespace nr
