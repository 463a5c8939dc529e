#include "simulation/observer.h"

#include "grasps/grasp_capture.h"

namespace nr {

Observation OracleObserver::observe(const LookAt& at) {
  const auto [slide, roll] = draws_.observation();
  Observation o;
  o.arm = at.arm;
  o.t = at.d ? at.d->time : 0;
  o.grasp = offsetGrasp(at.true_grasp, slide, roll);
  looks_.push_back(LookRecord{o, at.true_grasp, at.at_closure});
  return o;
}

}  // namespace nr
