#pragma once
/// \file bond_state.hpp
/// The state one parallel bond carries between steps, as a value type. The
/// particle store keeps it in struct-of-arrays slots; kernels load a
/// BondState, update it and store it back.
#include "icedem/core/hd.hpp"
#include "icedem/core/vec3.hpp"

namespace icedem {

/// Bond slot status codes.
/// kBondRemoved: the partner was removed by the clearing of a fed run
/// (physics.md §10), which is not a failure. kBondBreaking: broken in the
/// GPU's last step, its final state still in the partner's slot only; it
/// never leaves the device (SettleBondCopies makes it kBondBroken before
/// the host, a migration or a rebuild sees it: kernels/bond_copies.hpp).
enum BondStatus : int {
  kBondEmpty = 0,
  kBondIntact = 1,
  kBondBroken = 2,
  kBondRemoved = 3,
  kBondBreaking = 4,
};

/// Why a bond failed (physics.md §5), as the failure laws report it: 0 for
/// a bond that holds, else the mode (tension or shear) plus the flag
/// kFailInstant when it failed in the step its damage began (hybrid: a
/// bond loaded past its whole softening branch within one step; Mohr-Coulomb
/// bonds always fail so).
enum BondFailure : int {
  kFailNone = 0,
  kFailTension = 1,  ///< tension-dominated: sigma_max > sigma_t, or mode mix beta < 1/2
  kFailShear = 2,    ///< shear-dominated
  kFailInstant = 4,  ///< flag: no softening step before failure
};

/// A particle's failures in one step, counted once per pair (by the lower
/// gid), packed into one int: total, shear-dominated and instant counts, a
/// byte each (at most kMaxBonds = 12 a particle). Tension = total - shear.
ICEDEM_HD ICEDEM_INLINE int tallyFailure(int tally, int cause) {
  return tally + 1 + ((cause & kFailShear) ? (1 << 8) : 0) +
         ((cause & kFailInstant) ? (1 << 16) : 0);
}
ICEDEM_HD ICEDEM_INLINE int tallyTotal(int tally) { return tally & 0xff; }
ICEDEM_HD ICEDEM_INLINE int tallyShear(int tally) { return (tally >> 8) & 0xff; }
ICEDEM_HD ICEDEM_INLINE int tallyInstant(int tally) { return (tally >> 16) & 0xff; }

/// Over R = double; the CPU's bond pass also holds two bonds' states at a
/// time (R = lanes::Double2) while the law advances their deformation.
template <class R>
struct BondStateT {
  Vec3T<R> us;  ///< accumulated shear displacement of b relative to a [m]
  R tn;         ///< accumulated twist of b relative to a [rad]
  Vec3T<R> ts;  ///< accumulated bending rotation of b relative to a [rad]
  R damage;     ///< hybrid model damage D in [0, 1] (eq. 16)
  R dmax;       ///< largest equivalent opening seen [m] (damage never heals)
  R d0;         ///< equivalent opening at damage initiation [m], 0 before
  R t0;         ///< equivalent traction at damage initiation [Pa]
  R gc;         ///< mixed-mode critical energy at initiation [J/m^2] (eq. 18)
};
using BondState = BondStateT<double>;

}  // namespace icedem
