// Owns the list of every task the project has (one line per task, in tasks.cpp): the tasks by
// name (a problem's goal names its task; regrasp-bench and Python name a benchmark's), and the
// task of a plan given alone, the first in the list that takes it as its own (the most specific
// first: a suture's plan has throws, a stitch's ends with its drive, any plan is a regrasp).
#pragma once

#include <string>
#include <vector>

#include "tasks/task.h"

namespace nr {

const std::vector<const Task*>& allTasks();
// InputError naming `field` of `file` when no task has the name.
const Task& taskNamed(const std::string& name, const std::string& file = "task",
                      const std::string& field = "");
const Task& taskOf(const Problem& p);

}  // namespace nr
