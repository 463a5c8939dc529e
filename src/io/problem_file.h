// Owns the problem file (INTERFACES.md): reading and checking its syntax and types, the goal by
// its task's codec (io/goal_codec.h). Whether its states are reachable and collision-free is
// decided against a scene (world/problem_states.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/problem.h"
#include "io/goal_codec.h"

namespace nr {

// Throws InputError naming the file, the field and the reason. `grasp_count` bounds the grasp
// indices; `goals`: how each task's goal is read.
Problem loadProblem(const std::string& path, const GoalCodecs& goals, int grasp_count);
// The same checks on text already in memory; `path` names it in errors and anchors a relative
// scene path.
Problem parseProblem(const std::string& text, const std::string& path, const GoalCodecs& goals,
                     int grasp_count);

// The problem file's text (scene written as given).
std::string problemToJson(const Problem& p, const GoalCodecs& goals);
// Writes a problem file whole or not at all (scene written as given).
void saveProblem(const std::string& path, const Problem& p, const GoalCodecs& goals);

// A state as the problem file gives one ({"arm", "grasp", "needle" | "joints"}): the start's,
// and a regrasp goal's.
StateSpec readState(const JsonReader& r, const nlohmann::json& j, const std::string& path,
                    int grasp_count);
nlohmann::json stateJson(const StateSpec& s);

}  // namespace nr
