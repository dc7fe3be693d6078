#include "plot_run.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <vector>

#include "external_tool.hpp"

namespace granlab::client {

namespace fs = std::filesystem;

std::string run_plot_script(const nlohmann::json& run, const nlohmann::json& series,
                            const fs::path& dir, const std::string& out) {
  const bool svg = out.size() > 4 && out.substr(out.size() - 4) == ".svg";
  const double f = run.at("frequency");
  const auto& c = series.at("columns");
  const auto& time = c.at("time");
  const auto& cycle = c.at("cycle");
  const auto& e_kin = c.at("e_kin");
  // The measured cycles only: the transient ones are not part of the run's E_kin.
  const auto& spec = run.at("scene").at("run");
  const int first = spec.value("transient_cycles", 0);
  const int end = first + spec.value("measured_cycles", 1);
  // Bins as fine as the sampling: as many as the most samples any one cycle has.
  std::map<int, int> per_cycle;
  for (const auto& k : cycle)
    if (k.get<int>() >= first && k.get<int>() < end) per_cycle[k.get<int>()]++;
  int bins = 1;
  for (const auto& [k, n] : per_cycle) bins = std::max(bins, n);
  std::vector<double> sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  std::ofstream all(dir / "series.dat"), cycles(dir / "cycles.dat");
  all.precision(17);
  cycles.precision(17);
  int last = first;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double t = time[i], e = e_kin[i];
    const int k = cycle[i];
    all << t << " " << e << "\n";
    if (k < first || k >= end) continue;
    const double tau = t * f - k;
    if (k != last) cycles << "\n\n";  // a new gnuplot data block per cycle
    last = k;
    cycles << tau << " " << e << "\n";
    const int b = std::min(bins - 1, std::max(0, int(std::floor(tau * bins + 0.5)) % bins));
    sum[b] += e;
    count[b]++;
  }
  std::ofstream mean(dir / "mean.dat");
  mean.precision(17);
  for (int b = 0; b < bins; ++b)
    if (count[b] > 0) mean << double(b) / bins << " " << sum[b] / count[b] << "\n";
  char title[160];
  std::snprintf(title, sizeof title, "run %lld: A0 = %.3g cm, f = %.4g Hz",
                run.at("id").get<long long>(), run.at("amplitude").get<double>() * 100, f);
  std::string s = svg ? "set terminal svg size 1200,450 dynamic font 'sans,11'\n"
                      : "set terminal pngcairo size 1200,450 font 'sans,10'\n";
  s += "set output " + gnuplot_quoted(out) + "\nset termoption noenhanced\nset grid\n";
  s += "set multiplot layout 1,2 title " + gnuplot_quoted(title) + "\n";
  s += "set xlabel 't (s)'\nset ylabel 'E_kin (J)'\n";
  s += "plot " + gnuplot_quoted((dir / "series.dat").string()) +
       " using 1:2 with lines lw 1.5 title 'E_kin'\n";
  s += "set xlabel 'phase tau = t f - cycle (periods)'\nset xrange [0:1]\n";
  s += "plot " + gnuplot_quoted((dir / "cycles.dat").string()) +
       " using 1:2 with lines lc rgb '#b7c9dd' title 'each measured cycle', " +
       gnuplot_quoted((dir / "mean.dat").string()) +
       " using 1:2 with lines lw 3 lc rgb '#1f3f6f' title 'mean of " +
       std::to_string(per_cycle.size()) + " measured cycles'\n";
  s += "unset multiplot\n";
  return s;
}

}  // namespace granlab::client
