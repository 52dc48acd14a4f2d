#pragma once
/// \file contact.hpp
/// Linear spring-dashpot contact with Coulomb friction and a stored shear
/// displacement (paper eqs. 5-10, physics.md §3). One implementation for
/// sphere-sphere and sphere-pile contacts, host and device.
#include "icedem/core/vec3.hpp"

namespace icedem {

/// Constants of one contact law. Equal spheres share one set.
struct ContactLaw {
  double kn;  ///< normal stiffness Kn [N/m], eq. 6
  double cn;  ///< normal damping Cn [N s/m], eq. 7
  double ks;  ///< tangential stiffness Ks = alpha Kn [N/m]
  double cs;  ///< tangential damping Cs = beta Cn [N s/m]
  double mu;  ///< Coulomb friction coefficient [-], eq. 8
};

/// Restitution of a normal impact under the linear spring-dashpot with the
/// compression-only clamp (the contact ends when the force, not the overlap,
/// reaches zero), as a function of the damping ratio zeta = Cn / (2
/// sqrt(m_ij Kn)): Schwager & Poeschel, Phys. Rev. E 78, 051304 (2008),
/// eqs. 13-15. Without the clamp it would be exp(-pi zeta / sqrt(1 -
/// zeta^2)); the clamp ends the contact earlier, so the measured value is
/// higher (0.50 instead of 0.44 at zeta = 0.253, docs/validation.md).
ICEDEM_HD ICEDEM_INLINE double clampedRestitution(double zeta) {
  if (zeta <= 0.0) return 1.0;
  if (zeta < 1.0) {
    const double w = sqrt(1.0 - zeta * zeta);
    const double x = 2.0 * zeta * w;
    const double y = 1.0 - 2.0 * zeta * zeta;
    // pi - atan(x / y) for y > 0, atan(x / -y) for y < 0: one atan2 covers
    // both branches of the paper's case split (zeta below and above 1/sqrt 2).
    return exp(-(zeta / w) * (M_PI - atan2(x, y)));
  }
  if (zeta == 1.0) return exp(-2.0);  // the limit of both neighbouring branches
  const double big = sqrt(zeta * zeta - 1.0);
  return exp(-(zeta / big) * log((zeta + big) / (zeta - big)));
}

/// Damping ratio zeta whose clamped impact has restitution e (0 < e <= 1):
/// the inverse of clampedRestitution, which falls monotonically from 1 at
/// zeta = 0 towards 0 as zeta grows (bisection on log zeta, to 1e-12).
/// physics.md §3: ice.restitution is the restitution an impact of two
/// elements measures, not the parameter of a formula that ignores the clamp.
ICEDEM_HD ICEDEM_INLINE double dampingRatioFromRestitution(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (clampedRestitution(hi) > e) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (clampedRestitution(mid) > e)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

/// Kn = pi E Ri Rj / (Ri + Rj) (eq. 6, the paper misprints the denominator);
/// rj <= 0 stands for a body of infinite radius (the pile): Kn = pi E Ri.
ICEDEM_HD ICEDEM_INLINE double normalStiffness(double youngs_modulus, double ri, double rj) {
  if (rj <= 0.0) return M_PI * youngs_modulus * ri;
  return M_PI * youngs_modulus * ri * rj / (ri + rj);
}

/// Cn = 2 zeta sqrt(m_ij Kn) (zeta the fraction of critical damping of the
/// pair's normal oscillation); mj <= 0 stands for infinite mass (m_ij = mi).
ICEDEM_HD ICEDEM_INLINE double normalDamping(double zeta, double kn, double mi, double mj) {
  const double mij = (mj <= 0.0) ? mi : mi * mj / (mi + mj);
  return 2.0 * zeta * sqrt(mij * kn);
}

/// The result of one contact evaluation, forces on body a (the body with the
/// lower global id); the force on b is the negative.
struct ContactResult {
  Vec3 force_a;   ///< total contact force on a [N]
  Vec3 torque_a;  ///< moment on a about its centre [N m], eq. 10
  Vec3 torque_b;  ///< moment on b about its centre [N m], eq. 10
  double fn;      ///< magnitude of the normal force [N] (>= 0)
  bool slipping;  ///< Coulomb cap active
};

/// Evaluates a contact between a and b.
/// \param law       contact constants
/// \param overlap   ri + rj - distance [m], > 0 when touching
/// \param n         unit normal from a to b
/// \param ra, rb    distances from the centres of a and b to the contact
///                  point [m] (rb = 0 for the pile side: its surface velocity
///                  is passed in vb_contact directly)
/// \param v_rel     velocity of b's material point at the contact minus a's [m/s]
/// \param shear     stored tangential displacement of b relative to a [m],
///                  updated in place (rotated, incremented, rescaled on slip)
/// \param dt        time step [s]
ICEDEM_HD ICEDEM_INLINE ContactResult linearContact(const ContactLaw& law, double overlap, Vec3 n,
                                                    double ra, double rb, Vec3 v_rel, Vec3& shear,
                                                    double dt) {
  ContactResult r{};
  const double vn = dot(v_rel, n);  // > 0: separating
  const Vec3 vt = v_rel - vn * n;
  // eq. 5: spring on the overlap, dashpot on the overlap rate (-vn);
  // compression only, no tensile contact force.
  double fn = law.kn * overlap - law.cn * vn;
  if (fn < 0.0) fn = 0.0;
  // Shear displacement follows the rotating tangent plane, then grows with
  // the tangential relative velocity (physics.md §3).
  shear = rotateIntoPlane(shear, n);
  shear += dt * vt;
  // Force on b opposes b's tangential displacement and velocity; on a it is
  // the reverse (eq. 8 before the cap).
  Vec3 fs_a = law.ks * shear + law.cs * vt;
  const double fs_mag = norm(fs_a);
  const double cap = law.mu * fn;
  if (fs_mag > cap) {
    r.slipping = true;
    fs_a = (fs_mag > 0.0 ? cap / fs_mag : 0.0) * fs_a;
    // On slip the stored displacement is rescaled so that Ks |ds| = mu Fn.
    const double ds = norm(shear);
    if (law.ks * ds > cap && ds > 0.0) shear = (cap / (law.ks * ds)) * shear;
  }
  r.fn = fn;
  r.force_a = (-fn) * n + fs_a;
  // eq. 10: M = r n x Fs on each sphere; a's contact point is at +ra n, b's at
  // -rb n with force -fs_a, so both moments are r n x fs_a.
  r.torque_a = ra * cross(n, fs_a);
  r.torque_b = rb * cross(n, fs_a);
  return r;
}

}  // namespace icedem
