// Gear's predictor-corrector, the paper's integrator: six Nordsieck values per degree of
// freedom (x, h x', h^2/2 x'', ..., h^5/120 x^(5)), Pascal-triangle predictor, corrector
// coefficients for velocity-dependent forces (alpha_0 = 3/20). Forces are evaluated at the
// predicted positions and velocities. The rotation angle itself is never needed, so only the
// derivatives of the spin are kept.
#pragma once

#include "engine/simd_target.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/integrator.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

template <bool Rotation, bool BodyForce>
class Gear5 final : public Integrator {
 public:
  static constexpr double c0 = 3.0 / 20.0, c1 = 251.0 / 360.0, c3 = 11.0 / 18.0, c4 = 1.0 / 6.0,
                          c5 = 1.0 / 60.0;

  Gear5(double dt, std::size_t n) : h_(dt), inv_h_(1.0 / dt), h2_half_(0.5 * dt * dt) {
    for (auto* d : {&dx_, &dy_, &dw_})
      for (auto& v : *d) v.assign(d == &dw_ && !Rotation ? 0 : n, 0.0);
  }

  void prime(GrainState& s, BodyAcceleration a) override {
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      dx_[0][i] = h_ * s.vx[i];
      dy_[0][i] = h_ * s.vy[i];
      dx_[1][i] = h2_half_ * (s.fx[i] * s.inv_mass[i] + (BodyForce ? a.ax : 0.0));
      dy_[1][i] = h2_half_ * (s.fy[i] * s.inv_mass[i] + (BodyForce ? a.ay : 0.0));
      for (int k = 2; k < 5; ++k) dx_[k][i] = dy_[k][i] = 0.0;
      if constexpr (Rotation) {
        dw_[0][i] = h_ * s.w[i];
        dw_[1][i] = h2_half_ * s.torque[i] * s.inv_inertia[i];
        for (int k = 2; k < 5; ++k) dw_[k][i] = 0.0;
      }
    }
  }

  double predict(GrainState& s, BodyAcceleration) override {
    const double moved_x = predict_dof(s.size(), s.x.data(), s.vx.data(), s.fx.data(), dx_);
    const double moved_y = predict_dof(s.size(), s.y.data(), s.vy.data(), s.fy.data(), dy_);
    if constexpr (Rotation) predict_dof(s.size(), nullptr, s.w.data(), s.torque.data(), dw_);
    return std::sqrt(moved_x * moved_x + moved_y * moved_y);
  }

  // moved: the largest corrector and predictor displacements, x and y apart, as one pass has.
  void correct_grains(GrainState& s, BodyAcceleration a, std::size_t begin, std::size_t end,
                      TravelParts& moved) override {
    const double* im = s.inv_mass.data();
    moved[0] = std::max(moved[0], correct_dof<true>(begin, end, s.x.data(), s.vx.data(),
                                                    s.fx.data(), im, BodyForce ? a.ax : 0.0, dx_));
    moved[1] = std::max(moved[1], correct_dof<true>(begin, end, s.y.data(), s.vy.data(),
                                                    s.fy.data(), im, BodyForce ? a.ay : 0.0, dy_));
    if constexpr (Rotation)
      correct_dof<false>(begin, end, nullptr, s.w.data(), s.torque.data(), s.inv_inertia.data(),
                         0.0, dw_);
  }

  void correct_and_predict_grains(GrainState& s, BodyAcceleration a, std::size_t begin,
                                  std::size_t end, TravelParts& moved) override {
    const double* im = s.inv_mass.data();
    const Moved mx = correct_predict_dof<true>(begin, end, s.x.data(), s.vx.data(), s.fx.data(), im,
                                               BodyForce ? a.ax : 0.0, dx_);
    const Moved my = correct_predict_dof<true>(begin, end, s.y.data(), s.vy.data(), s.fy.data(), im,
                                               BodyForce ? a.ay : 0.0, dy_);
    if constexpr (Rotation)
      correct_predict_dof<false>(begin, end, nullptr, s.w.data(), s.torque.data(),
                                 s.inv_inertia.data(), 0.0, dw_);
    moved[0] = std::max(moved[0], mx.corrected);
    moved[1] = std::max(moved[1], my.corrected);
    moved[2] = std::max(moved[2], mx.predicted);
    moved[3] = std::max(moved[3], my.predicted);
  }

  std::vector<double> history() const override {
    std::vector<double> h;
    for (const Derivatives* d : {&dx_, &dy_, &dw_})
      for (const auto& v : *d) h.insert(h.end(), v.begin(), v.end());
    return h;
  }
  void restore_history(const std::vector<double>& h) override {
    std::size_t size = 0;
    for (const Derivatives* d : {&dx_, &dy_, &dw_})
      for (const auto& v : *d) size += v.size();
    if (h.size() != size) throw std::invalid_argument("Gear5: history of another system");
    auto at = h.begin();
    for (Derivatives* d : {&dx_, &dy_, &dw_})
      for (auto& v : *d) {
        std::copy(at, at + std::ptrdiff_t(v.size()), v.begin());
        at += std::ptrdiff_t(v.size());
      }
  }

  double travel(const TravelParts& m) const override {
    return std::sqrt(m[0] * m[0] + m[1] * m[1]) + std::sqrt(m[2] * m[2] + m[3] * m[3]);
  }

 private:
  using Derivatives = std::array<std::vector<double>, 5>;  // h x', h^2/2 x'', ... h^5/120 x^(5)
  struct Moved {
    double corrected = 0, predicted = 0;
  };

  // correct_dof followed by predict_dof in one pass, the same operations in the same order.
  // HasX: the degree of freedom has a position (x, y; the spin has none), a compile-time
  // switch so that the loop carries no test.
  template <bool HasX>
  Moved correct_predict_dof(std::size_t begin, std::size_t end, double* __restrict x0,
                            double* __restrict v, double* __restrict f,
                            const double* __restrict inv_m, double body, Derivatives& d) {
    double* __restrict r1 = d[0].data();
    double* __restrict r2 = d[1].data();
    double* __restrict r3 = d[2].data();
    double* __restrict r4 = d[3].data();
    double* __restrict r5 = d[4].data();
    const double inv_h = inv_h_, h2_half = h2_half_;
    double mc = 0.0, mp = 0.0;
#pragma omp simd reduction(max : mc, mp)
    for (std::size_t i = begin; i < end; ++i) {
      const double e = h2_half * (f[i] * inv_m[i] + body) - r2[i];
      double q1 = r1[i] + c1 * e, q2 = r2[i] + e, q3 = r3[i] + c3 * e, q4 = r4[i] + c4 * e,
             q5 = r5[i] + c5 * e;
      const double ac = std::fabs(c0 * e);
      mc = mc > ac ? mc : ac;
      const double step = q1 + q2 + q3 + q4 + q5;
      if constexpr (HasX) x0[i] = (x0[i] + c0 * e) + step;
      const double ap = std::fabs(step);
      mp = mp > ap ? mp : ap;
      q1 += 2.0 * q2 + 3.0 * q3 + 4.0 * q4 + 5.0 * q5;
      q2 += 3.0 * q3 + 6.0 * q4 + 10.0 * q5;
      q3 += 4.0 * q4 + 10.0 * q5;
      q4 += 5.0 * q5;
      r1[i] = q1;
      r2[i] = q2;
      r3[i] = q3;
      r4[i] = q4;
      r5[i] = q5;
      v[i] = q1 * inv_h;
      f[i] = 0.0;
    }
    return {mc, mp};
  }

  // Pascal triangle on one degree of freedom; returns the largest |change of x0|.
  // x0 may be null (the spin's angle is not tracked); v receives x'; the force f is zeroed.
  double predict_dof(std::size_t n, double* __restrict x0, double* __restrict v,
                     double* __restrict f, Derivatives& d) {
    double* __restrict r1 = d[0].data();
    double* __restrict r2 = d[1].data();
    double* __restrict r3 = d[2].data();
    double* __restrict r4 = d[3].data();
    double* __restrict r5 = d[4].data();
    const double inv_h = inv_h_;
    double moved = 0.0;
    if (x0) {
#pragma omp simd reduction(max : moved)
      for (std::size_t i = 0; i < n; ++i) {
        const double step = r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
        x0[i] += step;
        const double a = std::fabs(step);
        moved = moved > a ? moved : a;
      }
    }
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      r1[i] += 2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i];
      r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
      r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
      r4[i] += 5.0 * r5[i];
      v[i] = r1[i] * inv_h;
      f[i] = 0.0;
    }
    return moved;
  }

  // delta = h^2/2 (f / m + a) - r2, distributed with Gear's coefficients.
  template <bool HasX>
  double correct_dof(std::size_t begin, std::size_t end, double* __restrict x0,
                     double* __restrict v, const double* __restrict f,
                     const double* __restrict inv_m, double body, Derivatives& d) {
    double* __restrict r1 = d[0].data();
    double* __restrict r2 = d[1].data();
    double* __restrict r3 = d[2].data();
    double* __restrict r4 = d[3].data();
    double* __restrict r5 = d[4].data();
    const double inv_h = inv_h_, h2_half = h2_half_;
    double moved = 0.0;
#pragma omp simd reduction(max : moved)
    for (std::size_t i = begin; i < end; ++i) {
      const double e = h2_half * (f[i] * inv_m[i] + body) - r2[i];
      if constexpr (HasX) x0[i] += c0 * e;
      r1[i] += c1 * e;
      r2[i] += e;  // c2 = 1
      r3[i] += c3 * e;
      r4[i] += c4 * e;
      r5[i] += c5 * e;
      v[i] = r1[i] * inv_h;
      const double a = std::fabs(c0 * e);
      moved = moved > a ? moved : a;
    }
    return moved;
  }

  double h_, inv_h_, h2_half_;
  Derivatives dx_, dy_, dw_;
};

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
