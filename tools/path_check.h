// Owns the one rule every path flag of the tools keeps: it names something. An empty value is
// refused as a parse error (exit 2), never taken as "not given".
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace nr {

inline CLI::Validator namesAPath() {
  return CLI::Validator(
      [](std::string& value) {
        return value.empty() ? std::string("must name a file or folder, not \"\"") : std::string();
      },
      "", "PATH");
}

}  // namespace nr
