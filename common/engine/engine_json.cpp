#include "engine/engine_json.hpp"

#include <cmath>
#include <limits>

#include "engine/engine_version.hpp"

namespace granlab {

namespace {
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json value_sigma_json(double value, double sigma) {
  return {{"value", finite_or_null(value)}, {"sigma", finite_or_null(sigma)}};
}

nlohmann::json to_json(const Estimate& e) {
  nlohmann::json j = value_sigma_json(e.value, e.sigma);
  j["count"] = e.count;
  return j;
}

std::optional<Estimate> estimate_from_json(const nlohmann::json& j) {
  if (!j.is_object()) return std::nullopt;
  const auto v = j.find("value");
  if (v == j.end() || !v->is_number()) return std::nullopt;
  Estimate e;
  e.value = v->get<double>();
  const auto s = j.find("sigma");
  e.sigma =
      s != j.end() && s->is_number() ? s->get<double>() : std::numeric_limits<double>::quiet_NaN();
  const auto n = j.find("count");
  if (n != j.end() && n->is_number_integer()) e.count = n->get<int>();
  return e;
}

nlohmann::json to_json(const EffectSet& e) {
  return {{"friction_grain", e.friction_grain},
          {"friction_bottom", e.friction_bottom},
          {"rotation", e.rotation},
          {"gravity", e.gravity},
          {"normal_clipping", e.normal_clipping},
          {"drive", to_string(e.drive)},
          {"bottom", to_string(e.bottom)},
          {"contact_law", to_string(e.law)},
          {"damping", to_string(e.damping)},
          {"integrator", to_string(e.integrator)},
          {"tangential", to_string(e.tangential)},
          {"kernel", kernel_name(e)}};
}

nlohmann::json to_json(const WatchdogDiagnostic& d) {
  return {{"phase", d.phase},       {"step", d.step},   {"time", d.time},   {"grain", d.grain},
          {"quantity", d.quantity}, {"value", d.value}, {"limit", d.limit}, {"message", d.message}};
}

nlohmann::json time_step_json(const RunParameters& p) {
  return {{"dt", p.dt},
          {"dt_stable", p.dt_stable},
          {"t_contact", p.t_contact},
          {"steps_per_contact", p.steps_per_contact},
          {"gamma_s", {{"value", p.gamma_s}, {"cap", p.gamma_s_cap}, {"capped", p.gamma_s_capped}}}};
}

nlohmann::json spring_json(const RunParameters& p) {
  if (!p.spring) return nullptr;
  return {{"kt_over_kn", p.kt_over_kn},
          {"beta0", p.beta0},
          {"damping_ratio", p.tangential_damping_ratio},
          {"gamma_t_mean_pair", p.gamma_t_mean},
          {"t_contact_tangential", p.t_contact_tangential}};
}

nlohmann::json to_json(const RunResult& r) {
  const RunParameters& p = r.params;
  nlohmann::json cycles = nlohmann::json::array();
  for (const auto& c : r.cycles)
    cycles.push_back(
        {{"cycle", c.cycle}, {"samples", c.samples}, {"e_kin", c.e_kin}, {"t_gran", c.t_gran}});
  nlohmann::json j = {
      {"status", to_string(r.status)},
      {"engine_version", kEngineVersion},
      {"e_kin", to_json(r.e_kin)},
      {"t_gran", to_json(r.t_gran)},
      {"steps", r.settle_steps + r.drive_steps},
      {"settle_steps", r.settle_steps},
      {"drive_steps", r.drive_steps},
      {"wall_seconds", r.wall_seconds},
      {"cpu_seconds", r.cpu_seconds},
      {"steps_per_second",
       r.drive_wall_seconds > 0 ? double(r.drive_steps) / r.drive_wall_seconds : 0.0},
      {"neighbor_builds", r.neighbor_builds},
      {"two_step_sweeps", r.two_step_sweeps},
      {"simd", to_string(r.simd)},
      {"effects", to_json(r.effects)},
      {"cycles", cycles}};
  j.update(time_step_json(p));
  if (p.spring) j["tangential_spring"] = spring_json(p);
  j["settle_reused"] = r.settle_reused;
  j["settle_key"] = r.settle_key.empty() ? nlohmann::json() : nlohmann::json(r.settle_key);
  j["reused_settle_steps"] = r.reused_settle_steps;
  j["reused_settle_cpu_seconds"] = r.reused_settle_cpu_seconds;
  auto phase = [](const PhaseCost& c) {
    return nlohmann::json{{"steps", c.steps}, {"cpu_seconds", c.cpu_seconds}};
  };
  j["phases"] = {{"settle", phase(r.settle_phase)},
                 {"transient", phase(r.transient_phase)},
                 {"measured", phase(r.measured_phase)}};
  if (r.resumed_at_step >= 0) j["resumed_at_step"] = r.resumed_at_step;
  if (r.watchdog) j["watchdog"] = to_json(*r.watchdog);
  if (r.converged_stop) {
    const ConvergedStop& c = *r.converged_stop;
    j["converged_stop"] = {{"measured_cycles", c.measured_cycles},
                           {"target_sigma", c.target},
                           {"e_kin_relative_sigma", c.e_kin_relative_sigma},
                           {"t_gran_relative_sigma", c.t_gran_relative_sigma},
                           {"planned_drive_steps", c.planned_drive_steps},
                           {"drive_steps_saved", c.planned_drive_steps - r.drive_steps}};
  }
  if (r.solid_stop) {
    const SolidStop& st = *r.solid_stop;
    j["solid_stop"] = {{"cycle", st.cycle},
                       {"window_start", st.window_start},
                       {"cold", st.cold},
                       {"cold_limit", st.cold_limit},
                       {"e_kin_mean", st.e_kin_mean},
                       {"largest_move", st.largest_move},
                       {"threshold", st.threshold},
                       {"e_kin_max", st.e_kin_max},
                       {"t_gran_max", st.t_gran_max},
                       {"planned_drive_steps", st.planned_drive_steps},
                       {"drive_steps_saved", st.planned_drive_steps - r.drive_steps}};
  }
  return j;
}

}  // namespace granlab
