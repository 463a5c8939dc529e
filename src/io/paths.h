// Owns where the shipped scenes, models and problem files are, so that the tools and the Python
// module work from any working folder and from an installed prefix: first
// <prefix>/share/needle-regrasp, found from the binary's own path (a tool in <prefix>/bin, the
// module in <prefix>/lib/python3/dist-packages/needle_regrasp); then the folder NR_DATA_DIR
// names; then the source tree this build came from (NR_SOURCE_DIR). A folder counts when it
// holds scenes/dual_psm_needle.xml.
#pragma once

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace nr {

// The source tree this build came from (the tests' fixtures live there).
inline std::string sourceDir() { return NR_SOURCE_DIR; }

namespace paths_detail {
inline bool holdsData(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "scenes" / "dual_psm_needle.xml", ec);
}
// The file of the binary this code is linked into: the Python module's shared object as dladdr
// names it, else the executable (dladdr names a program only by its argv[0], which a tool run
// from PATH gives without a folder).
inline std::filesystem::path thisBinary() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&thisBinary), &info) != 0 && info.dli_fname &&
      std::string(info.dli_fname).find('/') != std::string::npos) {
    const fs::path named = fs::weakly_canonical(fs::absolute(info.dli_fname), ec);
    if (!ec && named != exe) return named;
  }
  return exe;
}
inline std::string findDataDir() {
  namespace fs = std::filesystem;
  const fs::path here = thisBinary().parent_path();
  for (const char* up : {"..", "../../../.."}) {
    const fs::path dir = (here / up / "share" / "needle-regrasp").lexically_normal();
    if (!here.empty() && holdsData(dir)) return dir.string();
  }
  if (const char* env = std::getenv("NR_DATA_DIR"); env && *env && holdsData(env)) return env;
  return sourceDir();
}
}  // namespace paths_detail

// Where the shipped data are (found once, as above).
inline const std::string& dataDir() {
  static const std::string dir = paths_detail::findDataDir();
  return dir;
}
inline std::string defaultScenePath() { return dataDir() + "/scenes/dual_psm_needle.xml"; }
inline std::string sutureScenePath() { return dataDir() + "/scenes/suture_pad.xml"; }
inline std::string defaultProblemPath() {
  return dataDir() + "/scenes/problems/paper_example.json";
}

}  // namespace nr
