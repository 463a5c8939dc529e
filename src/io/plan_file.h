// Owns plan.json (format "needle-regrasp-plan/1", INTERFACES.md): writing it whole, and reading
// it back with every field checked (InputError names the field: a type, a NaN, a grasp out of
// range, a joint past its limits, time going backwards).
#pragma once

#include <string>

#include "core/plan.h"

namespace nr {

inline constexpr const char* kPlanFormat = "needle-regrasp-plan/1";

std::string planToJson(const Plan& plan);
void savePlan(const std::string& path, const Plan& plan);
Plan loadPlan(const std::string& path, int grasp_count);
Plan parsePlan(const std::string& text, const std::string& path, int grasp_count);

}  // namespace nr
