#include "simulation/grasp_errors.h"

namespace nr {

Pose GraspErrorModel::start(const Grasp& held) {
  const auto [slide, roll] = draws_.closure(closures_++, false);
  return offsetGrasp(held.needle_in_tip, slide, roll);
}

std::optional<Pose> GraspErrorModel::close(const Grasp& aimed, const Pose& needle_in_tip, bool last,
                                           bool in_tissue) {
  const int index = closures_++;
  const std::optional<Pose> caught = capturedGrasp(aimed, needle_in_tip);
  if (!caught) {
    ++misses_;
    return std::nullopt;
  }
  if (in_tissue) return needle_in_tip;
  const auto [slide, roll] = draws_.closure(index, last);
  return offsetGrasp(*caught, slide, roll);
}

}  // namespace nr
