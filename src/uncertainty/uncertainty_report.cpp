#include "uncertainty/uncertainty_report.h"

namespace nr {

const FieldTable<UncertaintyReport>& UncertaintyReport::fields() {
  using U = UncertaintyReport;
  static const FieldTable<U> t =
      FieldTable<U>()
          .add({{"grasp_noise", &U::grasp_noise}, {"observe_noise", &U::observe_noise}})
          .add({{"perturbation_rad", &U::perturbation_rad}, {"closed_loop", &U::closed_loop}})
          .add({{"closures", &U::closures}, {"misses", &U::misses}, {"looks", &U::looks}})
          .add({{"replans", &U::replans}, {"corrections", &U::corrections}})
          .add({{"replans_failed", &U::replans_failed}, {"replan_time_s", &U::replan_time_s}})
          .add("max_belief_error_mm", &U::max_belief_error_mm)
          .add("max_belief_error_deg", &U::max_belief_error_deg)
          .add("final_grasp_error_mm", &U::final_grasp_error_mm)
          .add({{"final_grasp_error_deg", &U::final_grasp_error_deg}, {"dropped", &U::dropped}})
          .add("gave_up", &U::gave_up)
          .when([](const U& u) { return !u.gave_up.empty(); });
  return t;
}

}  // namespace nr
