#include "simulation/trace_recorder.h"

#include <stdexcept>
#include <utility>

namespace nr {

TraceRecorder::TraceRecorder(double rate_hz, SampleHook at_sample)
    : period_(1.0 / rate_hz), at_sample_(std::move(at_sample)) {
  if (!(rate_hz > 0 && rate_hz <= 1000))
    throw std::invalid_argument("a recording rate must be in (0, 1000] Hz");
}

void TraceRecorder::step(const StepView& v) {
  // Half a step early counts as on time: the physics steps do not land on the rate's instants.
  if (v.d->time + 0.5 * v.m->opt.timestep >= next_t_) record(v);
}

void TraceRecorder::record(const StepView& v) {
  TraceSample s;
  s.t = v.d->time;
  for (int number : kArmNumbers) {
    const ArmIndex& arm = v.scene.arm(number);
    const int a = number - 1;
    for (int j = 0; j < 6; ++j) s.q[a][j] = v.d->qpos[arm.qpos[static_cast<size_t>(j)]];
    s.jaw[a] = v.d->qpos[arm.jaw_qpos[0]] - v.d->qpos[arm.jaw_qpos[1]];
    s.grasp[a] = v.welds.on(number) ? v.planned.graspOf(number) : -1;
    s.target_q[a] = v.commandOf(number).q;
    s.target_jaw[a] = v.commandOf(number).jaw;
  }
  const double* p = v.d->qpos + v.scene.needleQpos();
  s.needle_pos = Eigen::Vector3d(p[0], p[1], p[2]);
  s.needle_quat = Eigen::Quaterniond(p[3], p[4], p[5], p[6]);
  samples_.push_back(s);
  next_t_ = static_cast<double>(samples_.size()) * period_;
  if (at_sample_) at_sample_(v.d);
}

}  // namespace nr
