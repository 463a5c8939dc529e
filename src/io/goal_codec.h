// Owns how a problem file's goal is read and written without io knowing any task: each task
// gives the codec of its goal (tasks/*/*_goal.h), keyed by the member of "goal" that marks it
// ("stitch", "suture"); the codec with no key reads every goal no key marks (a state: a
// regrasp's). The problem file dispatches on the key, so a new task's goal changes nothing here.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/problem.h"
#include "io/json_fields.h"

namespace nr {

struct GoalCodec {
  std::string task;  // its task's name
  std::string key;   // the member of "goal" that marks it; "" for every goal no key marks
  // Reads the "goal" object (InputError naming the file and the field).
  std::function<std::shared_ptr<const TaskGoal>(const JsonReader& r, const nlohmann::json& goal,
                                                int grasp_count)>
      read;
  std::function<nlohmann::json(const TaskGoal& goal)> write;
};
using GoalCodecs = std::vector<GoalCodec>;

}  // namespace nr
