// Owns the problem file (INTERFACES.md): reading and checking its syntax and types. Whether its
// states are reachable and collision-free is decided against a scene (world/problem_states.h).
#pragma once

#include <string>

#include "core/problem.h"

namespace nr {

// Throws InputError naming the file, the field and the reason. `grasp_count` bounds the grasp
// indices.
Problem loadProblem(const std::string& path, int grasp_count);
// The same checks on text already in memory; `path` names it in errors and anchors a relative
// scene path.
Problem parseProblem(const std::string& text, const std::string& path, int grasp_count);

// The problem file's text (scene written as given).
std::string problemToJson(const Problem& p);
// Writes a problem file whole or not at all (scene written as given).
void saveProblem(const std::string& path, const Problem& p);

}  // namespace nr
