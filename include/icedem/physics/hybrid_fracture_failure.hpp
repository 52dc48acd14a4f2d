#pragma once
/// \file hybrid_fracture_failure.hpp
/// Linear softening with a hybrid (mixed-mode) fracture energy, paper eqs.
/// 14-18 in the standard form of Camanho & Davila (2003), made energy
/// consistent for unequal normal and shear stiffness and sound under
/// confinement (physics.md §5.2).
#include <cmath>

#include "icedem/core/hd.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

struct HybridFractureFailure {
  double tensile_strength;  ///< sigma_t [Pa]
  double cohesion;          ///< c [Pa]
  double friction;          ///< mu_b [-], in tau_s = c + mu_b sigma_c
  double gic;               ///< mode I critical energy GIc [J/m^2]
  double giic;              ///< mode II critical energy GIIc, unconfined [J/m^2]
  double eta;               ///< Benzeggagh-Kenane exponent (eq. 18), 1.75
  double knb;               ///< bond normal stiffness per area kn_b [Pa/m]
  double ksb;               ///< bond shear stiffness per area ks_b [Pa/m]
  double min_softening;     ///< floor on delta_f / delta_0 (> 1), physics.md §5.2

  /// Shear strength tau_s = c + mu_b sigma_c [Pa].
  ICEDEM_HD double shearStrength(double sigma_c) const { return cohesion + friction * sigma_c; }

  /// Mode II energy under the compressive stress sigma_c: GIIc (tau_s / c)^2.
  /// Confinement raises the shear strength (eq. 13); the energy rises with
  /// its square, so a bond's brittleness delta_f / delta_0 in shear is the
  /// same at every confinement (physics.md §5.2). Without it delta_f =
  /// 2 Gc / tau_0 falls below delta_0 above ~1.8 MPa of compression (Bohai).
  ICEDEM_HD double confinedGiic(double sigma_c) const {
    const double s = shearStrength(sigma_c) / cohesion;
    return giic * s * s;
  }

  /// eq. 18: Gc = GIc + (GIIc' - GIc) beta^eta, beta = GII / (GI + GII), GIIc'
  /// the confined mode II energy.
  ICEDEM_HD double mixedModeEnergy(double beta, double sigma_c) const {
    return gic + (confinedGiic(sigma_c) - gic) * pow(beta, eta);
  }

  /// eq. 14: (<sigma>/sigma_t)^2 + (tau/tau_s)^2 >= 1.
  /// Written as a^2 >= 1 or tau^2 >= tau_s^2 (1 - a^2), a = <sigma>/sigma_t:
  /// the same test to round-off with one division by a run constant instead
  /// of a second by tau_s, every intact bond every step. It cannot overflow
  /// into a false break: for a^2 < 1 the right side is positive (inf for an
  /// unbreakable tau_s of 1e200 Pa, which then holds, as it should).
  ICEDEM_HD bool initiates(double sigma_max, double tau_max, double sigma_c) const {
    const double sp = sigma_max > 0.0 ? sigma_max : 0.0;
    const double ts = shearStrength(sigma_c);
    const double a = sp / tensile_strength;
    const double a2 = a * a;
    return a2 >= 1.0 || tau_max * tau_max >= (ts * ts) * (1.0 - a2);
  }

  /// eq. 16 (standard form): D = df (dmax - d0) / (dmax (df - d0)), in [0, 1].
  ICEDEM_HD static double damage(double dmax, double d0, double df) {
    if (dmax <= d0) return 0.0;
    double d = df * (dmax - d0) / (dmax * (df - d0));
    if (d < 0.0) d = 0.0;
    if (d > 1.0) d = 1.0;
    return d;
  }

  /// Updates the damage state of a bond from the current effective stresses
  /// and equivalent openings (physics.md §5.2). Returns the failure code
  /// (BondFailure): kFailNone while the bond holds.
  ///
  /// Energy consistency: the equivalent traction at initiation is the work
  /// conjugate of the equivalent opening, t0 = (sigma dn + tau ds) / d0 =
  /// k_eq d0 with k_eq = kn_b cos^2 + ks_b sin^2 of the mode angle, and the
  /// mode mix is the energy ratio beta = ks_b ds^2 / (kn_b dn^2 + ks_b ds^2).
  /// Along a proportional path the secant law then dissipates exactly
  /// t0 df / 2 = Gc per unit area (the paper's sqrt(sigma^2 + tau^2) does
  /// so only in the pure modes: 0.64-0.77 Gc between them for ks_b = 0.1 kn_b).
  ICEDEM_HD int update(BondState& s, double sigma_max, double tau_max, double sigma_c,
                       double open_n, double open_s) const {
    bool fresh = false;
    if (s.d0 <= 0.0 && !initiates(sigma_max, tau_max, sigma_c)) return kFailNone;
    // eq. 15; only a bond that initiated, now or before, needs it.
    const double dbar = sqrt(open_n * open_n + open_s * open_s);
    if (s.d0 <= 0.0) {
      // Record the initiation point and the mode mix (eqs. 15, 18).
      const double sp = sigma_max > 0.0 ? sigma_max : 0.0;
      const double wn = sp * open_n, ws = tau_max * open_s;  // 2x the elastic energies [J/m^2]
      const double w = wn + ws;
      const double beta = w > 0.0 ? ws / w : 0.0;
      s.d0 = dbar;
      s.t0 = dbar > 0.0 ? w / dbar : 0.0;
      // Floor: delta_f >= min_softening delta_0, i.e. Gc >= min_softening w / 2,
      // so softening exists at every initiation state (no snap-back).
      const double gc = mixedModeEnergy(beta, sigma_c);
      const double floor_gc = 0.5 * min_softening * w;
      s.gc = gc > floor_gc ? gc : floor_gc;
      s.dmax = dbar;
      fresh = true;
    }
    if (dbar > s.dmax) s.dmax = dbar;
    const double df = 2.0 * s.gc / s.t0;
    if (s.dmax >= df) {
      s.damage = 1.0;
      // The mode is the energy mix of the opening that broke it (beta >= 1/2:
      // shear-dominated), from the undamaged stresses and openings.
      const double sp = sigma_max > 0.0 ? sigma_max : 0.0;
      const int mode = tau_max * open_s >= sp * open_n ? kFailShear : kFailTension;
      return mode | (fresh ? kFailInstant : 0);
    }
    s.damage = damage(s.dmax, s.d0, df);
    return kFailNone;
  }
};

}  // namespace icedem
