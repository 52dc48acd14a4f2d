/// \file config.cpp
/// Case file parsing and validation (toml11 3.7), `--set` overrides, the
/// resolved configuration as TOML and the documented defaults. One table of
/// key descriptors drives all four, so a key cannot be parsed but not
/// written, or written but not documented.
#include "icedem/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <toml.hpp>
#include <type_traits>
#include <variant>

#include "icedem/number_text.hpp"

namespace icedem {
namespace {

/// The field a key binds, as a pointer of the field's own type: a key's
/// kind is its field's type, so the compiler checks the binding (no type
/// column to disagree with the field).
using FieldPtr =
    std::variant<double*, int*, std::int64_t*, bool*, std::string*, FailureModel*, BackendKind*>;

/// The kinds of FieldPtr, in its order (kindOf).
enum class Kind { Real, Int, Int64, Bool, String, Model, Backend };

/// Range rules for numbers.
enum class Rule {
  Any,       ///< every finite value (sentinels below zero are allowed)
  Positive,  ///< > 0
  NonNeg,    ///< >= 0
  Unit01,    ///< 0 < x <= 1 (restitution)
  Poisson,   ///< 0 <= x < 0.5
  AtLeast1,  ///< >= 1 (integers)
  NonEmpty,  ///< strings: not empty
};

struct KeyDesc {
  const char* section;
  const char* key;
  Rule rule;
  const char* noun;     ///< "a length", used in error messages
  const char* unit;     ///< SI unit symbol, "" for dimensionless
  const char* meaning;  ///< one line, for the documented defaults
  const char* source;   ///< source or reason of the default
  FieldPtr (*field)(Config&);
};

#define ICEDEM_FIELD(expr) [](Config& c) -> FieldPtr { return &(c.expr); }

// clang-format off
const KeyDesc kKeys[] = {
  // [case]
  {"case", "name", Rule::NonEmpty, "a name", "",
   "case name, written into the outputs", "label only", ICEDEM_FIELD(case_.name)},
  {"case", "description", Rule::Any, "a text", "",
   "free text describing the case", "label only", ICEDEM_FIELD(case_.description)},
  // [ice]
  {"ice", "length", Rule::Positive, "a length", "m",
   "sheet length L along x (the drift direction); needs L >= V t_end + 2 Dp",
   "Bohai JZ9-3, paper Table 1 (physics.md 8)", ICEDEM_FIELD(ice.length)},
  {"ice", "width", Rule::Positive, "a length", "m",
   "sheet width W along y", "Bohai JZ9-3, paper Table 1 (physics.md 8)", ICEDEM_FIELD(ice.width)},
  {"ice", "thickness", Rule::Positive, "a length", "m",
   "ice thickness H (number of HCP layers follows from H and D)",
   "Bohai JZ9-3, paper Table 1 (physics.md 8)", ICEDEM_FIELD(ice.thickness)},
  {"ice", "element_diameter", Rule::Positive, "a length", "m",
   "diameter D of the equal spherical elements (HCP lattice spacing)",
   "Bohai JZ9-3, paper Table 1 (physics.md 1)", ICEDEM_FIELD(ice.diameter)},
  {"ice", "density", Rule::Positive, "a density", "kg/m^3",
   "sea ice density", "paper, physics.md 6", ICEDEM_FIELD(ice.density)},
  {"ice", "youngs_modulus", Rule::NonNeg, "a modulus", "Pa",
   "sea ice Young's modulus E; 0: derived from normal_stiffness, E = 2 kn / (pi r) (eq. 6). "
   "Give exactly one of youngs_modulus and normal_stiffness",
   "no default: the case gives E or kn (physics.md 2)", ICEDEM_FIELD(ice.youngs_modulus)},
  {"ice", "normal_stiffness", Rule::NonNeg, "a stiffness", "N/m",
   "element contact normal stiffness kn; 0: derived from youngs_modulus, kn = pi E r / 2 (eq. 6)",
   "no default: the case gives E or kn; Bohai 1.72e7 N/m (Table 1)",
   ICEDEM_FIELD(ice.normal_stiffness)},
  {"ice", "shear_stiffness_ratio", Rule::Positive, "a ratio", "",
   "alpha = Ks / Kn for contacts (and so ks_b / kn_b for bonds)",
   "Long et al., physics.md 3; Bohai ks / kn = 1.72e6 / 1.72e7 (Table 1)",
   ICEDEM_FIELD(ice.shear_stiffness_ratio)},
  {"ice", "shear_damping_ratio", Rule::NonNeg, "a ratio", "",
   "beta = Cs / Cn for contacts and bonds", "Long et al., physics.md 3",
   ICEDEM_FIELD(ice.shear_damping_ratio)},
  {"ice", "poisson_ratio", Rule::Poisson, "a Poisson ratio", "",
   "nu of sea ice, used by the time step (eq. 4)", "not in the paper: physics.md 2",
   ICEDEM_FIELD(ice.poisson_ratio)},
  {"ice", "restitution", Rule::Unit01, "a restitution coefficient", "",
   "restitution e that a normal impact of two elements measures (compression-only contact); "
   "gives the contact's damping ratio zeta_n",
   "not in the paper: physics.md 3", ICEDEM_FIELD(ice.restitution)},
  {"ice", "friction", Rule::NonNeg, "a friction coefficient", "",
   "Coulomb friction mu between elements (eq. 8)", "not in the paper: physics.md 3",
   ICEDEM_FIELD(ice.friction)},
  {"ice", "speed", Rule::Positive, "a speed", "m/s",
   "far-field ice drift speed V along +x, prescribed on the boundary rows",
   "Bohai JZ9-3, paper Table 1 (physics.md 8)", ICEDEM_FIELD(ice.speed)},
  {"ice", "ramp_time", Rule::NonNeg, "a duration", "s",
   "linear ramp of V from rest; 0: V from the start", "not in the paper: physics.md 7",
   ICEDEM_FIELD(ice.ramp_time)},
  {"ice", "current_speed", Rule::Any, "a speed", "m/s",
   "water current uw along x seen by the drag; < 0: follows the ice speed V(t)",
   "physics.md 6", ICEDEM_FIELD(ice.current_speed)},
  {"ice", "boundary_rows", Rule::AtLeast1, "a number of rows", "",
   "rows of boundary elements on the x-, y+ and y- sides", "not in the paper: physics.md 7",
   ICEDEM_FIELD(ice.boundary_rows)},
  {"ice", "layers", Rule::NonNeg, "a number of layers", "",
   "HCP layers of the sheet; 0: the count whose lattice thickness layers D sqrt(2/3) is nearest "
   "H (icedem info reports the thickness the sheet has)",
   "physics.md 1", ICEDEM_FIELD(ice.layers)},
  {"ice", "compressive_strength", Rule::Positive, "a strength", "Pa",
   "uniaxial compressive strength, reported for comparison with ISO 19906 (not used by the laws)",
   "Bohai JZ9-3, paper Table 1", ICEDEM_FIELD(ice.compressive_strength)},
  {"ice", "feed", Rule::Any, "a boolean", "",
   "endless ice: new rows of intact ice are fed behind the driven x- rows and elements far "
   "downstream are cleared, so the domain stays the same size (physics.md 10)",
   "not in the paper: physics.md 10", ICEDEM_FIELD(ice.feed)},
  {"ice", "clear_downstream", Rule::Any, "a distance", "m",
   "ice.feed: elements farther than this past the pile axis (x) are removed; < 0: 2 Dp",
   "not in the paper: physics.md 10", ICEDEM_FIELD(ice.clear_downstream)},
  {"ice", "clear_fragment_size", Rule::AtLeast1, "a number of elements", "",
   "ice.feed: fragments of fewer bonded elements past the pile axis and beyond "
   "ice.clear_fragment_distance are removed",
   "not in the paper: physics.md 10", ICEDEM_FIELD(ice.clear_fragment_size)},
  {"ice", "clear_fragment_distance", Rule::Any, "a distance", "m",
   "ice.feed: distance from the pile axis beyond which small fragments are removed; < 0: Dp",
   "not in the paper: physics.md 10", ICEDEM_FIELD(ice.clear_fragment_distance)},
  // [bond]
  {"bond", "model", Rule::Any, "a failure model", "",
   "bond failure model: \"hybrid\" (fracture energy, eqs. 14-18) or \"mohr_coulomb\" (eq. 13)",
   "the paper's proposed model, physics.md 5", ICEDEM_FIELD(bond.model)},
  {"bond", "radius_multiplier", Rule::Positive, "a ratio", "",
   "lambda: bond disc radius Rb = lambda r", "Potyondy & Cundall, physics.md 4",
   ICEDEM_FIELD(bond.radius_multiplier)},
  {"bond", "tensile_strength", Rule::Positive, "a strength", "Pa",
   "bond tensile strength sigma_t", "Bohai JZ9-3, paper Table 1 (physics.md 5.1)",
   ICEDEM_FIELD(bond.tensile_strength)},
  {"bond", "cohesion", Rule::Positive, "a strength", "Pa",
   "bond cohesion c, shear strength tau_s = c + mu_b sigma_c",
   "Bohai JZ9-3, paper Table 1 (physics.md 5.1)", ICEDEM_FIELD(bond.cohesion)},
  {"bond", "friction", Rule::NonNeg, "a friction coefficient", "",
   "bond internal friction mu_b = tan(phi)", "Bohai JZ9-3, paper Table 1 (physics.md 5.1)",
   ICEDEM_FIELD(bond.friction)},
  {"bond", "gic", Rule::NonNeg, "a fracture energy", "J/m^2",
   "mode I critical energy GIc (hybrid); 0: 3x the snap-back bound sigma_t^2 / (2 kn_b), "
   "i.e. delta_f = 3 delta_0; an explicit value must exceed the bound",
   "not in the paper: physics.md 5.2", ICEDEM_FIELD(bond.gic)},
  {"bond", "giic", Rule::NonNeg, "a fracture energy", "J/m^2",
   "mode II critical energy GIIc (hybrid); 0: 3x the snap-back bound c^2 / (2 ks_b); "
   "an explicit value must exceed the bound",
   "not in the paper: physics.md 5.2", ICEDEM_FIELD(bond.giic)},
  {"bond", "bk_exponent", Rule::Positive, "an exponent", "",
   "Benzeggagh-Kenane exponent eta of the mixed-mode energy (eq. 18)", "paper eq. 18",
   ICEDEM_FIELD(bond.bk_exponent)},
  {"bond", "damping_ratio", Rule::NonNeg, "a damping ratio", "",
   "bond dashpots as a fraction of the pair's critical damping 2 sqrt(m_ij Kn) (shear: times "
   "ice.shear_damping_ratio); independent of the contact restitution",
   "not in the paper: small material damping, physics.md 4", ICEDEM_FIELD(bond.damping_ratio)},
  {"bond", "min_softening_ratio", Rule::Positive, "a ratio", "",
   "hybrid: floor on delta_f / delta_0 at damage initiation (> 1), so every bond softens "
   "before it fails; the energy Gc applies wherever it gives more",
   "numerical safeguard: physics.md 5.2", ICEDEM_FIELD(bond.min_softening_ratio)},
  // [water]
  {"water", "density", Rule::Positive, "a density", "kg/m^3",
   "sea water density", "paper, physics.md 6", ICEDEM_FIELD(water.density)},
  {"water", "gravity", Rule::Positive, "an acceleration", "m/s^2",
   "gravitational acceleration g", "physics.md 6", ICEDEM_FIELD(water.gravity)},
  {"water", "drag_coefficient", Rule::NonNeg, "a drag coefficient", "",
   "Cd of the water drag on each element (eq. 2)", "paper Table 1 (physics.md 6)",
   ICEDEM_FIELD(water.drag)},
  {"water", "drag_moment_coefficient", Rule::NonNeg, "a drag coefficient", "",
   "Cd_M of the water drag moment on each element (eq. 2, with r^3)",
   "paper Table 1 (physics.md 6)", ICEDEM_FIELD(water.drag_moment)},
  {"water", "level", Rule::Any, "a height", "m",
   "water level z; the sheet floats at hydrostatic equilibrium about it", "physics.md 1",
   ICEDEM_FIELD(water.level)},
  // [pile]
  {"pile", "diameter", Rule::Positive, "a length", "m",
   "pile diameter Dp at the waterline", "Bohai leg not given: 1.0 m assumption, physics.md 8",
   ICEDEM_FIELD(pile.diameter)},
  {"pile", "gap", Rule::Any, "a length", "m",
   "gap between the sheet's x+ edge and the pile surface at t = 0; < 0: one element diameter",
   "not in the paper: physics.md 7", ICEDEM_FIELD(pile.gap)},
  {"pile", "y", Rule::Any, "a position", "m",
   "pile axis position in y; < 0: centred on the sheet", "not in the paper: physics.md 7",
   ICEDEM_FIELD(pile.y)},
  {"pile", "fixed", Rule::Any, "a boolean", "",
   "rigid, immobile pile; false: 3-DOF oscillator x, y, theta_z (eq. 3)",
   "Bohai leg: rigid and fixed, physics.md 8", ICEDEM_FIELD(pile.fixed)},
  {"pile", "mass", Rule::NonNeg, "a mass", "kg",
   "pile modal mass mp (required > 0 unless fixed)", "wind turbine 7.69e5 kg, paper Table 2",
   ICEDEM_FIELD(pile.mass)},
  {"pile", "stiffness", Rule::NonNeg, "a stiffness", "N/m",
   "pile stiffness k (required > 0 unless fixed)", "wind turbine 2.42e6 N/m, paper Table 2",
   ICEDEM_FIELD(pile.stiffness)},
  {"pile", "damping_ratio", Rule::NonNeg, "a damping ratio", "",
   "pile damping ratio zeta, c = 2 zeta sqrt(k mp)", "wind turbine 0.15, paper Table 2",
   ICEDEM_FIELD(pile.damping_ratio)},
  {"pile", "natural_frequency_hz", Rule::NonNeg, "a frequency", "Hz",
   "stated natural frequency, checked against sqrt(k/mp)/(2 pi) within 2 %; 0: not stated",
   "physics.md 8 (the paper's 1.77 \"Hz\" is 1.774 rad/s = 0.282 Hz)",
   ICEDEM_FIELD(pile.natural_frequency_hz)},
  {"pile", "inertia", Rule::NonNeg, "a moment of inertia", "kg m^2",
   "pile moment of inertia Iz about its axis; 0: mp Rp^2 / 2", "physics.md 8",
   ICEDEM_FIELD(pile.inertia)},
  {"pile", "rotational_stiffness", Rule::NonNeg, "a rotational stiffness", "N m/rad",
   "k_theta; 0: Iz k / mp (the translational natural frequency)", "physics.md 8",
   ICEDEM_FIELD(pile.rot_stiffness)},
  {"pile", "rotational_damping_ratio", Rule::Any, "a damping ratio", "",
   "damping ratio of the rotation; < 0: the translational damping_ratio", "physics.md 8",
   ICEDEM_FIELD(pile.rot_damping_ratio)},
  {"pile", "friction", Rule::NonNeg, "a friction coefficient", "",
   "ice-structure friction mu_p", "not in the paper: physics.md 8", ICEDEM_FIELD(pile.friction)},
  {"pile", "restitution", Rule::Unit01, "a restitution coefficient", "",
   "restitution of element-pile impacts (damping of the pile contact)",
   "not in the paper: the ice value, physics.md 3", ICEDEM_FIELD(pile.restitution)},
  // [time]
  {"time", "end_time", Rule::Positive, "a duration", "s",
   "simulated time", "a short run; cases set their own", ICEDEM_FIELD(time.end_time)},
  {"time", "dt", Rule::NonNeg, "a time step", "s",
   "time step; 0: time.stability_safety x the damped critical step (icedem info). Must not "
   "exceed that", "physics.md 2",
   ICEDEM_FIELD(time.dt)},
  {"time", "gamma", Rule::Positive, "a safety factor", "",
   "gamma of the Rayleigh time step (eq. 4), reported for reference only", "physics.md 2",
   ICEDEM_FIELD(time.gamma)},
  {"time", "stability_safety", Rule::Unit01, "a safety factor", "",
   "the step is this fraction of the damped critical step of the bonded lattice (and time.dt "
   "may not exceed it)",
   "covers pile contacts and crowded debris beyond the lattice's 12 pairs: physics.md 2",
   ICEDEM_FIELD(time.stability_safety)},
  // [neighbor]
  {"neighbor", "skin", Rule::Positive, "a fraction of D", "",
   "neighbour-list skin as a fraction of D (cutoff 2r + skin D)", "numerical choice",
   ICEDEM_FIELD(neighbor.skin)},
  {"neighbor", "rebalance_interval", Rule::NonNeg, "a number of steps", "",
   "steps between load rebalancing of the MPI domains; 0: never", "numerical choice",
   ICEDEM_FIELD(neighbor.rebalance_interval)},
  {"neighbor", "adaptive_skin", Rule::Any, "a boolean", "",
   "fast particles far from everything outside their neighbour list may move further than "
   "half the skin before a rebuild; results are the same either way, only the rebuilds fewer",
   "numerical choice", ICEDEM_FIELD(neighbor.adaptive_skin)},
  // [output]
  {"output", "history_interval", Rule::Positive, "an interval", "s",
   "time between history samples (force, pile motion, bond failures)",
   "200 Hz, physics.md 8", ICEDEM_FIELD(output.history_interval)},
  {"output", "snapshot_interval", Rule::NonNeg, "an interval", "s",
   "time between particle snapshots; 0: none", "snapshots are large: off by default",
   ICEDEM_FIELD(output.snapshot_interval)},
  {"output", "checkpoint_steps", Rule::NonNeg, "a number of steps", "",
   "steps between checkpoints; 0: none by steps", "off by default",
   ICEDEM_FIELD(output.checkpoint_steps)},
  {"output", "checkpoint_minutes", Rule::NonNeg, "a wall time", "min",
   "wall-clock minutes between checkpoints; 0: none by time", "off by default",
   ICEDEM_FIELD(output.checkpoint_minutes)},
  {"output", "checkpoint_keep", Rule::AtLeast1, "a number of checkpoints", "",
   "checkpoints kept on disk (older ones deleted)", "the newest and one spare",
   ICEDEM_FIELD(output.checkpoint_keep)},
  {"output", "checkpoint_at_end", Rule::Any, "a boolean", "",
   "a last checkpoint when a run that writes checkpoints reaches its end time (to extend it "
   "later with --end-time); false: none",
   "extending a run is common; the jobs/ templates turn it off",
   ICEDEM_FIELD(output.checkpoint_at_end)},
  {"output", "progress_seconds", Rule::Positive, "an interval", "s",
   "wall-clock seconds between progress lines", "convenience",
   ICEDEM_FIELD(output.progress_seconds)},
  // [run]
  {"run", "backend", Rule::Any, "a backend", "",
   "compute backend: \"cpu\" or \"cuda\"", "the CPU backend always exists",
   ICEDEM_FIELD(run.backend)},
  {"run", "cuda_aware_mpi", Rule::Any, "a boolean", "",
   "cuda backend: hand device buffers to MPI for the per-step ghost refresh (needs a "
   "CUDA-aware MPI); false: stage them through pinned host memory",
   "staging works with any MPI", ICEDEM_FIELD(run.cuda_aware_mpi)},
  {"run", "max_speed_factor", Rule::Positive, "a ratio", "",
   "guard: the run stops (exit 1) when an element moves faster than this times ice.speed (at "
   "least 0.01 m/s) and than run.max_speed_floor, or any state is not finite (a numerical "
   "instability)",
   "an instability grows without bound: physics.md 2.1",
   ICEDEM_FIELD(run.max_speed_factor)},
  {"run", "max_speed_floor", Rule::Any, "a speed", "m/s",
   "guard: the lowest speed limit, whatever ice.speed; negative: 0.4 sqrt(E / rho), the speed "
   "of an element released from a contact overlap of a quarter of its diameter; 0: none",
   "squeezed fragments reach tens of m/s at any drift speed: physics.md 2.1",
   ICEDEM_FIELD(run.max_speed_floor)},
};
// clang-format on
#undef ICEDEM_FIELD

const char* const kSections[] = {"case", "ice",      "bond",   "water", "pile",
                                 "time", "neighbor", "output", "run"};

const char* const kSectionDoc[] = {
    "case: labels of the run",
    "ice: the level ice sheet and its elements (physics.md 1-3, 7)",
    "bond: parallel bonds and their failure (physics.md 4-5)",
    "water: buoyancy and drag (physics.md 6)",
    "pile: the structure (physics.md 8)",
    "time: integration (physics.md 2)",
    "neighbor: neighbour search and load balance (numerical)",
    "output: histories, snapshots, checkpoints (docs/output-format.md)",
    "run: execution",
};

using OrderedValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;

std::string fullKey(const KeyDesc& d) { return std::string(d.section) + "." + d.key; }

bool knownSection(const std::string& s) {
  for (const char* k : kSections)
    if (s == k) return true;
  return false;
}

const KeyDesc* findKey(const std::string& section, const std::string& key) {
  for (const KeyDesc& d : kKeys)
    if (section == d.section && key == d.key) return &d;
  return nullptr;
}

template <Kind k, class T>
constexpr bool kindIs =
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(k), FieldPtr>, T*>;
static_assert(kindIs<Kind::Real, double> && kindIs<Kind::Int, int> &&
                  kindIs<Kind::Int64, std::int64_t> && kindIs<Kind::Bool, bool> &&
                  kindIs<Kind::String, std::string> && kindIs<Kind::Model, FailureModel> &&
                  kindIs<Kind::Backend, BackendKind>,
              "Kind follows the order of FieldPtr");

/// The kind of a key: the type of the field it binds.
Kind kindOf(const KeyDesc& d) {
  static Config scratch;  // only the pointer's type is used
  return static_cast<Kind>(d.field(scratch).index());
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// "did you mean ...?" for an unknown key path (section may be unknown too).
std::string suggestKey(const std::string& section, const std::string& key) {
  const std::string full = section.empty() ? key : section + "." + key;
  std::size_t best = static_cast<std::size_t>(-1);
  std::string best_name;
  for (const KeyDesc& d : kKeys) {
    std::size_t s = levenshtein(full, fullKey(d));
    // The right key in the wrong section counts as one edit.
    s = std::min(s, levenshtein(key, d.key) + 1);
    if (s < best) {
      best = s;
      best_name = fullKey(d);
    }
  }
  const std::size_t limit = std::max<std::size_t>(3, key.size() / 3);
  std::string msg;
  if (best <= limit) msg = "did you mean " + best_name + "?";
  if (knownSection(section) && msg.empty()) {
    std::string list;
    for (const KeyDesc& d : kKeys)
      if (section == d.section) list += (list.empty() ? "" : ", ") + std::string(d.key);
    msg = "keys of [" + section + "]: " + list;
  } else if (msg.empty()) {
    msg = "see icedem config --defaults for every key";
  }
  return msg;
}

std::string suggestSection(const std::string& section) {
  std::size_t best = static_cast<std::size_t>(-1);
  std::string best_name;
  for (const char* s : kSections) {
    const std::size_t d = levenshtein(section, s);
    if (d < best) {
      best = d;
      best_name = s;
    }
  }
  std::string list;
  for (const char* s : kSections) list += (list.empty() ? "" : ", ") + std::string(s);
  std::string msg = "unknown section; ";
  if (best <= std::max<std::size_t>(2, section.size() / 3))
    msg += "did you mean [" + best_name + "]? ";
  return msg + "(sections: " + list + ")";
}

/// Shortest decimal that reads back as the same double, fixed notation for
/// moderate magnitudes and e-notation (1.72e7) otherwise: readable defaults
/// and error values. Always a TOML float (".0" added to integers).
std::string shortestDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  std::string s = shortestDecimal(v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

/// 17 significant digits: exact round trip (toTomlString).
std::string exactDouble(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string quoteString(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string oneLine(const std::string& s) {
  std::string out;
  bool space = false;
  for (const char ch : s) {
    if (ch == '\n' || ch == '\r' || ch == '\t' || ch == ' ') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

std::string typeName(toml::value_t t) {
  switch (t) {
    case toml::value_t::boolean:
      return "a boolean";
    case toml::value_t::integer:
      return "an integer";
    case toml::value_t::floating:
      return "a float";
    case toml::value_t::string:
      return "a string";
    case toml::value_t::array:
      return "an array";
    case toml::value_t::table:
      return "a table";
    case toml::value_t::empty:
      return "nothing";
    default:
      return "a date/time";
  }
}

/// Where a value came from: a file (with its line) or a --set override.
struct Origin {
  std::string where;  ///< " (file:line)" or " (from --set)"
  std::string text;   ///< the value as written
};

template <class V>
Origin originOf(const V& v, const std::string& file) {
  Origin o;
  const toml::source_location loc = v.location();
  const std::string& line = loc.line_str();
  const std::size_t col = loc.column() > 0 ? loc.column() - 1 : 0;
  if (!line.empty() && col < line.size() && loc.region() > 0 && col + loc.region() <= line.size()) {
    o.text = oneLine(line.substr(col, loc.region()));
  }
  if (o.text.empty()) {
    switch (v.type()) {
      case toml::value_t::floating:
        o.text = shortestDouble(v.as_floating());
        break;
      case toml::value_t::integer:
        o.text = std::to_string(v.as_integer());
        break;
      case toml::value_t::boolean:
        o.text = v.as_boolean() ? "true" : "false";
        break;
      case toml::value_t::string:
        o.text = quoteString(v.as_string().str);
        break;
      default:
        o.text = "<" + typeName(v.type()) + ">";
    }
  }
  o.where = " (" + file + (loc.line() > 0 ? ":" + std::to_string(loc.line()) : "") + ")";
  return o;
}

std::string unitWords(const std::string& u) {
  if (u == "m") return "metres";
  if (u == "s") return "seconds";
  if (u == "kg") return "kg";
  if (u == "min") return "minutes";
  return u;
}

/// "expected a length > 0 in metres" for a descriptor.
std::string expectation(const KeyDesc& d) {
  std::string e = "expected ";
  const Kind kind = kindOf(d);
  switch (kind) {
    case Kind::Bool:
      return e + "true or false";
    case Kind::Model:
      return e + "\"hybrid\" or \"mohr_coulomb\"";
    case Kind::Backend:
      return e + "\"cpu\" or \"cuda\"";
    case Kind::String:
      return e + (d.rule == Rule::NonEmpty ? "a non-empty string" : "a string");
    case Kind::Int:
    case Kind::Int64:
      e += std::string(d.noun) + " (an integer)";
      break;
    case Kind::Real:
      e += d.noun;
      break;
  }
  switch (d.rule) {
    case Rule::Positive:
      e += " > 0";
      break;
    case Rule::NonNeg:
      e += " >= 0";
      break;
    case Rule::Unit01:
      e += " in (0, 1]";
      break;
    case Rule::Poisson:
      e += " in [0, 0.5)";
      break;
    case Rule::AtLeast1:
      e += " >= 1";
      break;
    default:
      break;
  }
  if (*d.unit) e += " in " + unitWords(d.unit);
  if (kind == Kind::Real && d.rule == Rule::Any) e += " (a finite number)";
  return e;
}

[[noreturn]] void fail(const KeyDesc& d, const Origin& o, const std::string& extra = "") {
  throw ConfigError(fullKey(d), o.text, expectation(d) + extra + o.where);
}

bool ruleHolds(Rule r, double x) {
  if (!std::isfinite(x)) return false;
  switch (r) {
    case Rule::Positive:
      return x > 0.0;
    case Rule::NonNeg:
      return x >= 0.0;
    case Rule::Unit01:
      return x > 0.0 && x <= 1.0;
    case Rule::Poisson:
      return x >= 0.0 && x < 0.5;
    case Rule::AtLeast1:
      return x >= 1.0;
    default:
      return true;
  }
}

/// Stores one TOML value into the field of d, validating type and range:
/// one overload per field type.
template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, double* p) {
  double x;
  if (v.is_floating()) {
    x = v.as_floating();
  } else if (v.is_integer()) {
    x = static_cast<double>(v.as_integer());
  } else {
    fail(d, o, ", got " + typeName(v.type()));
  }
  if (!ruleHolds(d.rule, x)) fail(d, o);
  *p = x;
}

template <class V>
std::int64_t integerOf(const KeyDesc& d, const V& v, const Origin& o) {
  if (!v.is_integer()) fail(d, o, ", got " + typeName(v.type()));
  const std::int64_t x = v.as_integer();
  if (!ruleHolds(d.rule, static_cast<double>(x))) fail(d, o);
  return x;
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, int* p) {
  const std::int64_t x = integerOf(d, v, o);
  if (x > 2147483647LL) fail(d, o, " that fits in 32 bits");
  *p = static_cast<int>(x);
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, std::int64_t* p) {
  *p = integerOf(d, v, o);
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, bool* p) {
  if (!v.is_boolean()) fail(d, o, ", got " + typeName(v.type()));
  *p = v.as_boolean();
}

template <class V>
const std::string& stringOf(const KeyDesc& d, const V& v, const Origin& o) {
  if (!v.is_string()) fail(d, o, ", got " + typeName(v.type()));
  return v.as_string().str;
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, std::string* p) {
  const std::string& s = stringOf(d, v, o);
  if (d.rule == Rule::NonEmpty && s.empty()) fail(d, o);
  *p = s;
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, FailureModel* p) {
  const std::string& s = stringOf(d, v, o);
  if (s == "hybrid") {
    *p = FailureModel::Hybrid;
  } else if (s == "mohr_coulomb") {
    *p = FailureModel::MohrCoulomb;
  } else {
    fail(d, o);
  }
}

template <class V>
void store(const KeyDesc& d, const V& v, const Origin& o, BackendKind* p) {
  const std::string& s = stringOf(d, v, o);
  if (s == "cpu") {
    *p = BackendKind::Cpu;
  } else if (s == "cuda") {
    *p = BackendKind::Cuda;
  } else {
    fail(d, o);
  }
}

template <class V>
void assign(Config& c, const KeyDesc& d, const V& v, const Origin& o) {
  std::visit([&](auto* p) { store(d, v, o, p); }, d.field(c));
}

OrderedValue parseToml(const std::string& text, const std::string& origin) {
  std::istringstream is(text, std::ios_base::binary);
  try {
    return toml::parse<toml::discard_comments, std::map, std::vector>(is, origin);
  } catch (const toml::syntax_error& e) {
    std::string msg = oneLine(e.what());
    if (msg.rfind("[error] ", 0) == 0) msg = msg.substr(8);
    const auto hint = msg.find(" Hint:");
    if (hint != std::string::npos) msg = msg.substr(0, hint);
    throw ConfigError("case file", origin, "TOML syntax error: " + msg);
  }
}

void applyTable(Config& c, const OrderedValue& root, const std::string& origin) {
  for (const auto& [section, sv] : root.as_table()) {
    if (!sv.is_table()) {
      const Origin o = originOf(sv, origin);
      throw ConfigError(section, o.text,
                        "unknown key at the top level; " + suggestKey("", section) + o.where);
    }
    if (!knownSection(section)) {
      const Origin o = originOf(sv, origin);
      throw ConfigError(section, "[" + section + "]", suggestSection(section) + o.where);
    }
    for (const auto& [key, v] : sv.as_table()) {
      const KeyDesc* d = findKey(section, key);
      const Origin o = originOf(v, origin);
      if (!d)
        throw ConfigError(section + "." + key, o.text,
                          "unknown key; " + suggestKey(section, key) + o.where);
      assign(c, *d, v, o);
    }
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

void applyOverride(Config& c, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos)
    throw ConfigError("--set", ov, "expected section.key=value, e.g. --set ice.speed=0.04");
  const std::string path = trim(ov.substr(0, eq));
  const std::string text = trim(ov.substr(eq + 1));
  const auto dot = path.find('.');
  const std::string section = dot == std::string::npos ? "" : path.substr(0, dot);
  const std::string key = dot == std::string::npos ? path : path.substr(dot + 1);
  const KeyDesc* d = findKey(section, key);
  if (!d) throw ConfigError(path, text, "unknown key in --set; " + suggestKey(section, key));
  Origin o{" (from --set)", text};
  if (text.empty()) fail(*d, o, ", got nothing after '='");
  // The value is read as a TOML value; string keys also take a bare word.
  bool parsed = false;
  OrderedValue tree;
  try {
    std::istringstream is("v = " + text + "\n", std::ios_base::binary);
    tree = toml::parse<toml::discard_comments, std::map, std::vector>(is, "--set");
    parsed = tree.as_table().size() == 1 && tree.as_table().count("v") == 1;
  } catch (const std::exception&) {
    parsed = false;
  }
  const Kind kind = kindOf(*d);
  const bool stringy = kind == Kind::String || kind == Kind::Model || kind == Kind::Backend;
  if (parsed && (!stringy || tree.as_table().at("v").is_string())) {
    assign(c, *d, tree.as_table().at("v"), o);
    return;
  }
  if (stringy) {
    assign(c, *d, OrderedValue(text), o);
    return;
  }
  fail(*d, o, " (not a TOML value)");
}

/// A field's value as TOML text: one overload per field type.
std::string text(const double* p, bool exact) {
  return exact ? exactDouble(*p) : shortestDouble(*p);
}
std::string text(const int* p, bool) { return std::to_string(*p); }
std::string text(const std::int64_t* p, bool) { return std::to_string(*p); }
std::string text(const bool* p, bool) { return *p ? "true" : "false"; }
std::string text(const std::string* p, bool) { return quoteString(*p); }
std::string text(const FailureModel* p, bool) { return quoteString(modelName(*p)); }
std::string text(const BackendKind* p, bool) { return quoteString(backendName(*p)); }

std::string valueText(const KeyDesc& d, Config& c, bool exact) {
  return std::visit([exact](const auto* p) { return text(p, exact); }, d.field(c));
}

}  // namespace

const char* modelName(FailureModel m) {
  return m == FailureModel::Hybrid ? "hybrid" : "mohr_coulomb";
}

const char* backendName(BackendKind b) { return b == BackendKind::Cuda ? "cuda" : "cpu"; }

Config parseConfig(const std::string& toml_text, const std::vector<std::string>& overrides,
                   const std::string& origin) {
  Config c;
  const OrderedValue root = parseToml(toml_text, origin);
  applyTable(c, root, origin);
  for (const std::string& ov : overrides) applyOverride(c, ov);
  return c;
}

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios_base::binary);
  if (!in) throw ConfigError("case file", path, "cannot be opened for reading; check the path");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseConfig(ss.str(), overrides, path);
}

std::string toTomlString(const Config& config) {
  Config c = config;  // the accessors take a mutable Config
  std::ostringstream out;
  out << "# icedem resolved configuration: every key, defaults filled in\n";
  for (const char* section : kSections) {
    out << "\n[" << section << "]\n";
    for (const KeyDesc& d : kKeys)
      if (std::string(section) == d.section) out << d.key << " = " << valueText(d, c, true) << "\n";
  }
  return out.str();
}

std::string defaultsDocumented() {
  Config c;
  std::ostringstream out;
  out << "# icedem case file: every key with its default, unit and meaning.\n"
         "# SI units throughout. Keys not given take these defaults; unknown keys are errors.\n"
         "# Override any key on the command line: --set section.key=value.\n"
         "# \"physics.md N\" is the section of the physics specification that sets the value;\n"
         "# docs/input-reference.md explains each key further.\n";
  std::size_t si = 0;
  for (const char* section : kSections) {
    out << "\n# " << kSectionDoc[si++] << "\n[" << section << "]\n";
    for (const KeyDesc& d : kKeys) {
      if (std::string(section) != d.section) continue;
      out << "# " << d.meaning;
      out << (*d.unit ? std::string(" [") + d.unit + "]" : std::string(" [-]"));
      out << ". Default: " << d.source << ".\n";
      out << d.key << " = " << valueText(d, c, false) << "\n";
    }
  }
  return out.str();
}

}  // namespace icedem
