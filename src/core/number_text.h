// Owns how a number is written into a sentence for a user (a failure, a refusal): to a few
// significant digits, as a stream writes it ("0.123", "1.5e-05").
#pragma once

#include <sstream>
#include <string>

namespace nr {

inline std::string significant(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace nr
