// Owns reading a whole file into a string for the tests (what a tool wrote, a fixture); an
// empty string when it cannot be opened, so that a missing file fails the assertion on it.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace nr::test {

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace nr::test
