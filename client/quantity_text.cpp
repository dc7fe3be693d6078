#include "quantity_text.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "scene/field_error.hpp"

namespace granlab::client {

namespace {

// The number at the start of `text` and the unit after it (spaces allowed between).
bool split_number(const std::string& text, double& value, std::string& unit) {
  const char* s = text.c_str();
  char* end = nullptr;
  value = std::strtod(s, &end);
  if (end == s || !std::isfinite(value)) return false;
  unit = std::string(end);
  const auto first = unit.find_first_not_of(' ');
  unit = first == std::string::npos ? "" : unit.substr(first);
  return true;
}

double with_unit(const std::string& text, const std::string& option,
                 const std::vector<std::pair<std::string, double>>& units,
                 const std::string& allowed) {
  double v = 0;
  std::string unit;
  if (split_number(text, v, unit))
    for (const auto& [name, factor] : units)
      if (unit == name) {
        if (v > 0) return v * factor;
        break;
      }
  throw InvalidInput({{option, "\"" + text + "\"", allowed}});
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

double parse_length(const std::string& text, const std::string& option) {
  return with_unit(text, option, {{"", 1.0}, {"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}},
                   "a length > 0: a number with m, cm or mm (3cm, 30mm, 0.03 = metres)");
}

double parse_frequency(const std::string& text, const std::string& option) {
  return with_unit(text, option, {{"", 1.0}, {"Hz", 1.0}, {"hz", 1.0}},
                   "a frequency > 0 in Hz (1.4, 1.4Hz)");
}

std::vector<double> parse_frequencies(const std::string& text, const std::string& option) {
  const auto parts = split(text, ':');
  if (parts.size() == 3) {
    const double lo = parse_frequency(parts[0], option), hi = parse_frequency(parts[1], option);
    char* end = nullptr;
    const long n = std::strtol(parts[2].c_str(), &end, 10);
    if (*end != '\0' || n < 2 || n > 1000 || !(hi > lo))
      throw InvalidInput({{option, "\"" + text + "\"",
                           "FROM:TO:COUNT with FROM < TO and COUNT from 2 to 1000 (1.0:3.0:15), "
                           "or a list (1,1.5,2)"}});
    std::vector<double> f;
    for (long i = 0; i < n; ++i) f.push_back(lo + (hi - lo) * double(i) / double(n - 1));
    return f;
  }
  if (parts.size() != 1)
    throw InvalidInput(
        {{option, "\"" + text + "\"", "FROM:TO:COUNT (1.0:3.0:15) or a list (1,1.5,2)"}});
  std::vector<double> f;
  for (const auto& p : split(text, ',')) f.push_back(parse_frequency(p, option));
  return f;
}

std::vector<double> parse_lengths(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const auto& p : split(text, ',')) out.push_back(parse_length(p, option));
  return out;
}

double parse_fraction(const std::string& text, const std::string& option) {
  const double v = with_unit(text, option, {{"", 1.0}, {"%", 0.01}}, "a fraction > 0: 2% or 0.02");
  if (v >= 1) throw InvalidInput({{option, "\"" + text + "\"", "a fraction below 1: 2% or 0.02"}});
  return v;
}

double parse_duration(const std::string& text, const std::string& option) {
  return with_unit(text, option, {{"", 1.0}, {"s", 1.0}, {"m", 60.0}, {"min", 60.0}, {"h", 3600.0}},
                   "a duration > 0: 90, 90s, 30m, 2h");
}

}  // namespace granlab::client
