// Owns the planner's budgets in seconds as points in time: a deadline so many seconds from now,
// saturating instead of overflowing for any budget, and how much of a deadline is left.
#pragma once

#include <chrono>

namespace nr {

using SteadyTime = std::chrono::steady_clock::time_point;

inline SteadyTime deadlineIn(double seconds) {
  const auto now = std::chrono::steady_clock::now();
  const double room = std::chrono::duration<double>(SteadyTime::max() - now).count();
  if (!(seconds < room)) return SteadyTime::max();  // NaN too: never a deadline in the past
  return now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(seconds));
}

inline double secondsUntil(SteadyTime deadline) {
  return std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
}

}  // namespace nr
