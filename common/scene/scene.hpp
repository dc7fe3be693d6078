// The scene: a plain, serialisable description of one simulation, in SI units.
// It holds what the user asked for; what the engine derives from it (dt, damping
// coefficients, kernel) lives in engine/run_parameters.hpp. Values come from a preset
// (scene_presets.cpp, docs/model.md#parameters) merged with the user's overrides: scene_json.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/enum_names.hpp"

namespace granlab {

enum class DriveKind { horizontal, vertical, none };
enum class BottomKind { glued_row, flat, none };
enum class IntegratorKind { gear5, verlet };
// linear: the paper's spring-dashpot; hertz: F ~ delta^{3/2} with a Tsuji dashpot.
enum class ContactLawKind { linear, hertz };
// per_pair: gamma_n from e_n for each pair's own effective mass (docs/model.md#normal-damping);
// mean_pair: one gamma_n for all contacts, from two mean grains (what LAMMPS does).
enum class DampingModel { per_pair, mean_pair };

struct GrainsSpec {
  int count{};
  double diameter{};         // mean diameter, m
  double diameter_spread{};  // half-width of the uniform distribution, m
  double density{};           // kg/m^3
  int layers{};                    // initial layers before settling
};

struct ChannelSpec {
  double length{};  // periodic length, m
};

struct BottomSpec {
  BottomKind kind{};
  double diameter{};  // glued spheres, m (only for glued_row)
};

struct DriveSpec {
  DriveKind kind{};
  double amplitude{};  // A0, m
  double frequency{};  // f, Hz; also the averaging cycle when kind is none
};

struct ContactSpec {
  ContactLawKind law{};
  double kn{};           // N/m (linear)
  double restitution{};  // e_n
  double youngs_modulus{};  // E, Pa (hertz)
  double poisson_ratio{};   // nu (hertz)
  bool clip_normal{};   // F_n >= 0
  DampingModel damping{};
};

// viscous: the paper's eq. 2, a dashpot capped by Coulomb, no memory; spring: Cundall-Strack,
// a spring and a dashpot on each contact's tangential displacement, capped by Coulomb
// (engine/tangential_spring.hpp, docs/model.md#tangential-spring).
enum class TangentialModel { viscous, spring };

// Foerster, Louge, Chang & Allia, Phys. Fluids 6 (1994) 1108, glass spheres: the tangential
// restitution of a sticking impact (their e = 0.97, mu = 0.092, beta0 = 0.44 +- 0.07). The
// spring's default when neither friction.beta0 nor friction.gamma_t is given.
inline constexpr double kGlassBeta0 = 0.44;

struct FrictionSpec {
  double mu{};       // grain-grain Coulomb coefficient
  double mu_wall{};  // grain-bottom
  // Tangential viscous coefficient, N s/m. Empty: the largest stable value for the integrator.
  // The viscous law's only (the spring has its own dashpot, gamma_t).
  std::optional<double> gamma_s;
  TangentialModel model{TangentialModel::viscous};
  // The spring's settings, set only with model spring (scene_json.cpp fills the defaults):
  // k_t / k_n (linear law; hertz takes Mindlin's from E and nu), and its dashpot as the
  // tangential restitution beta0 of a sticking impact or as gamma_t in N s/m (one of the two).
  std::optional<double> kt_over_kn;
  std::optional<double> beta0;
  std::optional<double> gamma_t;
};

struct RotationSpec {
  bool enabled{};
};

struct GravitySpec {
  double g{};  // m/s^2, along -y
};

struct IntegratorSpec {
  IntegratorKind kind{};
  // Exactly one rule: "auto" (the largest dt that reproduces the contact law, see
  // engine/dt_calibration.hpp), dt = t_c / steps_per_contact, or dt in seconds.
  bool auto_steps{};
  std::optional<double> steps_per_contact;
  std::optional<double> dt;
};

struct RunSpec {
  int transient_cycles{};
  int measured_cycles{};
  int samples_per_cycle{};
  double max_steps{};  // refuse scenes that would run longer than this
  // End a run early once a whole cycle showed no relative motion: no grain's net
  // displacement over it above solid_displacement x A0 (engine_run.cpp, SolidWatch).
  bool stop_when_solid{};
  double solid_displacement{1e-3};
  // Sequential estimation: end the measurement once E_kin's and T_gran's standard errors are
  // both at most this fraction of their means, after kMinConvergedCycles measured cycles at
  // least (engine_run.cpp, ConvergenceWatch); measured_cycles is then the most. Unset: every
  // run measures measured_cycles.
  std::optional<double> target_sigma;
};

struct SettleSpec {
  double max_time{};  // s of settling before giving up
  // Settled when the mean kinetic energy per grain is below this fraction of m g d.
  double kinetic_tolerance{};
};

struct WatchdogSpec {
  double max_overlap{};     // fraction of the smaller radius of a pair
  double energy_growth{};  // undriven runs: allowed rise of total energy, in units of N m g d
  double speed_factor{};  // max speed, in units of A0 w + sqrt(g d)
};

// Particle snapshots (docs/scene.md#output): frames at these phases of every N-th cycle of
// the drive, each at the first sample at or after its phase, in the container's frame or the
// lab's. Off unless given: a scene without it keeps its hash.
enum class SnapshotFrameKind { container, lab };
struct SnapshotSpec {
  int every_cycles{1};
  std::vector<double> phases{0.0};  // fractions of a period, in [0, 1)
  SnapshotFrameKind frame{SnapshotFrameKind::container};
};
// What one run may store (scene validation refuses more, naming output.snapshots): frames,
// and grains times frames (~82 bytes a grain in a frame: 4·10⁶ are ~330 MB).
inline constexpr long long kMaxSnapshotFrames = 10000;
inline constexpr long long kMaxSnapshotGrainFrames = 4000000;
struct OutputSpec {
  std::optional<SnapshotSpec> snapshots;
};

struct Scene {
  std::string preset{};
  std::string accuracy{};  // the accuracy preset named, "" for none (accuracy_presets.hpp)
  std::uint64_t seed{};
  GrainsSpec grains;
  ChannelSpec channel;
  BottomSpec bottom;
  DriveSpec drive;
  ContactSpec contact;
  FrictionSpec friction;
  RotationSpec rotation;
  GravitySpec gravity;
  IntegratorSpec integrator;
  RunSpec run;
  SettleSpec settle;
  WatchdogSpec watchdog;
  OutputSpec output;
};

// The spellings of the scene's choices (enum_names.hpp): parsing, canonical text and errors.
template <>
struct EnumNames<DriveKind> {
  static constexpr std::array table{std::pair{DriveKind::horizontal, "horizontal"},
                                    std::pair{DriveKind::vertical, "vertical"},
                                    std::pair{DriveKind::none, "none"}};
};
template <>
struct EnumNames<SnapshotFrameKind> {
  static constexpr std::array table{std::pair{SnapshotFrameKind::container, "container"},
                                    std::pair{SnapshotFrameKind::lab, "lab"}};
};
template <>
struct EnumNames<BottomKind> {
  static constexpr std::array table{std::pair{BottomKind::glued_row, "glued_row"},
                                    std::pair{BottomKind::flat, "flat"},
                                    std::pair{BottomKind::none, "none"}};
};
template <>
struct EnumNames<IntegratorKind> {
  static constexpr std::array table{std::pair{IntegratorKind::gear5, "gear5"},
                                    std::pair{IntegratorKind::verlet, "verlet"}};
};
template <>
struct EnumNames<ContactLawKind> {
  static constexpr std::array table{std::pair{ContactLawKind::linear, "linear"},
                                    std::pair{ContactLawKind::hertz, "hertz"}};
};
template <>
struct EnumNames<TangentialModel> {
  static constexpr std::array table{std::pair{TangentialModel::viscous, "viscous"},
                                    std::pair{TangentialModel::spring, "spring"}};
};
template <>
struct EnumNames<DampingModel> {
  static constexpr std::array table{std::pair{DampingModel::per_pair, "per_pair"},
                                    std::pair{DampingModel::mean_pair, "mean_pair"}};
};

}  // namespace granlab
