#include "uncertainty/uncertainty_report.h"

namespace nr {

const FieldTable<UncertaintyReport>& UncertaintyReport::fields() {
  using U = UncertaintyReport;
  static const FieldTable<U> t = FieldTable<U>()
                                     .add("grasp_noise", &U::grasp_noise)
                                     .add("observe_noise", &U::observe_noise)
                                     .add("perturbation_rad", &U::perturbation_rad)
                                     .add("closed_loop", &U::closed_loop)
                                     .add("closures", &U::closures)
                                     .add("misses", &U::misses)
                                     .add("looks", &U::looks)
                                     .add("replans", &U::replans)
                                     .add("corrections", &U::corrections)
                                     .add("replans_failed", &U::replans_failed)
                                     .add("replan_time_s", &U::replan_time_s)
                                     .add("max_belief_error_mm", &U::max_belief_error_mm)
                                     .add("max_belief_error_deg", &U::max_belief_error_deg)
                                     .add("final_grasp_error_mm", &U::final_grasp_error_mm)
                                     .add("final_grasp_error_deg", &U::final_grasp_error_deg)
                                     .add("dropped", &U::dropped)
                                     .add("gave_up", &U::gave_up)
                                     .when([](const U& u) { return !u.gave_up.empty(); });
  return t;
}

}  // namespace nr
