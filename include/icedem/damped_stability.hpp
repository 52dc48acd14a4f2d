#pragma once
/// \file damped_stability.hpp
/// The largest stable time step of icedem's velocity Verlet on the bonded
/// HCP lattice with its dashpots (physics.md §2, docs/validation.md): a
/// linearised Bloch analysis of the lattice at its stiffest state, every one
/// of the 12 neighbour pairs carrying its parallel bond and a compressed
/// contact at once, each with its dashpots, sticking (no Coulomb slip).
///
/// The scheme as the code runs it: v(n+1/2) = v(n) + dt/2 a(n); x(n+1) = x(n)
/// + dt v(n+1/2); the forces at n+1 see x(n+1) and v(n+1/2) (the dashpots
/// lag half a step); v(n+1) = v(n+1/2) + dt/2 a(n+1). For one mode of
/// frequency omega and damping ratio zeta this is stable for omega dt <=
/// 2 (sqrt(1 + zeta^2) - zeta): damping lowers the bound, which an
/// undamped (Gershgorin) estimate cannot see. The lattice's modes are not
/// proportionally damped (the bond's bending and twist have no dashpot),
/// so the bound is found from the amplification matrix of every sampled
/// wave vector, not from that formula.
#include "icedem/physics/contact.hpp"
#include "icedem/physics/parallel_bond.hpp"

namespace icedem {

/// What the bound is computed from: one element and the laws of a pair.
struct LatticeLaws {
  double mass;         ///< element mass m [kg]
  double inertia;      ///< element moment of inertia 0.4 m r^2 [kg m^2]
  double radius;       ///< r [m]
  ContactLaw contact;  ///< ice-ice contact (Kn, Cn, Ks, Cs)
  BondLaw bond;        ///< parallel bond (kn_b, ks_b, A, I, J, its dashpots)
  bool bonds = true;   ///< include the bonds (false: debris, contacts only)
};

/// The bound and its parts, for `icedem info` and the docs.
struct DampedStabilityBound {
  double omega_max = 0;    ///< highest undamped lattice frequency [rad/s]
  double zeta_top = 0;     ///< modal damping ratio of that mode [-]
  double dt_undamped = 0;  ///< 2 / omega_max [s]
  double dt_critical = 0;  ///< largest dt with every amplification factor <= 1 [s]
  double dt_one_mode = 0;  ///< (2 / omega_max)(sqrt(1 + zeta^2) - zeta) of the top mode [s]
};

/// Bloch analysis over a grid of wave vectors of the HCP Brillouin zone
/// (6 x 6 x 6 fractions including the zone boundary, and the points halfway
/// between, by the k / -k symmetry half of them), bisection on dt to a
/// relative 1e-6. Results are cached per input: a few tens of milliseconds
/// the first time.
DampedStabilityBound dampedStabilityBound(const LatticeLaws& laws);

}  // namespace icedem
