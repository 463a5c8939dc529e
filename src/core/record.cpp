#include "core/record.h"

#include <limits>

namespace nr {

namespace {

const Value kNull;

}  // namespace

double Value::number() const {
  if (const double* d = as<double>()) return *d;
  if (const long long* i = as<long long>()) return static_cast<double>(*i);
  if (const bool* b = as<bool>()) return *b ? 1.0 : 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}

long long Value::whole() const {
  if (const long long* i = as<long long>()) return *i;
  if (const double* d = as<double>()) return static_cast<long long>(*d);
  if (const bool* b = as<bool>()) return *b ? 1 : 0;
  return 0;
}

bool Value::flag() const {
  if (const bool* b = as<bool>()) return *b;
  return whole() != 0;
}

const Value& fieldOf(const Record& r, const std::string& name) {
  for (const auto& [key, value] : r)
    if (key == name) return value;
  return kNull;
}

}  // namespace nr
