#include "simulation/verifier.h"

#include <cmath>
#include <sstream>

namespace nr {
namespace {
constexpr double kRadToDeg = 57.295779513082320876;

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}
}  // namespace

Verdict verify(const ExecutionTrace& tr, const HeldBy& goal, const GraspSet& grasps,
               const VerifyTolerances& tol) {
  Verdict v;
  v.sim_time_s = tr.sim_time_s;
  v.max_tracking_error_mm = tr.max_tracking_error_m * 1000;
  v.max_needle_error_mm = tr.max_needle_error_m * 1000;
  v.max_needle_error_deg = tr.max_needle_error_rad * kRadToDeg;
  v.unexpected_contacts = static_cast<int>(tr.unexpected_contacts.size());

  v.needle_dropped =
      tr.max_needle_error_m > tol.needle_m || v.max_needle_error_deg > tol.needle_deg;
  if (v.needle_dropped)
    v.failures.push_back(
        "needle dropped: it left its planned pose by " + fmt(v.max_needle_error_mm) + " mm / " +
        fmt(v.max_needle_error_deg) + " deg (limit " + fmt(tol.needle_m * 1000) + " mm / " +
        fmt(tol.needle_deg) + " deg), worst at t = " + fmt(tr.worst_needle_time_s, 4) + " s");
  if (tr.first_time_without_grasp_s >= 0)
    v.failures.push_back("no gripper held the needle for " + fmt(tr.time_without_grasp_s, 3) +
                         " s, first at t = " + fmt(tr.first_time_without_grasp_s, 4) + " s");
  for (const std::string& g : tr.failed_grasps)
    v.failures.push_back("grasp weld failed to engage: " + g);
  for (const ContactEvent& c : tr.unexpected_contacts)
    v.failures.push_back("unexpected contact between " + c.body1 + " and " + c.body2 +
                         " at t = " + fmt(c.t, 4) + " s");
  if (tr.saturated_steps > 0)
    v.failures.push_back("actuator " + tr.first_saturated_actuator + " saturated (" +
                         std::to_string(tr.saturated_steps) + " steps at its force limit)");

  const int g = goal.arm - 1;
  if (!tr.holding_at_end[g]) {
    v.failures.push_back("PSM" + std::to_string(goal.arm) + " does not hold the needle at the end");
    v.final_grasp_error_mm = v.final_grasp_error_deg = std::nan("");
  } else {
    const Eigen::Isometry3d& want = grasps[goal.grasp].needle_in_tip;
    const Eigen::Isometry3d& got = tr.needle_in_tip_at_end[g];
    v.final_grasp_error_mm = (want.translation() - got.translation()).norm() * 1000;
    v.final_grasp_error_deg =
        Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle() * kRadToDeg;
    if (v.final_grasp_error_mm > tol.final_m * 1000 || v.final_grasp_error_deg > tol.final_deg)
      v.failures.push_back("final grasp is off the goal grasp " + std::to_string(goal.grasp) +
                           " by " + fmt(v.final_grasp_error_mm) + " mm / " +
                           fmt(v.final_grasp_error_deg) + " deg (limit " + fmt(tol.final_m * 1000) +
                           " mm / " + fmt(tol.final_deg) + " deg)");
  }
  v.verified = v.failures.empty();
  return v;
}

}  // namespace nr
