// Owns report.json (format "needle-regrasp-report/1", INTERFACES.md), written whole or not at all.
#pragma once

#include <string>

#include "core/report.h"

namespace nr {

std::string reportToJson(const Report& r);
void saveReport(const std::string& path, const Report& r);

}  // namespace nr
