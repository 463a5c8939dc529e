#include "io/record_json.h"

#include "io/json_fields.h"

namespace nr {

using nlohmann::json;

json toJson(const Value& v) {
  if (const bool* b = v.as<bool>()) return *b;
  if (const long long* i = v.as<long long>()) return *i;
  if (const double* d = v.as<double>()) return finiteOrNull(*d);
  if (const std::string* s = v.as<std::string>()) return *s;
  if (const ValueList* l = v.as<ValueList>()) {
    json out = json::array();
    for (const Value& e : *l) out.push_back(toJson(e));
    return out;
  }
  if (const Record* r = v.as<Record>()) return toJson(*r);
  return nullptr;
}

json toJson(const Record& r) {
  json out = json::object();
  for (const auto& [name, value] : r) out[name] = toJson(value);
  return out;
}

std::string recordText(const Record& r) { return toJson(r).dump(2) + "\n"; }

}  // namespace nr
