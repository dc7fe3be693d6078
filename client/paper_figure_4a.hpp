// The paper's fig. 4a as digitized points (E_kin against f at A0 = 3 and 7 cm, in the units of
// its axis, which the paper does not name), for the figures that put the paper beside us: fig. 4a
// itself, and fig. 6, where E_kin/A0 against Γ' = A0 ω²/(g tan Θ) is the same data rescaled.
// Source: the lab's digitization of Ristow (1997), the same points as
// tests/data/ristow1997/fig4a_Ekin_vs_f_A0_*.csv (tests/paper_figures_test.cpp checks both agree).
#pragma once

#include "paper_figure_4b.hpp"

namespace granlab::client {

inline constexpr DigitizedPoint kPaperFig4aEkin3cm[] = {
    {1.0015, 0},        {1.2518, 0.00072569}, {1.377, 0.0021771}, {1.5022, 0.0072569},
    {1.6274, 0.013788}, {1.7526, 0.025399},   {1.8778, 0.034833}, {2.0029, 0.04717},
    {2.1281, 0.060232}, {2.2533, 0.071843},   {2.3785, 0.085631}, {2.5037, 0.097242},
    {2.7467, 0.127},    {2.9971, 0.15747},    {3.2474, 0.18868},  {3.4978, 0.22569},
    {3.7482, 0.26488},  {3.9985, 0.30552},    {4.2489, 0.34978},  {4.4993, 0.39478},
    {4.7496, 0.44485}};
inline constexpr DigitizedPoint kPaperFig4aEkin7cm[] = {
    {0.69956, 0},       {0.80265, 0.00072569}, {0.89838, 0.0029028}, {1.0015, 0.015239},
    {1.0972, 0.040639}, {1.2003, 0.071843},    {1.3034, 0.10522},    {1.3991, 0.14151},
    {1.5022, 0.17779},  {1.5979, 0.21771},     {1.701, 0.25689},     {1.7968, 0.29971},
    {1.8999, 0.34398},  {2.0029, 0.39042},     {2.0987, 0.43541},    {2.2018, 0.48984}};

// The digitized fig. 4a at amplitude_m (0.03 or 0.07), or empty.
inline std::span<const DigitizedPoint> paper_fig4a_ekin(double amplitude_m) {
  if (amplitude_m == 0.03) return kPaperFig4aEkin3cm;
  if (amplitude_m == 0.07) return kPaperFig4aEkin7cm;
  return {};
}

}  // namespace granlab::client
