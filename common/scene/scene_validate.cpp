#include "scene/scene_validate.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

namespace granlab {

namespace {

std::string num(double x) { return nlohmann::json(x).dump(); }

class Checker {
 public:
  explicit Checker(std::vector<FieldError>& errors) : errors_(errors) {}

  // lo <= x <= hi (or lo < x when open_lo)
  void range(const char* path, double x, double lo, double hi, const char* unit,
             bool open_lo = false) {
    const bool ok = (open_lo ? x > lo : x >= lo) && x <= hi;
    if (ok) return;
    std::ostringstream allowed;
    allowed << (open_lo ? "greater than " : "from ") << lo << (open_lo ? " and up to " : " to ")
            << hi << " " << unit;
    errors_.push_back({path, num(x), allowed.str()});
  }
  void irange(const char* path, long long x, long long lo, long long hi) {
    if (x >= lo && x <= hi) return;
    errors_.push_back(
        {path, std::to_string(x), "an integer from " + std::to_string(lo) + " to " +
                                      std::to_string(hi)});
  }
  void fail(const char* path, std::string value, std::string allowed) {
    errors_.push_back({path, std::move(value), std::move(allowed)});
  }

 private:
  std::vector<FieldError>& errors_;
};

// The spring's fields: only with friction.model "spring"; its dashpot one way; a stiffness ratio
// only where the law has no stiffness of its own. Whether the dashpot and the springs are
// stable at dt, and whether beta0 is reachable, is the feasibility check's
// (run_parameters.cpp): it needs the derived dt.
void validate_spring(const Scene& s, Checker& c) {
  const FrictionSpec& f = s.friction;
  if (f.model == TangentialModel::spring && f.gamma_s)
    c.fail("friction.gamma_s", num(*f.gamma_s),
           "\"max\" or absent with friction.model \"spring\": gamma_s is the viscous law's "
           "dashpot; the spring's is friction.beta0 or friction.gamma_t");
  if (f.model != TangentialModel::spring) {
    const char* allowed = "absent unless friction.model is \"spring\"";
    if (f.kt_over_kn) c.fail("friction.kt_over_kn", num(*f.kt_over_kn), allowed);
    if (f.beta0) c.fail("friction.beta0", num(*f.beta0), allowed);
    if (f.gamma_t) c.fail("friction.gamma_t", num(*f.gamma_t), allowed);
    return;
  }
  if (f.beta0 && f.gamma_t)
    c.fail("friction.gamma_t", num(*f.gamma_t),
           "either friction.beta0 or friction.gamma_t, not both (gamma_t is derived from beta0)");
  if (f.beta0 && !(*f.beta0 > -1.0 && *f.beta0 < 1.0))
    c.fail("friction.beta0", num(*f.beta0),
           "between -1 and 1, both excluded (-1: a sticking impact leaves the contact point's "
           "tangential velocity as it came, 0: stops it, 1: reverses it; glass: 0.44)");
  if (f.gamma_t) c.range("friction.gamma_t", *f.gamma_t, 0.0, 1e12, "N s/m");
  if (s.contact.law == ContactLawKind::hertz) {
    if (f.kt_over_kn)
      c.fail("friction.kt_over_kn", num(*f.kt_over_kn),
             "absent with contact.law \"hertz\": Mindlin's k_t = 8 G* a follows from "
             "contact.youngs_modulus and contact.poisson_ratio");
    if (f.gamma_t)
      c.fail("friction.gamma_t", num(*f.gamma_t),
             "absent with contact.law \"hertz\": Mindlin's dashpot grows with the contact "
             "radius; give friction.beta0");
  } else if (f.kt_over_kn) {
    c.range("friction.kt_over_kn", *f.kt_over_kn, 0.0, 100.0,
            "(2/7 makes a sticking contact's tangential period the normal one)", true);
  }
}

}  // namespace

void validate_scene(const Scene& s, std::vector<FieldError>& errors) {
  Checker c(errors);
  const std::size_t before = errors.size();

  c.irange("grains.count", s.grains.count, 1, 1000000);
  c.range("grains.diameter", s.grains.diameter, 0.0, 1.0, "m", true);
  c.range("grains.diameter_spread", s.grains.diameter_spread, 0.0, 0.5 * s.grains.diameter,
          "m (at most half the mean diameter, so every grain has a positive size)");
  c.range("grains.density", s.grains.density, 0.0, 1e5, "kg/m^3", true);
  c.irange("grains.layers", s.grains.layers, 1, 10000);
  c.range("channel.length", s.channel.length, 0.0, 1000.0, "m", true);
  if (s.bottom.kind == BottomKind::glued_row)
    c.range("bottom.diameter", s.bottom.diameter, 0.0, 1.0, "m", true);
  if (s.drive.kind == DriveKind::none) {
    if (s.drive.amplitude != 0.0)
      c.fail("drive.amplitude", num(s.drive.amplitude), "0 or absent when drive.kind is \"none\"");
  } else {
    c.range("drive.amplitude", s.drive.amplitude, 0.0, 10.0, "m", true);
  }
  c.range("drive.frequency", s.drive.frequency, 0.0, 1e4, "Hz", true);
  c.range("contact.kn", s.contact.kn, 0.0, 1e13, "N/m", true);
  c.range("contact.restitution", s.contact.restitution, 0.0, 1.0, "(0: no rebound, 1: elastic)");
  // Checked whatever the law (the preset supplies both): a bad value is refused, not ignored.
  c.range("contact.youngs_modulus", s.contact.youngs_modulus, 0.0, 1e13, "Pa", true);
  if (!(s.contact.poisson_ratio >= 0.0 && s.contact.poisson_ratio < 0.5))
    c.fail("contact.poisson_ratio", num(s.contact.poisson_ratio),
           "from 0 up to (not including) 0.5");
  if (s.contact.law == ContactLawKind::hertz) {
    // Tsuji's dashpot reaches e_n = 0 only with an infinite coefficient (and contact time).
    if (s.contact.restitution < 0.01)
      c.fail("contact.restitution", num(s.contact.restitution),
             "from 0.01 to 1 when contact.law is \"hertz\"");
    if (s.contact.damping != DampingModel::per_pair)
      c.fail("contact.damping", nlohmann::json(to_string(s.contact.damping)).dump(),
             "\"per_pair\" when contact.law is \"hertz\" (Tsuji's dashpot is set from each "
             "pair's own m* and k)");
  }
  c.range("friction.mu", s.friction.mu, 0.0, 10.0, "");
  c.range("friction.mu_wall", s.friction.mu_wall, 0.0, 10.0, "");
  if (s.friction.gamma_s) c.range("friction.gamma_s", *s.friction.gamma_s, 0.0, 1e12, "N s/m");
  validate_spring(s, c);
  c.range("gravity.g", s.gravity.g, 0.0, 1e4, "m/s^2");
  if (s.integrator.steps_per_contact)
    c.range("integrator.steps_per_contact", *s.integrator.steps_per_contact, 1.0, 1e7, "");
  if (s.integrator.dt) c.range("integrator.dt", *s.integrator.dt, 0.0, 1.0, "s", true);
  c.irange("run.transient_cycles", s.run.transient_cycles, 0, 1000000);
  c.irange("run.measured_cycles", s.run.measured_cycles, 1, 1000000);
  c.irange("run.samples_per_cycle", s.run.samples_per_cycle, 1, 1000000);
  c.range("run.max_steps", s.run.max_steps, 1.0, 1e15, "steps");
  c.range("run.solid_displacement", s.run.solid_displacement, 0.0, 0.01,
          "(of A0; above 0.01 a hop to the next pocket could pass for rest)", true);
  if (s.run.target_sigma)
    c.range("run.target_sigma", *s.run.target_sigma, 0.0, 1.0,
            "(a relative standard error: 0.02 ends a run's measurement at 2 %)", true);
  if (s.output.snapshots) {
    const SnapshotSpec& sp = *s.output.snapshots;
    c.irange("output.snapshots.every_cycles", sp.every_cycles, 1, 1000000);
    if (sp.phases.size() > 1000) {
      errors.push_back({"output.snapshots.phases", std::to_string(sp.phases.size()) + " phases",
                        "at most 1000 phases a cycle"});
    } else {
      for (std::size_t i = 0; i < sp.phases.size(); ++i) {  // the first bad one only
        const bool in_period = sp.phases[i] >= 0.0 && sp.phases[i] < 1.0;
        // In increasing order: one scene, one hash (no [0.5, 0] beside [0, 0.5]).
        if (!in_period || (i > 0 && !(sp.phases[i] > sp.phases[i - 1]))) {
          errors.push_back({"output.snapshots.phases[" + std::to_string(i) + "]",
                            nlohmann::json(sp.phases[i]).dump(),
                            in_period ? "above the phase before it (" +
                                            nlohmann::json(sp.phases[i - 1]).dump() +
                                            "): phases in increasing order, each once"
                                      : "a fraction of a period, from 0 to below 1"});
          break;
        }
      }
      // Frames are kept in the database: a bound on what one run may store (a frame of the
      // paper's 342 grains is ~28 kB).
      const long long cycles = (long long)s.run.transient_cycles + s.run.measured_cycles;
      const long long frames = (cycles + sp.every_cycles - 1) / std::max(1, sp.every_cycles) *
                               (long long)sp.phases.size();
      if (frames > kMaxSnapshotFrames)
        errors.push_back(
            {"output.snapshots",
             std::to_string(frames) + " frames (" + std::to_string(cycles) + " cycles, every " +
                 std::to_string(sp.every_cycles) + ", " + std::to_string(sp.phases.size()) +
                 " phases)",
             "at most " + std::to_string(kMaxSnapshotFrames) +
                 " frames a run: fewer phases, a larger every_cycles or fewer cycles"});
      else if (frames * s.grains.count > kMaxSnapshotGrainFrames)
        errors.push_back(
            {"output.snapshots",
             std::to_string(frames) + " frames of " + std::to_string(s.grains.count) + " grains",
             "at most " + std::to_string(kMaxSnapshotGrainFrames) +
                 " grains × frames a run (~330 MB): fewer frames for this many grains"});
    }
    if (sp.frame == SnapshotFrameKind::lab && s.drive.kind != DriveKind::horizontal)
      errors.push_back({"output.snapshots.frame", "\"lab\"",
                        "\"container\" with drive.kind = " + std::string(to_string(s.drive.kind)) +
                            " (the lab frame adds the horizontal drive's motion)"});
  }
  c.range("settle.max_time", s.settle.max_time, 0.0, 1e4, "s", true);
  c.range("settle.kinetic_tolerance", s.settle.kinetic_tolerance, 0.0, 1.0, "", true);
  c.range("watchdog.max_overlap", s.watchdog.max_overlap, 0.0, 1.0,
          "(fraction of the smaller radius)", true);
  c.range("watchdog.energy_growth", s.watchdog.energy_growth, 0.0, 1e6, "", true);
  c.range("watchdog.speed_factor", s.watchdog.speed_factor, 1.0, 1e9, "");
  if (errors.size() != before) return;  // consistency checks assume sane ranges

  // Geometry.
  const double d_max = s.grains.diameter + s.grains.diameter_spread;
  if (s.channel.length < 3.0 * d_max) {
    std::ostringstream a;
    a << "at least three of the largest grains, 3 x " << d_max << " = " << 3.0 * d_max << " m";
    c.fail("channel.length", num(s.channel.length), a.str());
  }
  const int per_layer = (s.grains.count + s.grains.layers - 1) / s.grains.layers;
  if (per_layer * s.grains.diameter > s.channel.length) {
    std::ostringstream a;
    a << "a channel holding " << per_layer << " grains side by side per layer ("
      << s.grains.count << " grains in " << s.grains.layers << " layers): at least "
      << per_layer * s.grains.diameter << " m, or more grains.layers";
    c.fail("channel.length", num(s.channel.length), a.str());
  }
  if (s.bottom.kind == BottomKind::glued_row) {
    const double n = std::round(s.channel.length / s.bottom.diameter);
    const double spacing = s.channel.length / n;
    if (n < 3 || std::fabs(spacing - s.bottom.diameter) > 1e-3 * s.bottom.diameter) {
      std::ostringstream a;
      a << "a diameter that tiles channel.length with touching spheres (length / diameter an "
           "integer >= 3 within 0.1%); here length / diameter = "
        << s.channel.length / s.bottom.diameter;
      c.fail("bottom.diameter", num(s.bottom.diameter), a.str());
    }
  }
  if (s.bottom.kind == BottomKind::none && s.gravity.g > 0.0)
    c.fail("bottom.kind", "\"none\"",
           "\"glued_row\" or \"flat\" while gravity.g > 0 (without a bottom grains fall forever)");
  if (s.drive.kind != DriveKind::none && s.bottom.kind == BottomKind::none)
    c.fail("drive.kind", nlohmann::json(to_string(s.drive.kind)).dump(),
           "\"none\" when bottom.kind is \"none\" (the drive acts through the bottom)");
  if (s.run.stop_when_solid && s.drive.kind == DriveKind::none)
    c.fail("run.stop_when_solid", "true",
           "false when drive.kind is \"none\" (the threshold is a fraction of the drive's "
           "speed A0 w)");
}

}  // namespace granlab
