// Owns the one error type for bad input (files, fields, flags): tools turn it into exit status 2
// with its message, which names the file, the field and the reason.
#pragma once

#include <stdexcept>
#include <string>

namespace nr {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& reason)
      : std::runtime_error(visible(file + (field.empty() ? "" : ": " + field) + ": " + reason)) {}

 private:
  // A NUL in a name the user gave would end the message where it stands (what() is a C
  // string): it is shown as \0.
  static std::string visible(std::string text) {
    for (size_t at = text.find('\0'); at != std::string::npos; at = text.find('\0', at + 2))
      text.replace(at, 1, "\\0");
    return text;
  }
};

}  // namespace nr
