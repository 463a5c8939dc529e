// Owns running a plan in MuJoCo dynamics: the needle a free body under gravity, the arms on
// PD position servos that track the plan's joint trajectories (velocity fed forward, gravity
// and bias forces compensated), grasps as the psmN_grasp welds switched when the plan says an
// arm starts or stops holding, each switched on at the jaw-to-needle pose of that instant.
// Nothing moves the needle but the welds. It measures; the verifier judges.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grasps/grasp_set.h"
#include "io/plan.h"
#include "simulation/scene_model.h"

namespace nr {

struct ContactEvent {
  double t = 0;
  std::string body1, body2;
};

struct ExecutionTrace {
  double sim_time_s = 0;
  // The needle against where the plan puts it (FK of the planned holder joints x grasp).
  double max_needle_error_m = 0, max_needle_error_rad = 0, worst_needle_time_s = 0;
  // Commanded against simulated tool tip, both arms.
  double max_tracking_error_m = 0;
  // Contacts other than the jaws of an arm that holds the needle with the needle: the first
  // instant of every distinct pair, and how many steps had any.
  std::vector<ContactEvent> unexpected_contacts;
  long unexpected_contact_steps = 0;
  // Time with neither weld on, and when it first happened (-1: never).
  double time_without_grasp_s = 0, first_time_without_grasp_s = -1;
  // Steps on which a servo hit its force limit, and the first joint that did.
  long saturated_steps = 0;
  std::string first_saturated_actuator;
  // Weld switch-ons that did not take (the constraint could not be made active).
  std::vector<std::string> failed_grasps;
  // At the end: which welds are on, and the needle in each tool-tip frame.
  bool holding_at_end[2] = {false, false};
  Eigen::Isometry3d needle_in_tip_at_end[2] = {Eigen::Isometry3d::Identity(),
                                               Eigen::Isometry3d::Identity()};
};

// Faults to inject, for showing that the verifier catches them. All off by default.
struct ExecutionFaults {
  int disable_weld_of_arm = 0;          // that arm's grasp weld never switches on (1 or 2)
  int weaken_servos_of_arm = 0;         // that arm's servos get 1/1000 of their force range
  bool knock_with_resting_arm = false;  // from knock_at_s the arm not holding drives its
  double knock_at_s = 0;                // shaft through the needle over one second
};

// Called at the start, at the end of every motion and at the very end, with a label.
using FrameHook = std::function<void(const std::string& label, const mjData* d)>;

class Executor {
 public:
  explicit Executor(std::shared_ptr<const SceneModel> scene);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  ExecutionTrace run(const Plan& plan, const GraspSet& grasps, const FrameHook& frames = {},
                     const ExecutionFaults& faults = {});
  double settleTime() const { return settle_s_; }

 private:
  std::shared_ptr<const SceneModel> scene_;
  mjModel* model_ = nullptr;  // own copy: eq_active and eq_data live in mjModel in 2.2.2
  mjData* data_ = nullptr;
  double settle_s_ = 0.3;
};

}  // namespace nr
