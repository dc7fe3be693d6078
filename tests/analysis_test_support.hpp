// Data for the analysis tests: the paper's digitized figures and synthetic series with a
// known truth (f_c, exponent) and known noise.
#pragma once

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "analysis/csv_table.hpp"
#include "analysis/frequency_series.hpp"

#ifndef GRANLAB_TEST_DATA
#error "GRANLAB_TEST_DATA must name tests/data"
#endif

namespace granlab::test {

inline CsvTable reference_table(const std::string& file) {
  const std::string path = std::string(GRANLAB_TEST_DATA) + "/ristow1997/" + file;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return CsvTable::parse(text.str(), path);
}

inline FrequencySeries reference_series(const std::string& file, const std::string& column) {
  const CsvTable t = reference_table(file);
  FrequencySeries s{column, {}};
  for (size_t i = 0; i < t.rows(); ++i)
    s.points.push_back({t.column("f_Hz")[i], t.column(column)[i], 0});
  return s;
}

// T_gran = slope (f − f_c) above f_c, a small creeping level below; E_kin = A ε^λ above f_c.
struct Truth {
  double fc = 1.4, slope = 3.6e-3, tail = 5e-5;
  double lambda = 1.25, amplitude = 0.05;
  double noise_t = 1e-4;  // absolute, on T_gran
  double noise_e = 0.03;  // relative, on E_kin
};

// Frequencies: a few below f_c and ε log-spaced from 0.03 to 2.5 above.
inline std::vector<double> sweep(const Truth& t, int below = 4, int above = 14) {
  std::vector<double> f;
  for (int i = 0; i < below; ++i) f.push_back(t.fc * (0.6 + 0.3 * i / std::max(1, below - 1)));
  for (int i = 0; i < above; ++i)
    f.push_back(t.fc * (1.0 + 0.03 * std::pow(2.5 / 0.03, double(i) / (above - 1))));
  return f;
}

inline FrequencySeries synthetic_t_gran(const Truth& t, const std::vector<double>& f,
                                        std::mt19937_64& rng, bool with_sigma) {
  std::normal_distribution<double> noise(0.0, t.noise_t);
  FrequencySeries s{"T_gran", {}};
  for (double x : f) {
    const double truth = x > t.fc ? t.slope * (x - t.fc) : t.tail;
    s.points.push_back({x, truth + noise(rng), with_sigma ? t.noise_t : 0.0});
  }
  return s;
}

inline FrequencySeries synthetic_e_kin(const Truth& t, const std::vector<double>& f,
                                       std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, t.noise_e);
  FrequencySeries s{"E_kin", {}};
  for (double x : f) {
    const double eps = (x - t.fc) / t.fc;
    const double truth = eps > 0 ? t.amplitude * std::pow(eps, t.lambda) : 1e-6;
    s.points.push_back({x, truth * (1.0 + noise(rng)), truth * t.noise_e});
  }
  return s;
}

}  // namespace granlab::test
