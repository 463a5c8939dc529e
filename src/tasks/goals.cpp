#include "tasks/goals.h"

#include "grasps/grasp_set.h"
#include "io/problem_file.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "tasks/stitch/stitch_goal.h"
#include "tasks/suture/suture_goal.h"

namespace nr {

const GoalCodecs& goalCodecs() {
  static const GoalCodecs codecs{regraspGoalCodec(), stitchGoalCodec(), sutureGoalCodec()};
  return codecs;
}

Problem readProblem(const std::string& path) {
  return loadProblem(path, goalCodecs(), GraspSet::paper().size());
}

Problem readProblemText(const std::string& text, const std::string& path) {
  return parseProblem(text, path, goalCodecs(), GraspSet::paper().size());
}

std::string problemText(const Problem& p) { return problemToJson(p, goalCodecs()); }

void writeProblem(const std::string& path, const Problem& p) { saveProblem(path, p, goalCodecs()); }

}  // namespace nr
