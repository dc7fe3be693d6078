// Gear's predictor-corrector, the paper's integrator: six Nordsieck values per degree of
// freedom (x, h x', h^2/2 x'', ..., h^5/120 x^(5)), Pascal-triangle predictor, corrector
// coefficients for velocity-dependent forces (alpha_0 = 3/20). Forces are evaluated at the
// predicted positions and velocities. The rotation angle itself is never needed, so only the
// derivatives of the spin are kept.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "engine/integrator.hpp"

namespace granlab {

template <bool Rotation, bool BodyForce>
class Gear5 final : public Integrator {
 public:
  static constexpr double c0 = 3.0 / 20.0, c1 = 251.0 / 360.0, c3 = 11.0 / 18.0,
                          c4 = 1.0 / 6.0, c5 = 1.0 / 60.0;

  Gear5(double dt, std::size_t n) : h_(dt), inv_h_(1.0 / dt), h2_half_(0.5 * dt * dt) {
    for (auto& v : dx_) v.assign(n, 0.0);
    for (auto& v : dy_) v.assign(n, 0.0);
    if constexpr (Rotation)
      for (auto& v : dw_) v.assign(n, 0.0);
  }

  void prime(GrainState& s, BodyAcceleration a) override {
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      dx_[0][i] = h_ * s.vx[i];
      dy_[0][i] = h_ * s.vy[i];
      dx_[1][i] = h2_half_ * accel_x(s, i, a);
      dy_[1][i] = h2_half_ * accel_y(s, i, a);
      for (int k = 2; k < 5; ++k) dx_[k][i] = dy_[k][i] = 0.0;
      if constexpr (Rotation) {
        dw_[0][i] = h_ * s.w[i];
        dw_[1][i] = h2_half_ * s.torque[i] * s.inv_inertia[i];
        for (int k = 2; k < 5; ++k) dw_[k][i] = 0.0;
      }
    }
  }

  double predict(GrainState& s, BodyAcceleration) override {
    const std::size_t n = s.size();
    double max_d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ddx = predict_dof(s.x[i], dx_, i);
      const double ddy = predict_dof(s.y[i], dy_, i);
      s.vx[i] = dx_[0][i] * inv_h_;
      s.vy[i] = dy_[0][i] * inv_h_;
      max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
    }
    if constexpr (Rotation) {
      for (std::size_t i = 0; i < n; ++i) {
        double unused = 0.0;
        predict_dof(unused, dw_, i);
        s.w[i] = dw_[0][i] * inv_h_;
      }
    }
    return std::sqrt(max_d2);
  }

  double correct(GrainState& s, BodyAcceleration a) override {
    const std::size_t n = s.size();
    double max_d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = h2_half_ * accel_x(s, i, a) - dx_[1][i];
      const double ey = h2_half_ * accel_y(s, i, a) - dy_[1][i];
      s.x[i] += c0 * ex;
      s.y[i] += c0 * ey;
      correct_dof(dx_, i, ex);
      correct_dof(dy_, i, ey);
      s.vx[i] = dx_[0][i] * inv_h_;
      s.vy[i] = dy_[0][i] * inv_h_;
      max_d2 = std::max(max_d2, c0 * c0 * (ex * ex + ey * ey));
    }
    if constexpr (Rotation) {
      for (std::size_t i = 0; i < n; ++i) {
        const double ew = h2_half_ * s.torque[i] * s.inv_inertia[i] - dw_[1][i];
        correct_dof(dw_, i, ew);
        s.w[i] = dw_[0][i] * inv_h_;
      }
    }
    return std::sqrt(max_d2);
  }

 private:
  using Derivatives = std::array<std::vector<double>, 5>;  // h x', h^2/2 x'', ... h^5/120 x^(5)

  static double accel_x(const GrainState& s, std::size_t i, BodyAcceleration a) {
    if constexpr (BodyForce) return s.fx[i] * s.inv_mass[i] + a.ax;
    return s.fx[i] * s.inv_mass[i];
  }
  static double accel_y(const GrainState& s, std::size_t i, BodyAcceleration a) {
    if constexpr (BodyForce) return s.fy[i] * s.inv_mass[i] + a.ay;
    return s.fy[i] * s.inv_mass[i];
  }

  // Pascal triangle; returns the displacement of x0.
  static double predict_dof(double& x0, Derivatives& d, std::size_t i) {
    const double r1 = d[0][i], r2 = d[1][i], r3 = d[2][i], r4 = d[3][i], r5 = d[4][i];
    const double step = r1 + r2 + r3 + r4 + r5;
    x0 += step;
    d[0][i] = r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5;
    d[1][i] = r2 + 3.0 * r3 + 6.0 * r4 + 10.0 * r5;
    d[2][i] = r3 + 4.0 * r4 + 10.0 * r5;
    d[3][i] = r4 + 5.0 * r5;
    return step;
  }

  static void correct_dof(Derivatives& d, std::size_t i, double e) {
    d[0][i] += c1 * e;
    d[1][i] += e;  // c2 = 1
    d[2][i] += c3 * e;
    d[3][i] += c4 * e;
    d[4][i] += c5 * e;
  }

  double h_, inv_h_, h2_half_;
  Derivatives dx_, dy_, dw_;
};

}  // namespace granlab
