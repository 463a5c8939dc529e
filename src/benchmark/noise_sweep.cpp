#include "benchmark/noise_sweep.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/input_error.h"

namespace nr {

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

std::vector<NoiseSweepEntry> runNoiseSweep(const World& world, const BenchSettings& s,
                                           const std::vector<double>& levels,
                                           const std::atomic<bool>& stop,
                                           const ProgressFn& progress) {
  std::vector<NoiseSweepEntry> out;
  const int runs = static_cast<int>(levels.size()) * 2;
  int done_before = 0, per_run = 0;
  for (double level : levels)
    for (bool closed : {true, false}) {
      if (stop) return out;
      BenchSettings at = s;
      at.noise.on = true;
      at.noise.grasp_mm = level;
      at.noise.grasp_deg = 5 * level;
      at.noise.perturbation_rad.reset();
      at.noise.closed_loop = closed;
      BenchRunner runner(world, at);
      const std::vector<TrialResult> results = runner.run(stop, [&](int done, int total) {
        per_run = total;
        if (progress) progress(done_before + done, total * runs);
      });
      done_before += per_run;
      if (stop) return out;
      out.push_back(NoiseSweepEntry{level, closed, summarize(results)});
    }
  return out;
}

void printNoiseSweep(std::ostream& out, const std::vector<NoiseSweepEntry>& sweep) {
  out << "grasp noise sweep (each level x: slide x mm, roll 5x deg; observation as set)\n";
  out << std::left << std::setw(10) << "level mm" << std::setw(8) << "mode";
  if (!sweep.empty())
    for (const CaseStats& c : sweep.front().stats)
      out << std::setw(13) << (std::to_string(c.handoffs) + " handoffs");
  out << std::right << std::setw(8) << "misses" << std::setw(9) << "replans" << std::setw(7)
      << "drops" << std::setw(15) << "replan s/trial" << std::setw(15) << "per replan s"
      << "\n";
  for (const NoiseSweepEntry& e : sweep) {
    std::ostringstream level;
    level << e.level;
    out << std::left << std::setw(10) << level.str() << std::setw(8)
        << (e.closed_loop ? "closed" : "open");
    int misses = 0, replans = 0, drops = 0, trials = 0;
    double replan_s = 0;
    for (const CaseStats& c : e.stats) {
      out << std::setw(13) << (std::to_string(c.executed_ok) + "/" + std::to_string(c.executed));
      misses += c.misses;
      replans += c.replans;
      drops += c.drops;
      replan_s += c.mean_replan_s * c.trials;
      trials += c.trials;
    }
    out << std::right << std::setw(8) << misses << std::setw(9) << replans << std::setw(7) << drops
        << std::fixed << std::setprecision(4) << std::setw(15)
        << (trials > 0 ? replan_s / trials : 0.0) << std::setw(15)
        << (replans > 0 ? replan_s / replans : 0.0) << "\n";
    out.unsetf(std::ios::fixed);
  }
}

std::string noiseSweepSvg(const std::vector<NoiseSweepEntry>& sweep) {
  const int left = 70, width = 560, top = 50, height = 320;
  double top_level = 0;
  for (const NoiseSweepEntry& e : sweep) top_level = std::max(top_level, e.level);
  if (top_level <= 0) top_level = 1;
  auto x = [&](double level) { return left + width * level / top_level; };
  auto y = [&](double share) { return top + height * (1 - share); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + width + 170 << "\" height=\""
    << top + height + 60 << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << left
    << "\" y=\"24\" font-size=\"15\">Executed and verified against grasp noise (x mm, 5x deg)"
    << "</text>\n";
  for (int p = 0; p <= 100; p += 20)
    o << "<line x1=\"" << left << "\" y1=\"" << y(p / 100.0) << "\" x2=\"" << left + width
      << "\" y2=\"" << y(p / 100.0) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\""
      << y(p / 100.0) + 4 << "\" text-anchor=\"end\">" << p << "%</text>\n";
  for (const NoiseSweepEntry& e : sweep)
    if (e.closed_loop)
      o << "<text x=\"" << x(e.level) << "\" y=\"" << top + height + 20
        << "\" text-anchor=\"middle\">" << e.level << "</text>\n";
  o << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 42
    << "\" text-anchor=\"middle\">grasp noise level (mm)</text>\n";
  const char* colours[] = {"#2471a3", "#c0392b", "#1e8449", "#7d3c98"};
  const size_t cases = sweep.empty() ? 0 : sweep.front().stats.size();
  for (size_t c = 0; c < cases; ++c)
    for (bool closed : {true, false}) {
      o << "<polyline fill=\"none\" stroke=\"" << colours[c % 4] << "\" stroke-width=\"2\""
        << (closed ? "" : " stroke-dasharray=\"6 4\"") << " points=\"";
      for (const NoiseSweepEntry& e : sweep) {
        if (e.closed_loop != closed || c >= e.stats.size()) continue;
        const CaseStats& s = e.stats[c];
        o << x(e.level) << "," << y(s.executed ? double(s.executed_ok) / s.executed : 0) << " ";
      }
      const int row = static_cast<int>(c * 2 + (closed ? 0 : 1));
      o << "\"/>\n<text x=\"" << left + width + 12 << "\" y=\"" << top + 14 + 20 * row
        << "\" fill=\"" << colours[c % 4] << "\">" << sweep.front().stats[c].handoffs
        << " handoffs, " << (closed ? "closed" : "open") << "</text>\n";
    }
  o << "</svg>\n";
  return o.str();
}

}  // namespace nr
