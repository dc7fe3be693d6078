// How long a layer takes to settle after a step in f, and whether up and down ramps still
// differ once it has (issue 37): critical slowing down told from hysteresis. Inputs are a
// run's per-cycle means (the engine's CycleMean series), so waiting times come from one long
// run per step instead of one run per waiting time.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "analysis/line_fit.hpp"

namespace granlab {

// Mean of values[start, start + width); a series that ends before that (a run stopped as
// solid) gives the mean of its last `width` values: the state it was frozen in.
double window_mean(const std::vector<double>& values, int start, int width);

struct Relaxation {
  int cycles = 0;       // cycles until the block means stay within the final level's band
  bool steady = false;  // false: still drifting when the tail began (cycles is a lower bound)
  double level = std::numeric_limits<double>::quiet_NaN();  // mean of the tail
  double noise = std::numeric_limits<double>::quiet_NaN();  // per-cycle sd in the tail
};

// Blocks of `block` cycles; the tail is the last `tail_blocks` blocks. The relaxation time is
// the start of the first block from which every block mean lies within 3 noise/√block of the
// tail's level (3σ of a block mean, uncorrelated cycles). Needs (tail_blocks + 1) blocks.
Relaxation relaxation_time(const std::vector<double>& cycle_means, int block = 4,
                           int tail_blocks = 3);

// The loop of one pair of ramps at one waiting time: mean over the shared frequencies of
// ln(down/up). 0: no loop; ln 2: the down branch twice the up branch on average.
struct RampPair {
  std::vector<double> f, up, down;  // the same frequencies, one value per direction
};
double loop_log_width(const RampPair& pair);

// The loop's width against the waiting time over several packings (seeds), extrapolated to an
// infinitely slow ramp: width = w∞ + b/(W + 2), W the waiting time in cycles (2: the middle
// of a 4-cycle window), fitted to every (packing, wait) point alike, its σ from their scatter
// about the line: a few packings' standard error at one wait is itself too uncertain to
// weigh by.
struct LoopAgainstWait {
  std::vector<int> waits;
  std::vector<Estimate> width;  // mean over seeds, with their standard error
  std::vector<std::vector<double>> per_seed;
  Estimate infinite_wait;  // w∞
  bool determinable = false;
  std::string reason;
};
LoopAgainstWait loop_against_wait(const std::vector<int>& waits,
                                  const std::vector<std::vector<double>>& width_per_seed);

// Mean and standard error of values (n − 1 in the variance); sigma 0 for fewer than two.
Estimate mean_and_standard_error(const std::vector<double>& values);

}  // namespace granlab
