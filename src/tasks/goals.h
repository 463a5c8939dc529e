// Owns every task's goal as problem files give them: the list of the tasks' goal codecs (one line
// per task, in goals.cpp), and problem files read and written with them and the paper's 148
// grasps. It stands on core and io alone (no MuJoCo), so that the file readers' fuzzers link it.
#pragma once

#include <string>

#include "core/problem.h"
#include "io/goal_codec.h"

namespace nr {

const GoalCodecs& goalCodecs();

// io/problem_file.h's reading and writing with every task's goal: InputError naming the file,
// the field and the reason.
Problem readProblem(const std::string& path);
Problem readProblemText(const std::string& text, const std::string& path);
std::string problemText(const Problem& p);
void writeProblem(const std::string& path, const Problem& p);

}  // namespace nr
