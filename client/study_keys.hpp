// The study's amplitudes and the keys of its items, defined once: the plan writes them; the
// driver, the results, the cost, the figures and the report read them.
#pragma once

#include <string>
#include <vector>

namespace granlab::client {

// The paper's 13 amplitudes (m), 0.5 to 9 cm.
inline const std::vector<double>& paper_amplitudes() {
  static const std::vector<double> a = {0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.03,
                                        0.04,  0.045,  0.05, 0.06,   0.07,  0.09};
  return a;
}
// 3 cm: where the paper states its sensitivities, and where the study's sweeps and chains run.
inline constexpr double kBaseAmplitude = 0.03;
// The two amplitudes whose f_c the paper's text gives (3 and 7 cm, its fig. 4).
inline const std::vector<double>& text_amplitudes() {
  static const std::vector<double> a = {kBaseAmplitude, 0.07};
  return a;
}
// The amplitudes of its fig. 6 (the collapse): 1, 3 and 7 cm.
inline const std::vector<double>& collapse_amplitudes() {
  static const std::vector<double> a = {0.01, kBaseAmplitude, 0.07};
  return a;
}

// "A0=3cm" for 0.03: an amplitude as the results name it.
std::string amplitude_name(double a0);
// Item keys. "fc/A0=3cm": the f_c search at A0.
inline const std::string kFcSearchPrefix = "fc/";
std::string amplitude_key(double a0);
inline const std::string kSensitivityPrefix = "sensitivity/";  // + "mu=0", "L=7.56cm", ...
// The sensitivity searches' names after the prefix: the paper's claims at 3 cm.
inline const std::string kMuZeroName = "mu=0";
inline const std::string kMuOneName = "mu=1";
inline const std::string kRestitutionName = "e_n=0.9";
// The paper's system-size check: channels of 7.56 and 15.12 cm beside its 10.08 cm (m).
inline const std::vector<double>& size_check_lengths() {
  static const std::vector<double> l = {0.0756, 0.1512};
  return l;
}
// "L=7.56cm": the name of one of them.
std::string channel_length_name(double length_m);
inline const std::string kCausePrefix = "cause/";            // + "gear5", "seed=2", ...
inline const std::string kSeedCausePrefix = "seed=";         // the packing causes' names
inline const std::string kHighEpsKey = "high_eps/A0=3cm";    // the sweep at ε = 3 to 10
inline const std::string kHysteresisPrefix = "hysteresis/";  // the chains, fast and slow
inline const std::string kSlowHysteresisPrefix = "hysteresis/slow/";
// "hysteresis/up", "hysteresis/down": the fast chains through f_c at 3 cm.
inline std::string hysteresis_key(bool up) {
  return kHysteresisPrefix + (up ? "up" : "down");
}
// "hysteresis/slow/up/seed=1": the slow chain of one direction and packing.
inline std::string slow_hysteresis_key(bool up, int seed) {
  return kSlowHysteresisPrefix + (up ? "up" : "down") + "/" + kSeedCausePrefix +
         std::to_string(seed);
}
inline bool has_prefix(const std::string& key, const std::string& prefix) {
  return key.rfind(prefix, 0) == 0;
}

}  // namespace granlab::client
