#include "tasks/tasks.h"

#include "core/input_error.h"
#include "tasks/regrasp/regrasp_task.h"
#include "tasks/stitch/stitch_task.h"
#include "tasks/suture/suture_task.h"

namespace nr {

const std::vector<const Task*>& allTasks() {
  static const std::vector<const Task*> tasks{&sutureTask(), &stitchTask(), &regraspTask()};
  return tasks;
}

const Task& taskNamed(const std::string& name, const std::string& file, const std::string& field) {
  std::string names;
  for (const Task* t : allTasks()) {
    if (name == t->name()) return *t;
    names += (names.empty() ? "" : ", ") + std::string(t->name());
  }
  throw InputError(file, field, "no task is named \"" + name + "\" (there are " + names + ")");
}

const Task& taskOf(const Problem& p) {
  if (!p.goal) throw InputError(p.file, "goal", "the problem has no goal");
  return taskNamed(p.goal->task(), p.file, "goal");
}

}  // namespace nr
