// Owns the one error type for bad input (files, fields, flags): tools turn it into exit status 2
// with its message, which names the file, the field and the reason.
#pragma once

#include <stdexcept>
#include <string>

namespace nr {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& reason)
      : std::runtime_error(file + (field.empty() ? "" : ": " + field) + ": " + reason) {}
};

}  // namespace nr
