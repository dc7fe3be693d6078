#include "scene/scene_json.hpp"

#include "scene/accuracy_presets.hpp"
#include "scene/json_bounded_parse.hpp"
#include "scene/json_object_reader.hpp"
#include "scene/scene_presets.hpp"
#include "scene/scene_validate.hpp"

namespace granlab {

using nlohmann::json;

namespace {

// integrator.dt and integrator.steps_per_contact are alternatives: the one the user gives
// replaces the preset's, instead of both being present.
void drop_replaced_alternative(json& merged, const json& user) {
  if (!user.contains("integrator") || !user["integrator"].is_object()) return;
  const json& ui = user["integrator"];
  if (!merged.contains("integrator") || !merged["integrator"].is_object()) return;
  json& mi = merged["integrator"];
  if (ui.contains("dt") && !ui.contains("steps_per_contact")) mi.erase("steps_per_contact");
  if (ui.contains("steps_per_contact") && !ui.contains("dt")) mi.erase("dt");
  // Likewise the spring's dashpot: friction.beta0 or friction.gamma_t.
  if (user.contains("friction") && user["friction"].is_object() && merged.contains("friction") &&
      merged["friction"].is_object()) {
    const json& uf = user["friction"];
    json& mf = merged["friction"];
    if (uf.contains("beta0") && !uf.contains("gamma_t")) mf.erase("gamma_t");
    if (uf.contains("gamma_t") && !uf.contains("beta0")) mf.erase("beta0");
  }
}

// The spring's defaults, filled in so that the canonical form names every setting the engine
// reads (an explicit default and an absent one are the same scene): k_t / k_n from the
// spheres' moment of inertia (the sticking contact's tangential period is then the normal
// one: 1 / (1 + m r^2 / I) = 2/7 with rotation, 1 without), beta0 of glass (kGlassBeta0).
// Hertz has Mindlin's k_t, so no ratio is filled in there.
void fill_spring_defaults(Scene& s) {
  if (s.friction.model != TangentialModel::spring) return;
  if (!s.friction.kt_over_kn && s.contact.law == ContactLawKind::linear)
    s.friction.kt_over_kn = s.rotation.enabled ? 1.0 / (1.0 + 2.5) : 1.0;
  if (!s.friction.beta0 && !s.friction.gamma_t && s.contact.law == ContactLawKind::linear)
    s.friction.beta0 = kGlassBeta0;
}

void read_gamma_s(JsonObjectReader& r, std::optional<double>& out, std::vector<FieldError>& errors,
                  const json& object) {
  const char* allowed = "\"max\" (the largest stable value) or a number >= 0 (N s/m)";
  if (object.is_object() && object.contains("gamma_s") && object["gamma_s"].is_string()) {
    std::string text;
    r.string("gamma_s", text);
    if (text != "max") errors.push_back({r.path_of("gamma_s"), json(text).dump(), allowed});
    out.reset();
    return;
  }
  double x = 0.0;
  const std::size_t before = errors.size();
  r.number("gamma_s", x, "N s/m, or \"max\"");
  if (errors.size() == before) out = x;
}

Scene read_scene(const json& m, const std::string& preset, std::vector<FieldError>& errors) {
  Scene s;
  s.preset = preset;
  JsonObjectReader top(m, "", errors);
  top.unsigned_integer("seed", s.seed);
  {
    auto r = top.object("grains");
    r.integer("count", s.grains.count);
    r.number("diameter", s.grains.diameter, "m");
    r.number("diameter_spread", s.grains.diameter_spread, "m");
    r.number("density", s.grains.density, "kg/m^3");
    r.integer("layers", s.grains.layers);
    r.finish();
  }
  {
    auto r = top.object("channel");
    r.number("length", s.channel.length, "m");
    r.finish();
  }
  {
    auto r = top.object("bottom");
    r.choice("kind", s.bottom.kind);
    if (s.bottom.kind == BottomKind::glued_row || r.has("diameter"))
      r.number("diameter", s.bottom.diameter, "m");
    r.finish();
  }
  {
    auto r = top.object("drive");
    r.choice("kind", s.drive.kind);
    if (s.drive.kind != DriveKind::none || r.has("amplitude"))
      r.number("amplitude", s.drive.amplitude, "m");
    r.number("frequency", s.drive.frequency, "Hz; sets the averaging cycle even without drive");
    r.finish();
  }
  {
    auto r = top.object("contact");
    r.choice("law", s.contact.law);
    r.number("kn", s.contact.kn, "N/m");
    r.number("restitution", s.contact.restitution, "dimensionless");
    if (s.contact.law == ContactLawKind::hertz || r.has("youngs_modulus"))
      r.number("youngs_modulus", s.contact.youngs_modulus, "Pa");
    if (s.contact.law == ContactLawKind::hertz || r.has("poisson_ratio"))
      r.number("poisson_ratio", s.contact.poisson_ratio, "dimensionless");
    r.boolean("clip_normal", s.contact.clip_normal);
    r.choice("damping", s.contact.damping);
    r.finish();
  }
  {
    const json& fo = m.is_object() && m.contains("friction") ? m["friction"] : json();
    auto r = top.object("friction");
    r.number("mu", s.friction.mu, "dimensionless");
    r.number("mu_wall", s.friction.mu_wall, "dimensionless");
    read_gamma_s(r, s.friction.gamma_s, errors, fo);
    if (r.has("model")) r.choice("model", s.friction.model);
    r.optional_number("kt_over_kn", s.friction.kt_over_kn, "k_t / k_n, dimensionless");
    r.optional_number("beta0", s.friction.beta0, "tangential restitution of a sticking impact");
    r.optional_number("gamma_t", s.friction.gamma_t, "N s/m");
    r.finish();
  }
  {
    auto r = top.object("rotation");
    r.boolean("enabled", s.rotation.enabled);
    r.finish();
  }
  {
    auto r = top.object("gravity");
    r.number("g", s.gravity.g, "m/s^2");
    r.finish();
  }
  {
    auto r = top.object("integrator");
    r.choice("kind", s.integrator.kind);
    const json& io = m.is_object() && m.contains("integrator") ? m["integrator"] : json();
    if (io.is_object() && io.contains("steps_per_contact") && io["steps_per_contact"].is_string()) {
      std::string text;
      r.string("steps_per_contact", text);
      if (text == "auto")
        s.integrator.auto_steps = true;
      else
        errors.push_back({r.path_of("steps_per_contact"), json(text).dump(),
                          "\"auto\" or a number of steps per contact duration t_c"});
    } else {
      r.optional_number("steps_per_contact", s.integrator.steps_per_contact,
                        "steps per contact duration t_c, or \"auto\"");
    }
    r.optional_number("dt", s.integrator.dt, "s");
    const bool per_contact = s.integrator.steps_per_contact || s.integrator.auto_steps;
    if (per_contact && s.integrator.dt)
      errors.push_back({r.path_of("dt"), json(*s.integrator.dt).dump(),
                        "either integrator.dt or integrator.steps_per_contact, not both"});
    if (!per_contact && !s.integrator.dt && r.has("kind"))
      errors.push_back({r.path_of("steps_per_contact"), "missing",
                        "integrator.steps_per_contact (dt = t_c / it) or integrator.dt (s)"});
    r.finish();
  }
  {
    auto r = top.object("run");
    r.integer("transient_cycles", s.run.transient_cycles);
    r.integer("measured_cycles", s.run.measured_cycles);
    r.integer("samples_per_cycle", s.run.samples_per_cycle);
    r.number("max_steps", s.run.max_steps, "steps");
    if (r.has("stop_when_solid")) r.boolean("stop_when_solid", s.run.stop_when_solid);
    if (r.has("solid_displacement"))
      r.number("solid_displacement", s.run.solid_displacement, "fraction of A0");
    if (r.has("target_sigma")) {
      double t = 0;
      r.number("target_sigma", t, "relative standard error");
      s.run.target_sigma = t;
    }
    r.finish();
  }
  {
    auto r = top.object("settle");
    r.number("max_time", s.settle.max_time, "s");
    r.number("kinetic_tolerance", s.settle.kinetic_tolerance, "fraction of m g d per grain");
    r.finish();
  }
  {
    auto r = top.object("watchdog");
    r.number("max_overlap", s.watchdog.max_overlap, "fraction of the smaller radius");
    r.number("energy_growth", s.watchdog.energy_growth, "in units of N m g d");
    r.number("speed_factor", s.watchdog.speed_factor, "in units of A0 w + sqrt(g d)");
    r.finish();
  }
  if (top.has("output")) {
    auto r = top.object("output");
    if (r.has("snapshots")) {
      auto q = r.object("snapshots");
      SnapshotSpec sp;
      if (q.has("every_cycles")) q.integer("every_cycles", sp.every_cycles);
      if (q.has("phases")) q.number_list("phases", sp.phases, "fractions of a period, 0 to < 1");
      if (q.has("frame")) q.choice("frame", sp.frame);
      q.finish();
      s.output.snapshots = sp;
    }
    r.finish();
  }
  top.finish();
  fill_spring_defaults(s);
  return s;
}

}  // namespace

Scene parse_scene_fields(const json& user) {
  if (!user.is_object())
    throw InvalidInput({{"", JsonObjectReader::describe(user), "a JSON object"}});
  std::string preset = "ristow1997";
  if (user.contains("preset")) {
    if (!user["preset"].is_string())
      throw InvalidInput({{"preset", JsonObjectReader::describe(user["preset"]), "a string"}});
    preset = user["preset"].get<std::string>();
  }
  json merged = preset_json(preset);
  json overrides = user;
  overrides.erase("preset");
  std::string accuracy;
  if (overrides.contains("accuracy")) {  // over the scene preset, under the user's fields
    if (!overrides["accuracy"].is_string())
      throw InvalidInput({{"accuracy", JsonObjectReader::describe(overrides["accuracy"]),
                           accuracy_preset_choices() + " (granlab presets)"}});
    accuracy = overrides["accuracy"].get<std::string>();
    merged.merge_patch(patch_for(accuracy_preset(accuracy), overrides));
    overrides.erase("accuracy");
  }
  drop_replaced_alternative(merged, overrides);
  merged.merge_patch(overrides);

  std::vector<FieldError> errors;
  Scene scene = read_scene(merged, preset, errors);
  scene.accuracy = accuracy;
  if (!errors.empty()) throw InvalidInput(std::move(errors));
  validate_scene(scene, errors);
  if (!errors.empty()) throw InvalidInput(std::move(errors));
  return scene;
}

json parse_json_text(std::string_view text) {
  try {
    return parse_json_bounded(text);
  } catch (const JsonTooDeep& e) {
    throw InvalidInput({{"", e.found(), JsonTooDeep::allowed()}});
  } catch (const json::exception& e) {  // syntax errors, and numbers beyond double's range
    throw InvalidInput({{"", "text that is not JSON", std::string("valid JSON (") + e.what() + ")"}});
  }
}

json scene_to_json(const Scene& s) {
  json j;
  if (!s.accuracy.empty()) j["accuracy"] = s.accuracy;
  j["seed"] = s.seed;
  j["grains"] = {{"count", s.grains.count},
                 {"diameter", s.grains.diameter},
                 {"diameter_spread", s.grains.diameter_spread},
                 {"density", s.grains.density},
                 {"layers", s.grains.layers}};
  j["channel"] = {{"length", s.channel.length}};
  j["bottom"] = {{"kind", to_string(s.bottom.kind)}};
  if (s.bottom.kind == BottomKind::glued_row) j["bottom"]["diameter"] = s.bottom.diameter;
  j["drive"] = {{"kind", to_string(s.drive.kind)},
                {"amplitude", s.drive.kind == DriveKind::none ? 0.0 : s.drive.amplitude},
                {"frequency", s.drive.frequency}};
  j["contact"] = {{"law", to_string(s.contact.law)},
                  {"kn", s.contact.kn},
                  {"restitution", s.contact.restitution},
                  {"clip_normal", s.contact.clip_normal},
                  {"damping", to_string(s.contact.damping)}};
  // Hertz's constants only with that law: every scene hashed before the law existed keeps
  // its text and hash (and its stored runs); the linear law never reads them.
  if (s.contact.law == ContactLawKind::hertz) {
    j["contact"]["youngs_modulus"] = s.contact.youngs_modulus;
    j["contact"]["poisson_ratio"] = s.contact.poisson_ratio;
  }
  j["friction"] = {{"mu", s.friction.mu}, {"mu_wall", s.friction.mu_wall}};
  if (s.friction.gamma_s)
    j["friction"]["gamma_s"] = *s.friction.gamma_s;
  else if (s.friction.model != TangentialModel::spring)  // the spring has no gamma_s
    j["friction"]["gamma_s"] = "max";
  // The spring's fields only with the spring: every viscous scene keeps its text and hash.
  if (s.friction.model == TangentialModel::spring) {
    j["friction"]["model"] = to_string(s.friction.model);
    if (s.friction.kt_over_kn) j["friction"]["kt_over_kn"] = *s.friction.kt_over_kn;
    if (s.friction.beta0) j["friction"]["beta0"] = *s.friction.beta0;
    if (s.friction.gamma_t) j["friction"]["gamma_t"] = *s.friction.gamma_t;
  }
  j["rotation"] = {{"enabled", s.rotation.enabled}};
  j["gravity"] = {{"g", s.gravity.g}};
  j["integrator"] = {{"kind", to_string(s.integrator.kind)}};
  if (s.integrator.auto_steps) j["integrator"]["steps_per_contact"] = "auto";
  if (s.integrator.steps_per_contact)
    j["integrator"]["steps_per_contact"] = *s.integrator.steps_per_contact;
  if (s.integrator.dt) j["integrator"]["dt"] = *s.integrator.dt;
  j["run"] = {{"transient_cycles", s.run.transient_cycles},
              {"measured_cycles", s.run.measured_cycles},
              {"samples_per_cycle", s.run.samples_per_cycle},
              {"max_steps", s.run.max_steps}};
  // Written only when on, so that every scene hashed before the early stop existed keeps
  // its hash (and its cached runs).
  if (s.run.stop_when_solid) {
    j["run"]["stop_when_solid"] = true;
    j["run"]["solid_displacement"] = s.run.solid_displacement;
  }
  if (s.run.target_sigma) j["run"]["target_sigma"] = *s.run.target_sigma;
  j["settle"] = {{"max_time", s.settle.max_time},
                 {"kinetic_tolerance", s.settle.kinetic_tolerance}};
  j["watchdog"] = {{"max_overlap", s.watchdog.max_overlap},
                   {"energy_growth", s.watchdog.energy_growth},
                   {"speed_factor", s.watchdog.speed_factor}};
  if (s.output.snapshots) {  // only when on: scenes without snapshots keep their hash
    const SnapshotSpec& sp = *s.output.snapshots;
    j["output"]["snapshots"] = {
        {"every_cycles", sp.every_cycles}, {"phases", sp.phases}, {"frame", to_string(sp.frame)}};
  }
  return j;
}

}  // namespace granlab
