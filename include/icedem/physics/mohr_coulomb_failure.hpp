#pragma once
/// \file mohr_coulomb_failure.hpp
/// Tensile-shear bond failure with a Mohr-Coulomb shear strength
/// (paper eq. 13, physics.md §5.1).
#include "icedem/core/hd.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

struct MohrCoulombFailure {
  double tensile_strength;  ///< sigma_t [Pa]
  double cohesion;          ///< c [Pa]
  double friction;          ///< mu_b = tan(phi) [-]

  /// Shear strength tau_s = c + mu_b sigma_c, sigma_c >= 0 the compressive
  /// normal stress on the disc [Pa].
  ICEDEM_HD double shearStrength(double sigma_c) const { return cohesion + friction * sigma_c; }

  /// True when the bond breaks: sigma_max > sigma_t OR tau_max > tau_s
  /// (physics.md §5.1: the paper's "and" is not the cited model).
  ICEDEM_HD bool breaks(double sigma_max, double tau_max, double sigma_c) const {
    return sigma_max > tensile_strength || tau_max > shearStrength(sigma_c);
  }

  /// The failure code of a bond (BondFailure): tension when sigma_max >
  /// sigma_t (checked first), else shear when tau_max > tau_s; always
  /// instant (no softening in this model).
  ICEDEM_HD int failure(double sigma_max, double tau_max, double sigma_c) const {
    if (sigma_max > tensile_strength) return kFailTension | kFailInstant;
    if (tau_max > shearStrength(sigma_c)) return kFailShear | kFailInstant;
    return kFailNone;
  }
};

}  // namespace icedem
