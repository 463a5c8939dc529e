#include "io/report_file.h"

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/record_json.h"

namespace nr {

using nlohmann::json;

std::string reportToJson(const Report& r) {
  json j{{"format", "needle-regrasp-report/1"},
         {"planning", toJson(Report::planningFields().write(r))},
         {"frames", r.frames},
         {"files", r.files},
         {"failures", r.failures}};
  j["execution"] = r.execution ? toJson(verdictFields().write(*r.execution)) : json(nullptr);
  for (const auto& [name, section] : r.sections) j[name] = toJson(section);
  return j.dump(2) + "\n";
}

void saveReport(const std::string& path, const Report& r) {
  writeFileAtomically(path, reportToJson(r));
}

}  // namespace nr
