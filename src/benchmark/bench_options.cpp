#include "benchmark/bench_options.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/input_error.h"
#include "tasks/goals.h"

namespace nr {

std::string machineDescription() {
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return std::string(host) + ", " + model + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " threads";
}

std::vector<int> parseHandoffCases(const std::string& text) {
  std::vector<int> cases;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item != "1" && item != "2" && item != "3")
      throw InputError("--handoffs", "", "each case must be 1, 2 or 3, got \"" + item + "\"");
    if (std::find(cases.begin(), cases.end(), std::stoi(item)) != cases.end())
      throw InputError("--handoffs", "", "case " + item + " is given twice");
    cases.push_back(std::stoi(item));
  }
  if (cases.empty()) throw InputError("--handoffs", "", "no cases given");
  return cases;
}

std::vector<PlannerConfig> benchConfigs(const std::string& config, int planner_threads) {
  std::vector<PlannerConfig> configs;
  if (config == "paper" || config == "both") configs.push_back(PlannerConfig::paper());
  if (config == "default" || config == "both") configs.push_back(PlannerConfig::defaults());
  if (configs.empty())
    throw InputError("--config", "", "must be paper, default or both, not \"" + config + "\"");
  for (PlannerConfig& c : configs) c.planner_threads = planner_threads;
  return configs;
}

std::vector<double> parseNoiseLevels(const std::string& text) {
  std::vector<double> levels;
  std::istringstream in(text + ",");  // so that a trailing comma leaves an empty last level
  std::string item;
  while (std::getline(in, item, ',')) {
    // Plain decimals only ("0.5", "3"): no sign, exponent, hex, inf or nan.
    const bool decimal = !item.empty() &&
                         item.find_first_not_of("0123456789.") == std::string::npos &&
                         item.find_first_of("0123456789") != std::string::npos &&
                         item.find('.') == item.rfind('.') && item.size() <= 12;
    const double x = decimal ? std::stod(item) : std::nan("");
    if (!decimal || !std::isfinite(x) || x < 0 || x > 12)
      throw InputError("--noise-sweep", "",
                       "'" + item + "' is not a level in [0, 12] mm (levels like 0,0.5,1,2,3)");
    if (!levels.empty() && x <= levels.back())
      throw InputError("--noise-sweep", "", "the levels must increase, not '" + text + "'");
    levels.push_back(x);
  }
  if (levels.empty()) throw InputError("--noise-sweep", "", "needs at least one level");
  return levels;
}

std::vector<Problem> loadProblemFolder(const std::string& dir, const Task& task) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir, "--problems", "is not a folder");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  if (ec) throw InputError(dir, "--problems", "cannot be read: " + ec.message());
  if (files.empty()) throw InputError(dir, "--problems", "holds no .json problem files");
  std::sort(files.begin(), files.end());
  std::vector<Problem> problems;
  for (const std::string& f : files) {
    problems.push_back(readProblem(f));
    const Problem& p = problems.back();
    const std::string kind = p.goal->task();
    if (kind != task.name())
      throw InputError(f, "goal",
                       "is not a " + std::string(task.name()) + " goal (it is a " + kind +
                           " problem); this benchmark runs " + task.name() + " problems");
    if (p.scene != problems.front().scene)
      throw InputError(f, "scene",
                       "differs from the first problem's (" + problems.front().scene +
                           "): one benchmark runs in one scene");
  }
  return problems;
}

}  // namespace nr
