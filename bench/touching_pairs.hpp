// What the at-rest contact-loop prototypes share (bench/contact_loop_layout.cpp and
// bench/contact_loop_colored.cpp): a settled layer read from CSV, its touching pairs in the
// kernel's (i, j) order, the kernel's contact arithmetic on the engine's structure of arrays
// (linear law, friction, rotation; grain pairs only, without the `pushed` flags and the
// per-pair coefficient), and a timer. Header-only: each prototype is one translation unit.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace contact_loop {

struct Layer {
  std::vector<double> x, y, r, vx, vy, w;
};
struct Touch {  // a touching pair: grains, unit normal from j to i, distance
  std::uint32_t i, j;
  double nx, ny, dist;
};
// The anchor's model at k_n = 10^6 N/m: the mean pair's gamma_n (N s/m), mu, the capped
// gamma_s, the overlap limit.
constexpr double kKn = 1e6, kGammaN = 6.183e-2, kMu = 0.1, kGammaS = 0.4097, kLimit = 0.2;

inline Layer read_layer(const char* path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read ") + path);
  Layer l;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double v[6];
    for (double& e : v)
      if (!(s >> e))
        throw std::runtime_error(std::string(path) + ": not x,y,radius,vx,vy,w: " + line);
    for (auto [a, e] : {std::pair{&l.x, v[0]},
                        {&l.y, v[1]},
                        {&l.r, v[2]},
                        {&l.vx, v[3]},
                        {&l.vy, v[4]},
                        {&l.w, v[5]}})
      a->push_back(e);
  }
  return l;
}

// The touching pairs in (i, j) order, as the kernel finds them (channel 0.1008 m, periodic).
inline std::vector<Touch> touching(const Layer& l) {
  std::vector<Touch> t;
  for (std::uint32_t i = 0; i < l.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < l.x.size(); ++j) {
      double dx = l.x[i] - l.x[j];
      dx += -0.1008 * std::round(dx / 0.1008);
      const double dy = l.y[i] - l.y[j], d2 = dx * dx + dy * dy;
      if (d2 >= (l.r[i] + l.r[j]) * (l.r[i] + l.r[j])) continue;
      const double d = std::sqrt(d2), inv = 1.0 / d;
      t.push_back({i, j, dx * inv, dy * inv, d});
    }
  return t;
}

inline double soa(const Layer& l, const std::vector<Touch>& t, double* fx, double* fy, double* tq) {
  double excess = -1.0;
  for (const Touch& c : t) {
    const std::uint32_t i = c.i, j = c.j;
    const double ri = l.r[i], rj = l.r[j], overlap = (ri + rj) - c.dist;
    excess = std::max(excess, overlap - kLimit * std::min(ri, rj));
    const double dvx = l.vx[i] - l.vx[j], dvy = l.vy[i] - l.vy[j];
    const double vn = dvx * c.nx + dvy * c.ny, fn = kKn * overlap - kGammaN * vn;
    double cx = fn * c.nx, cy = fn * c.ny;
    double vs = -dvx * c.ny + dvy * c.nx;
    vs -= ri * l.w[i] + rj * l.w[j];
    const double cap = kMu * std::fabs(fn), ft = std::clamp(-kGammaS * vs, -cap, cap);
    cx -= ft * c.ny;
    cy += ft * c.nx;
    tq[i] -= ri * ft;
    tq[j] -= rj * ft;
    fx[i] += cx;
    fy[i] += cy;
    fx[j] -= cx;
    fy[j] -= cy;
  }
  return excess;
}

// The median over `repeats` of the time per contact of 20,000 calls of body.
template <class Body>
double ns_per_contact(int repeats, std::size_t contacts, Body body) {
  std::vector<double> runs;
  constexpr int kLoops = 20000;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kLoops; ++k) body();
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    runs.push_back(dt.count() / (double(kLoops) * double(contacts)) * 1e9);
  }
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

// The prototypes' command line: SETTLED.csv [REPEATS, default 5]; false after the usage.
struct Input {
  Layer layer;
  int repeats = 5;
  std::vector<Touch> touching;
};
inline bool read_input(int argc, char** argv, Input& in) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SETTLED.csv [REPEATS]\n", argv[0]);
    return false;
  }
  in.layer = read_layer(argv[1]);
  in.repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  in.touching = touching(in.layer);
  return true;
}

}  // namespace contact_loop
