// Owns regrasp-bench --noise-sweep: every level x run as grasp noise of x mm and 5x deg, closed
// loop and open loop, on the same problems with the same draws (each problem's own seed drives
// its noise), each level and mode one BenchRunner run; its table and its figure of success
// against the level.
#pragma once

#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "benchmark/bench_runner.h"

namespace nr {

// "0,0.5,1,2,3": levels in mm, each finite, in [0, 12], increasing; InputError naming
// --noise-sweep otherwise.
std::vector<double> parseNoiseLevels(const std::string& text);

// `s` with the sweep's noise: its observation noise, seed and everything else kept. `progress`
// counts every trial of every level and mode.
std::vector<NoiseSweepEntry> runNoiseSweep(const World& world, const BenchSettings& s,
                                           const std::vector<double>& levels,
                                           const std::atomic<bool>& stop,
                                           const ProgressFn& progress = {});

// level, mode, executed and verified per case, misses, replans, drops and the planning time
// replanning added per trial and per replan.
void printNoiseSweep(std::ostream& out, const std::vector<NoiseSweepEntry>& sweep);

// Executed and verified (%) against the level, one line per case and mode (closed loop solid,
// open loop dashed).
std::string noiseSweepSvg(const std::vector<NoiseSweepEntry>& sweep);

}  // namespace nr
