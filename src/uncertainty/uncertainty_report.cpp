#include "uncertainty/uncertainty_report.h"

#include <cmath>

#include "core/stats.h"
#include "grasps/grasp_capture.h"

namespace nr {

ObservationReport observationReport(const LookRecord& look) {
  ObservationReport r;
  r.t = look.o.t;
  r.arm = look.o.arm;
  r.seen = look.o.seen;
  const GraspDifference truth = graspDifference(look.expected, look.truth);
  r.true_slide_mm = truth.slide_m * 1000;
  r.true_roll_deg = truth.roll_rad * kRadToDeg;
  r.residual_px = look.residual_px;
  r.time_s = look.time_s;
  if (!look.o.seen) {
    const double none = std::numeric_limits<double>::quiet_NaN();
    r.est_slide_mm = r.est_roll_deg = r.error_mm = r.error_deg = none;
    r.tip_error_mm = r.middle_error_mm = r.base_error_mm = none;
    return r;
  }
  const GraspDifference est = graspDifference(look.expected, look.o.grasp);
  const GraspDifference err = graspDifference(look.truth, look.o.grasp);
  r.est_slide_mm = est.slide_m * 1000;
  r.est_roll_deg = est.roll_rad * kRadToDeg;
  r.error_mm = err.slide_m * 1000;
  r.error_deg = err.roll_rad * kRadToDeg;
  const NeedlePointErrors points = needlePointErrors(look.truth, look.o.grasp);
  r.tip_error_mm = points.tip_m * 1000;
  r.middle_error_mm = points.middle_m * 1000;
  r.base_error_mm = points.base_m * 1000;
  return r;
}

void summariseObservations(UncertaintyReport& r) {
  std::vector<double> tip, time;
  r.observations_refused = 0;
  for (const ObservationReport& o : r.observations) {
    if (!o.seen) {
      ++r.observations_refused;
      continue;
    }
    tip.push_back(o.tip_error_mm);
    time.push_back(o.time_s);
  }
  r.observation_tip_error_mm_median = quantile(tip, 0.5);
  r.observation_tip_error_mm_p95 = quantile(tip, 0.95);
  r.observation_time_s_median = quantile(time, 0.5);
}

const FieldTable<ObservationReport>& ObservationReport::fields() {
  using O = ObservationReport;
  static const FieldTable<O> t =
      FieldTable<O>()
          .add({{"t", &O::t}, {"arm", &O::arm}, {"seen", &O::seen}})
          .add({{"true_slide_mm", &O::true_slide_mm}, {"true_roll_deg", &O::true_roll_deg}})
          .add({{"est_slide_mm", &O::est_slide_mm}, {"est_roll_deg", &O::est_roll_deg}})
          .add({{"error_mm", &O::error_mm}, {"error_deg", &O::error_deg}})
          .add({{"tip_error_mm", &O::tip_error_mm}, {"base_error_mm", &O::base_error_mm}})
          .add({{"middle_error_mm", &O::middle_error_mm}, {"residual_px", &O::residual_px}})
          .add("time_s", &O::time_s);
  return t;
}

const FieldTable<UncertaintyReport>& UncertaintyReport::fields() {
  using U = UncertaintyReport;
  static const FieldTable<U> t =
      FieldTable<U>()
          .add("observer", &U::observer)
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
          .when([](const U& u) { return !u.gave_up.empty(); })
          .add("observations", &U::observations, ObservationReport::fields())
          .add("observation_tip_error_mm_median", &U::observation_tip_error_mm_median)
          .add("observation_tip_error_mm_p95", &U::observation_tip_error_mm_p95)
          .add("observation_time_s_median", &U::observation_time_s_median)
          .add({{"observations_refused", &U::observations_refused}, {"detours", &U::detours}});
  return t;
}

}  // namespace nr
