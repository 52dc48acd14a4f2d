#pragma once
/// \file timestep.hpp
/// Time step of the explicit integration (paper eq. 4) and a stability bound.
#include <cmath>

#include "icedem/core/hd.hpp"

namespace icedem {

/// eq. 4: dt = gamma pi r / (0.163 nu + 0.877) sqrt(rho / G), G = E / (2 (1 + nu)).
ICEDEM_HD ICEDEM_INLINE double rayleighTimeStep(double gamma, double r, double nu, double rho,
                                                double youngs_modulus) {
  const double g = youngs_modulus / (2.0 * (1.0 + nu));
  return gamma * M_PI * r / (0.163 * nu + 0.877) * sqrt(rho / g);
}

/// Young's modulus from the contact stiffness of equal spheres, E = 2 kn / (pi r)
/// (eq. 6 with Ri = Rj = r).
ICEDEM_HD ICEDEM_INLINE double modulusFromStiffness(double kn, double r) {
  return 2.0 * kn / (M_PI * r);
}

/// Stability bound of velocity Verlet on the bonded lattice, translation
/// and rotation together: dt = 2 / sqrt(lambda_max) with lambda_max bounded
/// by Gershgorin's theorem on the mass-normalised stiffness of a particle
/// with 12 neighbours, every pair carrying its bond and its contact in
/// parallel (normal 2 Kn, shear 2 Ks, bending kn_b I = Kn Rb^2 / 4, twist
/// ks_b J = Ks Rb^2 / 2) and the shear springs coupling translation to
/// rotation through the lever arm r (I_p = 0.4 m r^2). Per neighbour, the
/// row sums are
///   translation: (2 kN + (2 + 2/sqrt(0.4)) kS) / m
///   rotation:    ((2/sqrt(0.4) + 2 * 2.5) kS + 5 (kB + kT) / r^2) / m.
/// The bound is conservative (directions all aligned); on the Bohai lattice
/// it gives 1.29e-5 s, and a run at eq. 4's 1.69e-5 s blows up under load
/// while 1.3e-5 s does not (docs/validation.md).
/// \param mass sphere mass [kg]; kn, ks contact stiffnesses [N/m];
/// \param lambda bond radius multiplier (Rb = lambda r).
ICEDEM_HD ICEDEM_INLINE double stableTimeStep(double mass, double kn, double ks,
                                              double lambda = 1.0) {
  const double kN = 2.0 * kn, kS = 2.0 * ks;
  const double s = 1.0 / sqrt(0.4);
  const double kb_over_r2 = kn * lambda * lambda / 4.0;  // kB / r^2
  const double kt_over_r2 = ks * lambda * lambda / 2.0;  // kT / r^2
  const double trans = 2.0 * kN + (2.0 + 2.0 * s) * kS;
  const double rot = (2.0 * s + 5.0) * kS + 5.0 * (kb_over_r2 + kt_over_r2);
  const double row = 12.0 * (trans > rot ? trans : rot) / mass;
  return 2.0 / sqrt(row);
}

/// Largest stable step of the code's velocity Verlet (damping on the
/// half-step velocity) for one mode of frequency omega [rad/s] and damping
/// ratio zeta: omega dt <= 2 (sqrt(1 + zeta^2) - zeta) (damped_stability.hpp).
ICEDEM_HD ICEDEM_INLINE double dampedModeTimeStep(double omega, double zeta) {
  return (2.0 / omega) * (sqrt(1.0 + zeta * zeta) - zeta);
}

/// The same for one element on a spring k [N/m] and dashpot c [N s/m] to an
/// immobile body (the pile contact, a boundary row's spring).
ICEDEM_HD ICEDEM_INLINE double groundedTimeStep(double mass, double k, double c) {
  const double omega = sqrt(k / mass);
  return dampedModeTimeStep(omega, c / (2.0 * sqrt(mass * k)));
}

}  // namespace icedem
