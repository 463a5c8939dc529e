// Owns recording an executed run at a fixed rate, for demonstrations and for Python: at each
// recording instant the measured joints, jaws and needle pose, the grasp each arm's weld holds,
// and the joint targets the arms are commanded to. It watches as a monitor does and judges
// nothing.
#pragma once

#include <functional>
#include <vector>

#include "simulation/monitor.h"

namespace nr {

struct TraceSample {
  double t = 0;
  Joints q[2] = {Joints::Zero(), Joints::Zero()};  // measured, PSM1's first
  double jaw[2] = {0, 0};                          // measured opening (rad)
  int grasp[2] = {-1, -1};                         // the grasp each arm's weld holds (-1: none)
  Eigen::Vector3d needle_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond needle_quat = Eigen::Quaterniond::Identity();
  // The command in force: where the arms' position servos are driving them.
  Joints target_q[2] = {Joints::Zero(), Joints::Zero()};
  double target_jaw[2] = {0, 0};
};

class TraceRecorder : public Monitor {
 public:
  // `at_sample`, when given, is called at every recording instant with the simulation's data (a
  // picture of that instant).
  using SampleHook = std::function<void(const mjData*)>;
  explicit TraceRecorder(double rate_hz, SampleHook at_sample = {});
  void start(const StepView& v) override { record(v); }
  void step(const StepView& v) override;
  void judge(Verdict&) const override {}
  const std::vector<TraceSample>& samples() const { return samples_; }

 private:
  void record(const StepView& v);
  double period_;
  SampleHook at_sample_;
  double next_t_ = 0;
  std::vector<TraceSample> samples_;
};

}  // namespace nr
