// Owns writing records (core/record.h) as JSON: a record is an object, a list an array, a number
// that is not finite null (JSON has neither NaN nor infinities). Every results file and report
// section a field table makes is written here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/record.h"

namespace nr {

nlohmann::json toJson(const Value& v);
nlohmann::json toJson(const Record& r);
// A record as a file's text: indented by two, ending in a newline.
std::string recordText(const Record& r);

}  // namespace nr
