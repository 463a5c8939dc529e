// Owns what a run reports, as plain data: the planning numbers, the verdict of the executed
// simulation (measured errors and every failed check in words), the frames written. The tools
// fill it; io writes it as report.json.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace nr {

// The judgement of one executed plan. Numbers are measured in the simulation; NaN where a
// quantity could not be measured (written as null).
struct Verdict {
  bool verified = false;
  bool needle_dropped = false;
  double max_tracking_error_mm = 0, max_needle_error_mm = 0, max_needle_error_deg = 0;
  double final_grasp_error_mm = 0, final_grasp_error_deg = 0;
  // The executed needle's pose at the end against the goal's (NaN when the goal gave none).
  double final_needle_error_mm = std::numeric_limits<double>::quiet_NaN();
  double final_needle_error_deg = std::numeric_limits<double>::quiet_NaN();
  int unexpected_contacts = 0;
  double sim_time_s = 0;
  // A plan that drives a stitch: the executed tip's closest approach to the entry and the exit,
  // and the furthest any needle point below the surface strays from the drive circle.
  double entry_error_mm = std::numeric_limits<double>::quiet_NaN();
  double exit_error_mm = std::numeric_limits<double>::quiet_NaN();
  double max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  // Per throw of a running suture (its number from 1), measured likewise; and the pull's: how
  // far any needle point below the surface strays from the circle while the other arm takes
  // the tip and pulls, and how high the needle's lowest point is when the pull has ended.
  struct Throw {
    int number = 0;
    double entry_error_mm = std::numeric_limits<double>::quiet_NaN();
    double exit_error_mm = std::numeric_limits<double>::quiet_NaN();
    double max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
    double pull_max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
    double pulled_height_mm = std::numeric_limits<double>::quiet_NaN();
    bool pulled_out = false;
    bool verified = false;
  };
  std::vector<Throw> throws;
  std::vector<std::string> failures;  // one sentence per failed check
};

// What a run under a grasp-error model met and did (docs/INTERFACES.md, "Uncertainty"): the
// noise, closures and misses, replans and corrective cycles and what they cost, how far the
// belief was from the truth, and the final grasp's error along the wire and in roll.
struct UncertaintyReport {
  double grasp_noise[2] = {0, 0}, observe_noise[2] = {0, 0};  // mm, deg
  std::optional<double> perturbation_rad;
  bool closed_loop = true;
  int closures = 0, misses = 0, replans = 0, corrections = 0;
  int replans_failed = 0;  // no rest could be made (the plan in force went on, or the loop gave up)
  double replan_time_s = 0;
  double max_belief_error_mm = 0, max_belief_error_deg = 0;
  double final_grasp_error_mm = std::numeric_limits<double>::quiet_NaN();
  double final_grasp_error_deg = std::numeric_limits<double>::quiet_NaN();
  bool dropped = false;
  std::string gave_up;  // why the loop stopped short ("" when it did not)
};

// The stitch of a run with a stitch goal: the holder chosen and why (the executed drive's
// errors are the verdict's). A holder's margin is the least normalised joint-limit margin over
// its motion (the drive; a puller's, the pull).
struct HolderRank {
  int arm = 0, grasp = -1;
  double margin = 0, manipulability = 0;
};
struct StitchReport {
  HolderRank chosen;
  int candidates_feasible = 0;
  std::vector<HolderRank> ranking;             // the best five feasible holders, best first
  double choice_time_s = 0, drive_time_s = 0;  // choosing the holder; making the drive
};

// A running suture's throws as planned: who drives and who pulls each, how far the tip comes
// out, how many regrasp handoffs came before, the best pairs and what each part cost (the
// executed errors are the verdict's throws).
struct ThrowReport {
  int number = 0;  // from 1
  Eigen::Vector3d entry = Eigen::Vector3d::Zero(), exit = Eigen::Vector3d::Zero();
  HolderRank driver, puller;
  double psi_out = 0;
  int handoffs_before = 0;
  bool planned = false;  // its regrasp was found and its motions made
  struct Pair {
    HolderRank driver, puller;
    double score = 0;  // min(drive margin, pull margin)
  };
  std::vector<Pair> ranking;  // the best five feasible pairs, best first
  double choice_time_s = 0, regrasp_time_s = 0, drive_time_s = 0, pull_time_s = 0;
};

struct Report {
  bool solved = false;
  double planning_time_s = 0;
  int handoffs = 0, motions = 0, tree_nodes = 0;
  int handoffs_needed = 0;  // Table I's count between the start and goal holders
  long state_checks = 0, motion_checks = 0;
  std::optional<Verdict> execution;              // absent when nothing was executed
  std::optional<UncertaintyReport> uncertainty;  // a run under a grasp-error model
  std::optional<StitchReport> stitch;            // a stitch goal's
  std::vector<ThrowReport> suture;               // a suture goal's throws
  long plan_samples_checked = 0;
  std::vector<std::string> frames;
  // Every file of the run's output folder, relative to it (report.json among them).
  std::vector<std::string> files;
  std::vector<std::string> failures;
};

}  // namespace nr
