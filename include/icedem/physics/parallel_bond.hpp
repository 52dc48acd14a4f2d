#pragma once
/// \file parallel_bond.hpp
/// Parallel bond of Potyondy & Cundall (2004), section 2.4 of the paper and
/// physics.md §4: a disc of radius Rb = lambda min(ri, rj) at the contact
/// point carrying normal and shear force, twist and bending moment from the
/// deformation accumulated since bonding.
#include "icedem/core/vec3.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

/// Geometry and stiffness of the bonds of one sheet (equal spheres).
struct BondLaw {
  double rb;      ///< disc radius Rb [m]
  double area;    ///< A = pi Rb^2 [m^2] (eq. 12)
  double inert;   ///< I = pi Rb^4 / 4 [m^4] (eq. 12)
  double polar;   ///< J = pi Rb^4 / 2 [m^4] (eq. 12)
  double knb;     ///< normal stiffness per unit area kn_b [Pa/m]
  double ksb;     ///< shear stiffness per unit area ks_b [Pa/m]
  double cn;      ///< normal viscous damping [N s/m] (bond.damping_ratio, physics.md §4)
  double cs;      ///< shear viscous damping [N s/m] (cn times ice.shear_damping_ratio)
  double length;  ///< bond length at bonding L0 [m]
};

/// Builds the law from the disc radius, the contact stiffnesses (kn_b = Kn /
/// A, ks_b = Ks / A, physics.md §4) and the bond's own dashpots.
ICEDEM_HD ICEDEM_INLINE BondLaw makeBondLaw(double rb, double kn, double ks, double cn, double cs,
                                            double length) {
  BondLaw b{};
  b.rb = rb;
  b.area = M_PI * rb * rb;
  b.inert = M_PI * rb * rb * rb * rb / 4.0;
  b.polar = M_PI * rb * rb * rb * rb / 2.0;
  b.knb = kn / b.area;
  b.ksb = ks / b.area;
  b.cn = cn;
  b.cs = cs;
  b.length = length;
  return b;
}

/// Undamaged (effective) loads and peak stresses of one bond, on body a
/// (lower gid), after its deformation was advanced by one step; over R =
/// double, or two bonds at a time on the CPU (R = lanes::Double2).
template <class R>
struct BondLoadT {
  Vec3T<R> fn_a;  ///< elastic + viscous normal force on a, undamaged [N]
  Vec3T<R> fs_a;  ///< elastic + viscous shear force on a, undamaged [N]
  Vec3T<R> m_b;   ///< twisting + bending moment on b, undamaged [N m]
  R fn;           ///< signed elastic normal force, tension positive [N]
  R sigma;        ///< peak normal stress on the disc, tension positive [Pa] (eq. 11)
  R tau;          ///< peak shear stress on the disc [Pa] (eq. 11, J for twist)
  R sigma_c;      ///< compressive normal stress on the disc (>= 0) [Pa]
  R open_n;       ///< equivalent normal opening max(sigma,0)/kn_b [m] (physics.md §5.2)
  R open_s;       ///< equivalent shear opening tau/ks_b [m]
};
using BondLoad = BondLoadT<double>;

/// Turns a vector v lying in the plane normal to the unit vector n about n by
/// the angle whose half-tangent is t: v (1 - t^2)/(1 + t^2) + n x v 2t/(1 + t^2)
/// (Cayley form of the rotation: exactly length-preserving, no trigonometry;
/// with t = phi / 2 the angle is 2 atan(phi / 2) = phi - phi^3/12 + ...).
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> turnAbout(Vec3T<R> v, Vec3T<R> n, R t) {
  const R q = 1.0 / (1.0 + t * t);
  return ((1.0 - t * t) * q) * v + (2.0 * t * q) * cross(n, v);
}

/// Advances the accumulated deformation of a bond by one step and returns the
/// undamaged loads and stresses.
/// \param n       unit vector from a to b
/// \param dist    centre distance [m]
/// \param v_rel   velocity of b's material point at the disc minus a's [m/s]
/// \param w_rel   angular velocity of b minus a [rad/s]
/// \param s       bond state, its deformation updated in place
/// \param spin_n  the pair's mean spin about n, n . (wa + wb) / 2 [rad/s]
/// Over R = double, or two bonds at a time (R = lanes::Double2: no branch
/// below depends on a value, so the lanes run the same operations).
template <class R>
ICEDEM_HD ICEDEM_INLINE BondLoadT<R> parallelBond(const BondLaw& law, Vec3T<R> n, R dist,
                                                  Vec3T<R> v_rel, Vec3T<R> w_rel, BondStateT<R>& s,
                                                  double dt, R spin_n = R(0.0)) {
  BondLoadT<R> L{};
  // Accumulated deformation, kept as state and carried with the pair: the
  // tangential vectors are brought into the plane normal to the new axis
  // (the axis' own rotation) and turned about it by the pair's mean spin, so
  // a rigidly rotating pair keeps its bond loads (physics.md §4).
  const R un = dist - law.length;  // elongation, tension positive (exact, no drift)
  const R vn = dot(v_rel, n);
  const Vec3T<R> vt = v_rel - vn * n;
  const R half_turn = (0.5 * dt) * spin_n;
  s.us = turnAbout(rotateIntoPlane(s.us, n), n, half_turn) + dt * vt;
  const R wn = dot(w_rel, n);
  const Vec3T<R> wt = w_rel - wn * n;
  s.tn += dt * wn;
  s.ts = turnAbout(rotateIntoPlane(s.ts, n), n, half_turn) + dt * wt;

  // physics.md §4: Fn = kn_b A un, Fs = -ks_b A us (on b), Mn = -ks_b J tn,
  // Ms = -kn_b I ts (on b).
  const R fn_el = (law.knb * law.area) * un;
  const Vec3T<R> fs_b_el = (-law.ksb * law.area) * s.us;
  const R mn_b_el = (-law.ksb * law.polar) * s.tn;
  const Vec3T<R> ms_b_el = (-law.knb * law.inert) * s.ts;

  // eq. 11, tension positive; the polar moment J for twist (physics.md §4.5):
  // sigma = Fn / A + |Ms| Rb / I = kn_b (un + Rb |ts|) and tau = |Fs| / A +
  // |Mn| Rb / J = ks_b (|us| + Rb |tn|). Formed so, from the openings at the
  // disc's most stressed point (physics.md §5.2: open_n = max(sigma, 0) /
  // kn_b, open_s = tau / ks_b), the law divides by nothing: the same numbers
  // to round-off (a few ulp), without the seven divisions by A, I, J, kn_b
  // and ks_b a bond and step cost before (each ~13-20 cycles on one
  // dependent chain on the CPU, a multi-instruction sequence on the GPU).
  const R open_n = un + law.rb * norm(s.ts);          // signed [m]
  const R open_s = norm(s.us) + law.rb * fabs(s.tn);  // >= 0 [m]
  L.fn = fn_el;
  L.sigma = law.knb * open_n;
  L.tau = law.ksb * open_s;
  L.sigma_c = select(un < R(0.0), (-law.knb) * un, R(0.0));
  L.open_n = select(open_n > R(0.0), open_n, R(0.0));
  L.open_s = open_s;

  // Tension pulls a towards b; the dashpots resist the relative velocity.
  L.fn_a = (fn_el + law.cn * vn) * n;
  L.fs_a = (-1.0) * fs_b_el + law.cs * vt;
  L.m_b = mn_b_el * n + ms_b_el;
  return L;
}

/// Forces and moments of a bond with damage D: eq. 17 scales every stiffness,
/// and (physics.md §4) the bond's damping, by (1 - D).
template <class R>
struct BondForcesT {
  Vec3T<R> force_a;   ///< on a [N]
  Vec3T<R> torque_a;  ///< on a [N m]
  Vec3T<R> torque_b;  ///< on b [N m]
};
using BondForces = BondForcesT<double>;

template <class R>
ICEDEM_HD ICEDEM_INLINE BondForcesT<R> bondForces(const BondLoadT<R>& L, R damage, double ra,
                                                  double rb, Vec3T<R> n) {
  const R keep = 1.0 - damage;
  BondForcesT<R> f{};
  const Vec3T<R> fs_a = keep * L.fs_a;
  const Vec3T<R> m_b = keep * L.m_b;
  f.force_a = keep * L.fn_a + fs_a;
  // The shear force acts at the disc: lever arm ra n on a, -rb n on b (eq. 10).
  f.torque_a = (-1.0) * m_b + ra * cross(n, fs_a);
  f.torque_b = m_b + rb * cross(n, fs_a);
  return f;
}

}  // namespace icedem
