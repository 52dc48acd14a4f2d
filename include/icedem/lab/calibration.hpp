#pragma once
/// \file calibration.hpp
/// `icedem calibrate` (docs/calibration.md §3): the micro-parameters (the
/// normal stiffness, as ice.youngs_modulus or ice.normal_stiffness, whichever
/// the case gives; bond.tensile_strength; bond.cohesion) whose lab
/// specimens show target macroscopic properties.
#include <string>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/lab/specimens.hpp"

namespace icedem {

/// Macroscopic targets [Pa]; 0: not given.
struct CalibrationTargets {
  double youngs = 0.0;       ///< E_eff of the tension specimen along x
  double compressive = 0.0;  ///< uniaxial compressive strength along x
  double flexural = 0.0;     ///< three-point flexural strength
};

/// Parses `youngs=6e8` style targets; throws ConfigError naming --target.
CalibrationTargets parseTargets(const std::vector<std::string>& items);

struct CalibrationResult {
  Config fitted;              ///< the case with the fitted keys
  std::string stiffness_key;  ///< "ice.youngs_modulus" or "ice.normal_stiffness"
  double stiffness = 0.0;     ///< its value [Pa or N/m]
  double tensile_strength = 0.0, cohesion = 0.0;           ///< [Pa]
  double youngs = 0.0, compressive = 0.0, flexural = 0.0;  ///< measured at the fit [Pa]
  double residual = 0.0;  ///< RMS relative misfit over the given targets [-]
  int lab_runs = 0;
  std::vector<std::string> log;  ///< one line per lab run
  /// `--set a=b --set c=d` of the fitted keys.
  std::string setLine() const;
  /// The fitted keys as a TOML snippet ([ice], [bond]).
  std::string tomlSnippet() const;
};

/// Fits the micro-parameters: the stiffness from one elastic tension run
/// (E_eff is proportional to it), the strengths by a least-squares fit
/// (Eigen) of the measured local-global relation, Newton-refined with lab
/// runs at each estimate until every strength is within `tolerance`
/// (relative) of its target. The tolerance is tight because the relation
/// can be flat: on the demo's lattice a 30 % higher cohesion raises the
/// compressive strength by 8 %, so 0.2 % there is 0.8 % of cohesion.
CalibrationResult calibrate(const Config& c, const CalibrationTargets& t, const LabSettings& s,
                            double tolerance = 0.002, int max_iterations = 6);

}  // namespace icedem
