// The early stop of solid runs (run.stop_when_solid). A layer is solid over a window of one
// drive period when no grain's centre moved by more than run.solid_displacement x A0 between
// the window's first and last sample: a solid layer only sways and rocks in place, and returns
// every period; one hop to the next pocket of the glued row is 0.14 mm, ~5x the default's
// 30 um at A0 = 3 cm. Or when its mean kinetic energy per grain over the window is as low as
// a settled layer's (settle.kinetic_tolerance x m g d): the tangential force is viscous, with
// no static friction, so a locked layer still creeps, and at k_n = 1e6 it crept by more than
// 30 um a period for 4 periods after its T_gran had fallen to 1e-4 of the fluid's. Windows
// start every quarter period, so a layer that locks within the first quarter of the kick's
// cycle stops after 1.25 periods, not after the two whole cycles an aligned test needs (at
// the paper's stiffness a solid run costs ~155,000 steps/s).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/grain_state.hpp"
#include "engine/sample.hpp"
#include "scene/scene.hpp"

namespace granlab {

// Why a run with run.stop_when_solid ended before its planned cycles: the evidence.
struct SolidStop {
  int cycle = 0;            // the drive cycle the quiet window began in
  bool cold = false;        // stopped by the kinetic energy, not by the displacement
  double window_start = 0;  // in periods since the drive began: 0, 0.25, 0.5, ...
  double largest_move = 0;  // m: the largest net displacement of a grain over the window
  double threshold = 0;     // m: run.solid_displacement x A0
  double cold_limit = 0;    // J per grain: settle.kinetic_tolerance x m g d
  double e_kin_mean = 0, t_gran_mean = 0;  // J per grain: the window's sample means
  double e_kin_max = 0, t_gran_max = 0;    // J per grain: its largest samples
  std::int64_t planned_drive_steps = 0;
};

class SolidWatch {
 public:
  // `cold_limit`: the settled layer's kinetic energy per grain (J; 0: never cold).
  SolidWatch(const Scene& sc, bool allowed, double cold_limit)
      : on_(allowed && sc.run.stop_when_solid && sc.drive.kind != DriveKind::none),
        threshold_(sc.run.solid_displacement * sc.drive.amplitude),
        cold_(cold_limit),
        length_(sc.channel.length),
        frequency_(sc.drive.frequency) {}

  // Called with every sample, in order. The sample that starts quarter q closes quarter q - 1
  // and, from q = 4 on, the window of quarters [q - 4, q).
  void on_sample(const Sample& smp, const GrainState& s) {
    if (!on_ || stop_) return;
    const long quarter = long(std::floor(4.0 * smp.time * frequency_));
    if (quarter != current_) {
      if (current_ >= 0 && quarter >= 4) check(quarter, s);
      if (stop_) return;
      current_ = quarter;
      Quarter& q = quarters_[std::size_t(quarter % 5)];
      q = Quarter{quarter, s.x, s.y};
    }
    Quarter& q = quarters_[std::size_t(quarter % 5)];
    q.e_sum += smp.e_kin;
    q.t_sum += smp.t_gran;
    q.e_max = std::max(q.e_max, smp.e_kin);
    q.t_max = std::max(q.t_max, smp.t_gran);
    ++q.samples;
  }

  bool stopped() const { return stop_; }
  const SolidStop& evidence() const { return evidence_; }

  struct Quarter {
    long index = -1;
    std::vector<double> x, y;  // the grains at its first sample
    double e_sum = 0, t_sum = 0, e_max = 0, t_max = 0;
    int samples = 0;
  };
  // The quarters a watch that has not stopped remembers, for a resumed run to continue from
  // (drive_checkpoint.hpp).
  struct State {
    long current = -1;
    std::array<Quarter, 5> quarters;
  };
  State state() const { return {current_, quarters_}; }
  void restore(State state) {
    current_ = state.current;
    quarters_ = std::move(state.quarters);
  }

 private:
  // The window of the four quarters before `quarter`, if all four were seen.
  void check(long quarter, const GrainState& s) {
    const Quarter& start = quarters_[std::size_t((quarter - 4) % 5)];
    if (start.index != quarter - 4) return;
    const double moved = largest_move(start, s);
    SolidStop st;
    int samples = 0;
    for (long k = quarter - 4; k < quarter; ++k) {
      const Quarter& q = quarters_[std::size_t(k % 5)];
      if (q.index != k) continue;  // fewer than 4 samples a period leave quarters empty
      st.e_kin_mean += q.e_sum;
      st.t_gran_mean += q.t_sum;
      st.e_kin_max = std::max(st.e_kin_max, q.e_max);
      st.t_gran_max = std::max(st.t_gran_max, q.t_max);
      samples += q.samples;
    }
    if (samples == 0) return;
    st.e_kin_mean /= samples;
    st.t_gran_mean /= samples;
    st.cold = !(moved < threshold_) && st.e_kin_mean < cold_;
    if (!(moved < threshold_) && !st.cold) return;
    st.window_start = 0.25 * double(quarter - 4);
    st.cycle = int((quarter - 4) / 4);
    st.largest_move = moved;
    st.threshold = threshold_;
    st.cold_limit = cold_;
    evidence_ = st;
    stop_ = true;
  }

  // x is unwrapped between neighbour-list builds and wrapped at them: nearest image.
  double largest_move(const Quarter& start, const GrainState& s) const {
    double m2 = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      double dx = s.x[i] - start.x[i];
      dx -= length_ * std::round(dx / length_);
      const double dy = s.y[i] - start.y[i];
      m2 = std::max(m2, dx * dx + dy * dy);
    }
    return std::sqrt(m2);
  }

  bool on_;
  double threshold_, cold_, length_, frequency_;
  long current_ = -1;
  bool stop_ = false;
  std::array<Quarter, 5> quarters_;
  SolidStop evidence_;
};

}  // namespace granlab
