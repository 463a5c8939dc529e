// Owns what the tests call a run's leftovers: what a run may leave behind only while it runs
// (staged folders, temporary files, locks, writability probes), found anywhere under a folder.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace nr::test {

inline std::vector<std::string> leftovers(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    for (const char* mark : {".new.", ".tmp.", ".partial", ".lock", ".probe."})
      if (n.find(mark) != std::string::npos) out.push_back(e.path().string());
  }
  return out;
}

}  // namespace nr::test
