// Owns the problem file (INTERFACES.md): reading and checking its syntax and types. Whether its
// states are reachable and collision-free is decided against a scene (planning/problem_states.h).
#pragma once

#include <optional>
#include <string>

#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

struct StateSpec {
  int arm = 1;
  int grasp = 0;
  std::optional<PoseData> needle;  // exactly one of needle / joints
  std::optional<Joints> joints;
};

struct Problem {
  std::string file;   // where it was read from ("" when made in memory)
  std::string scene;  // resolved path
  StateSpec start, goal;
  double time_limit_s = 60;
  unsigned seed = 1;
};

// Throws InputError naming the file, the field and the reason. `grasp_count` bounds the grasp
// indices.
Problem loadProblem(const std::string& path, int grasp_count);
// The same checks on text already in memory; `path` names it in errors and anchors a relative
// scene path.
Problem parseProblem(const std::string& text, const std::string& path, int grasp_count);

// Writes a problem file whole or not at all (scene written as given).
void saveProblem(const std::string& path, const Problem& p);

}  // namespace nr
