// The paper's fig. 4b as digitized points (T_gran against f at A0 = 3 and 7 cm, the units of
// its axis), so its f_c can be read by the same estimator and over the same window as ours:
// the text's "1.4 Hz" and "0.91 Hz" carry no error, the figure's points do (their scatter).
// Source: the lab's digitization of Ristow (1997), fig. 4b, the same points as
// tests/data/ristow1997/fig4b_Tgran_vs_f_A0_*.csv (tests/cli/reproduce_cli_test.py checks that
// both give the same f_c).
#pragma once

#include <span>

namespace granlab::client {

struct DigitizedPoint {
  double f_hz, value;  // value in the units of the figure's axis
};

inline constexpr DigitizedPoint kPaperFig4bTgran3cm[] = {
    {1.0015, 6.5312e-05}, {1.2518, 0.00013062}, {1.377, 0.00017417}, {1.5022, 0.00043541},
    {1.6274, 0.00082729}, {1.7526, 0.0012192},  {1.8778, 0.001611},  {2.0029, 0.00209},
    {2.1281, 0.0025472},  {2.2533, 0.0029826},  {2.3785, 0.0033527}, {2.5037, 0.0038099},
    {2.7467, 0.004746},   {2.9971, 0.0057475},  {3.2474, 0.0064224}, {3.4978, 0.0073367},
    {3.7482, 0.0083817},  {3.9985, 0.0090784},  {4.2489, 0.010015},  {4.4993, 0.011103},
    {4.7496, 0.012104},
};
inline constexpr DigitizedPoint kPaperFig4bTgran7cm[] = {
    {0.69956, 6.5312e-05}, {0.80265, 0.00010885}, {0.89838, 0.00021771}, {1.0015, 0.00078374},
    {1.0972, 0.00209},     {1.2003, 0.0031132},   {1.3034, 0.0040929},   {1.3991, 0.0052903},
    {1.5022, 0.0063135},   {1.5979, 0.0073149},   {1.701, 0.0084253},    {1.7968, 0.0096226},
    {1.8999, 0.010602},    {2.0029, 0.011364},    {2.0987, 0.012431},    {2.2018, 0.013694},
};

// The digitized fig. 4b at amplitude_m (0.03 or 0.07), or empty.
inline std::span<const DigitizedPoint> paper_fig4b_tgran(double amplitude_m) {
  if (amplitude_m == 0.03) return kPaperFig4bTgran3cm;
  if (amplitude_m == 0.07) return kPaperFig4bTgran7cm;
  return {};
}

}  // namespace granlab::client
