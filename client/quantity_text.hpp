// Numbers as a person types them on the command line: lengths with units (3cm, 30mm, 0.03,
// 0.03m), frequencies (1.2, 1.2Hz), frequency ranges (1.0:3.0:15 = 15 values from 1 to 3 Hz)
// and lists (1,1.5,2), fractions (2%, 0.02). Bad text throws InvalidInput naming the option.
#pragma once

#include <string>
#include <vector>

namespace granlab::client {

double parse_length(const std::string& text, const std::string& option);     // m
double parse_frequency(const std::string& text, const std::string& option);  // Hz
std::vector<double> parse_frequencies(const std::string& text, const std::string& option);
std::vector<double> parse_lengths(const std::string& text, const std::string& option);
double parse_fraction(const std::string& text, const std::string& option);
// Seconds from 90, 90s, 30m, 2h.
double parse_duration(const std::string& text, const std::string& option);

}  // namespace granlab::client
