#include "engine/measurement.hpp"

namespace granlab {

Sample measure(const GrainState& s, std::int64_t contacts) {
  Sample out;
  const std::size_t n = s.size();
  if (n == 0) return out;
  double svx = 0, svy = 0, sy = 0, ek = 0, er = 0;
  for (std::size_t i = 0; i < n; ++i) {
    svx += s.vx[i];
    svy += s.vy[i];
    sy += s.y[i];
    ek += s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    if (s.inv_inertia[i] > 0.0) er += s.w[i] * s.w[i] / s.inv_inertia[i];
  }
  const double inv_n = 1.0 / double(n);
  out.vx_mean = svx * inv_n;
  out.vy_mean = svy * inv_n;
  out.y_mean = sy * inv_n;
  double tg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ux = s.vx[i] - out.vx_mean, uy = s.vy[i] - out.vy_mean;
    tg += s.mass[i] * (ux * ux + uy * uy);
  }
  out.e_kin = 0.5 * ek * inv_n;
  out.t_gran = 0.5 * tg * inv_n;
  out.e_rot = 0.5 * er * inv_n;
  out.contacts = contacts;
  return out;
}

double total_energy(const GrainState& s, double g) {
  double e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) + s.mass[i] * g * s.y[i];
    if (s.inv_inertia[i] > 0.0) e += 0.5 * s.w[i] * s.w[i] / s.inv_inertia[i];
  }
  return e;
}

}  // namespace granlab
