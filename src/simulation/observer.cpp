#include "simulation/observer.h"

#include "grasps/grasp_capture.h"

namespace nr {

Observation OracleObserver::observe(const LookAt& at) {
  const auto [slide, roll] = draws_.observation();
  Observation o;
  o.arm = at.arm;
  o.t = at.d ? at.d->time : 0;
  o.grasp = offsetGrasp(at.true_grasp, slide, roll);
  o.slide_sigma_m = sigma_slide_m_;
  o.roll_sigma_rad = sigma_roll_rad_;
  looks_.push_back(LookRecord(o, at));
  return o;
}

}  // namespace nr
