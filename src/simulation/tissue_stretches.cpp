#include "simulation/tissue_stretches.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "grasps/grasp_set.h"

namespace nr {

size_t TissueStretches::replanned(const Plan& rest, double t0) {
  while (!list_.empty() && list_.back().drive_to > t0) list_.pop_back();
  const size_t kept = list_.size();
  add(rest, t0);
  return kept;
}

void TissueStretches::add(const Plan& plan, double t0) {
  bool after_bad_drive = false;
  for (const Motion& m : plan.motions) {
    if (!m.inTissue() || m.trajectory.empty()) continue;
    const double from = t0 + m.trajectory.front().t, to = t0 + m.trajectory.back().t;
    if (m.type == Motion::Type::kDrive) {
      TissueStretch w;
      w.throw_number = m.throw_number;
      try {
        w.drive.emplace(trackOf(m));
      } catch (const std::invalid_argument&) {
        bad_drive_ = true;
        after_bad_drive = true;
        continue;
      }
      after_bad_drive = false;
      w.drive_from = from;
      w.drive_to = to;
      list_.push_back(std::move(w));
    } else if (!list_.empty() && !after_bad_drive) {  // the throw's tip handoff and pull
      TissueStretch& w = list_.back();
      if (w.pull_to < 0) w.pull_from = from;
      w.pull_to = to;
      w.pulled |= m.type == Motion::Type::kPull;
    }
  }
}

const TissueStretch* TissueStretches::at(double t) const {
  for (size_t i = 0; i < list_.size(); ++i) {
    const TissueStretch& w = list_[i];
    const double until =
        openEnded(i) ? std::numeric_limits<double>::infinity() : std::max(w.drive_to, w.pull_to);
    if (t >= w.drive_from && t <= until) return &w;
  }
  return nullptr;
}

}  // namespace nr
