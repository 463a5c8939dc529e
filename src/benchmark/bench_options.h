// Owns what regrasp-bench's flags become, as both regrasp-bench and the Python sweep read them:
// the machine a run is on, the handoff cases, the planner configurations, the levels of a noise
// sweep, and a folder of problem files for a task's benchmark.
#pragma once

#include <string>
#include <vector>

#include "planning/planner_config.h"
#include "tasks/task.h"

namespace nr {

// "host, CPU model, N threads"
std::string machineDescription();

// "1,2,3" -> {1, 2, 3}, each case at most once; InputError naming --handoffs otherwise.
std::vector<int> parseHandoffCases(const std::string& text);

// The planner configurations `config` names ("paper", "default", "both"), each with
// `planner_threads`.
std::vector<PlannerConfig> benchConfigs(const std::string& config, int planner_threads);

// "0,0.5,1,2,3": levels in mm, each finite, in [0, 12], increasing; InputError naming
// --noise-sweep otherwise.
std::vector<double> parseNoiseLevels(const std::string& text);

// The problem files in a folder (*.json, in name order), read and checked; InputError names
// the folder or the file. All must name the same scene and be `task`'s.
std::vector<Problem> loadProblemFolder(const std::string& dir, const Task& task);

}  // namespace nr
