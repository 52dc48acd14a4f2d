#pragma once
/// \file config.hpp
/// The resolved configuration of a run: every key of the case file with its
/// default filled in. SI units throughout. Parsed and validated by
/// loadConfig(); documented key by key in docs/input-reference.md.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace icedem {

/// Bad input: carries the key path, the offending value and what was expected.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, std::string value, std::string expected)
      : std::runtime_error(key + " = " + value + ": " + expected),
        m_key(std::move(key)),
        m_value(std::move(value)),
        m_expected(std::move(expected)) {}
  const std::string& key() const { return m_key; }
  const std::string& value() const { return m_value; }
  const std::string& expected() const { return m_expected; }

 private:
  std::string m_key, m_value, m_expected;
};

enum class FailureModel { MohrCoulomb, Hybrid };
enum class BackendKind { Cpu, Cuda };

/// The case-file spelling of a failure model: "hybrid" | "mohr_coulomb".
const char* modelName(FailureModel m);
/// The case-file spelling of a backend: "cpu" | "cuda".
const char* backendName(BackendKind b);

struct CaseConfig {
  std::string name = "unnamed";  ///< case.name
  std::string description;       ///< case.description
};

struct IceConfig {
  double length = 20.0;           ///< ice.length L [m], along x (drift)
  double width = 10.0;            ///< ice.width W [m], along y
  double thickness = 0.18;        ///< ice.thickness H [m]
  double diameter = 0.0448;       ///< ice.element_diameter D [m]
  double density = 920.0;         ///< ice.density [kg/m^3]
  double youngs_modulus = 0.0;    ///< ice.youngs_modulus E [Pa]; 0: from normal_stiffness (eq. 6)
  double normal_stiffness = 0.0;  ///< ice.normal_stiffness kn [N/m]; 0: from E
  double shear_stiffness_ratio = 0.1;   ///< ice.shear_stiffness_ratio alpha = Ks/Kn
  double shear_damping_ratio = 0.1;     ///< ice.shear_damping_ratio beta = Cs/Cn
  double poisson_ratio = 0.33;          ///< ice.poisson_ratio nu (eq. 4)
  double restitution = 0.3;             ///< ice.restitution e, measured (physics.md §3)
  double friction = 0.2;                ///< ice.friction mu between elements
  double speed = 0.2;                   ///< ice.speed V [m/s], far-field drift along +x
  double ramp_time = 1.0;               ///< ice.ramp_time [s], linear ramp of V from rest
  double current_speed = -1.0;          ///< ice.current_speed uw [m/s]; < 0: follows V(t)
  int boundary_rows = 3;                ///< ice.boundary_rows on x-, y+, y-
  int layers = 0;                       ///< ice.layers; 0: the count nearest H / (D sqrt(2/3))
  double compressive_strength = 2.3e6;  ///< ice.compressive_strength [Pa] (reported, ISO 19906)
  // Endless ice (physics.md §10).
  bool feed = false;               ///< ice.feed: fed at x- and cleared downstream
  double clear_downstream = -1.0;  ///< ice.clear_downstream [m] past the pile axis; < 0: 2 Dp
  int clear_fragment_size = 10;    ///< ice.clear_fragment_size: smaller fragments are cleared
  double clear_fragment_distance =
      -1.0;  ///< ice.clear_fragment_distance [m] from the axis; < 0: Dp
};

struct BondConfig {
  FailureModel model = FailureModel::Hybrid;  ///< bond.model "hybrid" | "mohr_coulomb"
  double radius_multiplier = 1.0;             ///< bond.radius_multiplier lambda (Rb = lambda r)
  double tensile_strength = 0.5e6;            ///< bond.tensile_strength sigma_t [Pa]
  double cohesion = 0.5e6;                    ///< bond.cohesion c [Pa]
  double friction = 0.2;                      ///< bond.friction mu_b = tan(phi)
  double gic = 0.0;                  ///< bond.gic GIc [J/m^2] (hybrid); 0: 3x the snap-back bound
  double giic = 0.0;                 ///< bond.giic GIIc [J/m^2] (hybrid); 0: 3x the snap-back bound
  double bk_exponent = 1.75;         ///< bond.bk_exponent eta (eq. 18)
  double damping_ratio = 0.05;       ///< bond.damping_ratio of the bond dashpots (physics.md §4)
  double min_softening_ratio = 1.5;  ///< bond.min_softening_ratio, floor on delta_f / delta_0
};

struct WaterConfig {
  double density = 1035.0;    ///< water.density [kg/m^3]
  double gravity = 9.81;      ///< water.gravity [m/s^2]
  double drag = 0.05;         ///< water.drag_coefficient Cd
  double drag_moment = 0.05;  ///< water.drag_moment_coefficient Cd_M
  double level = 0.0;         ///< water.level [m]
};

struct PileConfig {
  double diameter = 1.0;       ///< pile.diameter Dp [m]
  double gap = -1.0;           ///< pile.gap [m] between x+ edge and pile surface; < 0: one D
  double y = -1.0;             ///< pile.y [m] axis position; < 0: centred on the sheet
  bool fixed = true;           ///< pile.fixed: rigid and immobile
  double mass = 0.0;           ///< pile.mass mp [kg]
  double stiffness = 0.0;      ///< pile.stiffness k [N/m]
  double damping_ratio = 0.0;  ///< pile.damping_ratio zeta
  double natural_frequency_hz =
      0.0;                     ///< pile.natural_frequency_hz, checked against k, m; 0: not stated
  double inertia = 0.0;        ///< pile.inertia Iz [kg m^2]; 0: mp Rp^2 / 2
  double rot_stiffness = 0.0;  ///< pile.rotational_stiffness [N m/rad]; 0: same f_n as translation
  double rot_damping_ratio = -1.0;  ///< pile.rotational_damping_ratio; < 0: same as translation
  double friction = 0.15;           ///< pile.friction mu_p ice-structure
  double restitution = 0.3;         ///< pile.restitution for the ice-pile contact
};

struct TimeConfig {
  double end_time = 1.0;          ///< time.end_time [s]
  double dt = 0.0;                ///< time.dt [s]; 0: the damped stability bound x safety
  double gamma = 0.1;             ///< time.gamma (eq. 4), reported only
  double stability_safety = 0.8;  ///< time.stability_safety x the damped critical step
};

struct NeighborConfig {
  double skin = 0.2;              ///< neighbor.skin, fraction of D
  int rebalance_interval = 2000;  ///< neighbor.rebalance_interval [steps]; 0: never
  bool adaptive_skin = true;      ///< neighbor.adaptive_skin: larger allowance for fast debris
};

struct OutputConfig {
  double history_interval = 0.005;  ///< output.history_interval [s] (200 Hz)
  double snapshot_interval = 0.0;   ///< output.snapshot_interval [s]; 0: none
  int64_t checkpoint_steps = 0;     ///< output.checkpoint_steps; 0: none by steps
  double checkpoint_minutes = 0.0;  ///< output.checkpoint_minutes [wall min]; 0: none
  int checkpoint_keep = 2;          ///< output.checkpoint_keep
  bool checkpoint_at_end = true;    ///< output.checkpoint_at_end: a last one when the run ends
  double progress_seconds = 10.0;   ///< output.progress_seconds [wall s] between progress lines
};

struct RunConfig {
  BackendKind backend = BackendKind::Cpu;  ///< run.backend "cpu" | "cuda"
  bool cuda_aware_mpi = false;       ///< run.cuda_aware_mpi: ghost refresh from device buffers
  double max_speed_factor = 1000.0;  ///< run.max_speed_factor: guard, x ice.speed
  double max_speed_floor = -1.0;     ///< run.max_speed_floor [m/s]; < 0: 0.4 sqrt(E / rho)
};

struct Config {
  CaseConfig case_;
  IceConfig ice;
  BondConfig bond;
  WaterConfig water;
  PileConfig pile;
  TimeConfig time;
  NeighborConfig neighbor;
  OutputConfig output;
  RunConfig run;
};

/// Reads a case file, applies `section.key=value` overrides, fills defaults
/// and validates. Throws ConfigError naming the key, the value and the fix.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same from TOML text (tests, checkpoints).
Config parseConfig(const std::string& toml_text, const std::vector<std::string>& overrides = {},
                   const std::string& origin = "<string>");

/// The resolved configuration as TOML text: every key, defaults filled in.
/// parseConfig(toTomlString(c)) == c.
std::string toTomlString(const Config& c);

/// Every key with its unit, default and meaning, as TOML with comments
/// (`icedem config --defaults`).
std::string defaultsDocumented();

}  // namespace icedem
