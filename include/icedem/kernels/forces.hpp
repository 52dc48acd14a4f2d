#pragma once
/// \file forces.hpp
/// The force on one owned particle: bonds, contacts, pile, water, gravity and
/// the boundary springs, summed in a fixed order. Every pair is evaluated
/// with its two particles in global-id order (a = lower gid), so the two
/// ranks that hold a pair compute the same numbers and the same break
/// decision, and the sum for a particle does not depend on the rank count.
/// Each particle writes only its own force and its own slots: no races.
/// The CPU backend evaluates each pair once instead (kernels/pair_forces.hpp)
/// through the same pair functions below and sums in the same order.
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/kernels/bond_copies.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

/// How the force bodies read the arrays they only read (positions,
/// velocities, spins, gids, bond partners, neighbour lists): plain loads.
/// The CUDA backend may instantiate the bodies with its ReadOnlyLoads
/// instead (cuda/read_only_loads.cuh: ld.global.nc, which lets the compiler
/// move the next pair's loads above this pair's stores of bond and contact
/// state, and kReadAhead, the next bond slot's status and partner loaded a
/// bond early; the same values, so the same bits).
struct PlainLoads {
  /// BondForceSumT: no read-ahead, no prefetch. (Enumerators, not static
  /// constexpr members: the AVX2 sweep is built with -fno-weak, under which
  /// GCC refuses inline variables; src/cpu/fused_sweep_avx2.cpp.)
  enum : bool { kReadAhead = false, kPrefetch = false, kPrefetchState = false };
  template <class T>
  ICEDEM_HD ICEDEM_INLINE static T at(const T* a, int i) {
    return a[i];
  }
};

template <class Loads = PlainLoads>
ICEDEM_HD ICEDEM_INLINE Vec3 positionOf(const ParticleView& p, int i) {
  return {Loads::at(p.x, i), Loads::at(p.y, i), Loads::at(p.z, i)};
}
template <class Loads = PlainLoads>
ICEDEM_HD ICEDEM_INLINE Vec3 velocityOf(const ParticleView& p, int i) {
  return {Loads::at(p.vx, i), Loads::at(p.vy, i), Loads::at(p.vz, i)};
}
template <class Loads = PlainLoads>
ICEDEM_HD ICEDEM_INLINE Vec3 spinOf(const ParticleView& p, int i) {
  return {Loads::at(p.wx, i), Loads::at(p.wy, i), Loads::at(p.wz, i)};
}

/// Loads a bond's state. Before damage initiation (d0 <= 0) the damage is
/// 0 and t0, gc and dmax are not read by either failure model before they
/// are written (HybridFractureFailure::update; Mohr-Coulomb reads none), so
/// they are not loaded: 32 bytes less a bond for every undamaged bond.
ICEDEM_HD ICEDEM_INLINE BondState loadBond(const ParticleView& p, int slot) {
  BondState b;
  b.us = {p.us_x[slot], p.us_y[slot], p.us_z[slot]};
  b.tn = p.tn[slot];
  b.ts = {p.ts_x[slot], p.ts_y[slot], p.ts_z[slot]};
  b.d0 = p.d0[slot];
  if (b.d0 > 0.0) {
    b.damage = p.damage[slot];
    b.dmax = p.dmax[slot];
    b.t0 = p.t0[slot];
    b.gc = p.gc[slot];
  } else {
    b.damage = b.dmax = b.t0 = b.gc = 0.0;
  }
  return b;
}

/// Writes back what changed of a bond loaded as `was` (loadBond). The
/// damage record (damage, dmax, d0, t0, gc) changes only while a bond
/// softens, so an elastic bond writes 7 doubles instead of 12. Memory ends
/// as if all 12 were written: an undamaged record that stays zero is not
/// written (memory holds those zeros, or values no model reads before
/// writing them), one that changes is written whole. `other_slot`: `was`
/// came from the partner's copy (kernels/bond_copies.hpp), so this slot is
/// a step behind and a damaged record is written whole (an undamaged one
/// is undamaged in both copies: damage never heals).
ICEDEM_HD ICEDEM_INLINE void storeBond(const ParticleView& p, int slot, const BondState& was,
                                       const BondState& b, bool other_slot = false) {
  p.us_x[slot] = b.us.x;
  p.us_y[slot] = b.us.y;
  p.us_z[slot] = b.us.z;
  p.tn[slot] = b.tn;
  p.ts_x[slot] = b.ts.x;
  p.ts_y[slot] = b.ts.y;
  p.ts_z[slot] = b.ts.z;
  if (was.d0 > 0.0 && !other_slot) {
    if (b.damage != was.damage) p.damage[slot] = b.damage;
    if (b.dmax != was.dmax) p.dmax[slot] = b.dmax;
    if (b.d0 != was.d0) p.d0[slot] = b.d0;
    if (b.t0 != was.t0) p.t0[slot] = b.t0;
    if (b.gc != was.gc) p.gc[slot] = b.gc;
  } else if (was.d0 > 0.0 || b.d0 != 0.0 || b.damage != 0.0 || b.dmax != 0.0 || b.t0 != 0.0 ||
             b.gc != 0.0) {
    p.damage[slot] = b.damage;
    p.dmax[slot] = b.dmax;
    p.d0[slot] = b.d0;
    p.t0[slot] = b.t0;
    p.gc[slot] = b.gc;
  }
}

/// Geometry and relative motion of a pair in canonical order: n from a to b,
/// velocities of the material points at the contact point (radius r each).
/// Over R = double, or two pairs at a time on the CPU (lanes::Double2).
template <class R>
struct PairKinematicsT {
  Vec3T<R> n;
  R dist;
  Vec3T<R> v_rel;  ///< b's contact point minus a's [m/s]
  Vec3T<R> w_rel;  ///< wb - wa [rad/s]
  R spin_n;        ///< mean spin about n, n . (wa + wb) / 2 [rad/s]
};
using PairKinematics = PairKinematicsT<double>;

/// From the two bodies' positions x, velocities v and spins w.
template <class R>
ICEDEM_HD ICEDEM_INLINE PairKinematicsT<R> pairKinematicsOf(Vec3T<R> xa, Vec3T<R> xb, Vec3T<R> va,
                                                            Vec3T<R> vb, Vec3T<R> wa, Vec3T<R> wb,
                                                            double r) {
  PairKinematicsT<R> k;
  const Vec3T<R> d = xb - xa;
  k.dist = norm(d);
  k.n = (1.0 / k.dist) * d;
  k.v_rel = (vb + cross(wb, (-r) * k.n)) - (va + cross(wa, r * k.n));
  k.w_rel = wb - wa;
  k.spin_n = 0.5 * dot(wa + wb, k.n);
  return k;
}

template <class Loads = PlainLoads>
ICEDEM_HD ICEDEM_INLINE PairKinematics pairKinematics(const ParticleView& p, int a, int b,
                                                      double r) {
  return pairKinematicsOf(positionOf<Loads>(p, a), positionOf<Loads>(p, b), velocityOf<Loads>(p, a),
                          velocityOf<Loads>(p, b), spinOf<Loads>(p, a), spinOf<Loads>(p, b), r);
}

ICEDEM_HD ICEDEM_INLINE void storeForceAndTorque(const ParticleView& p, int i, const Vec3& f,
                                                 const Vec3& t) {
  p.fx[i] = f.x;
  p.fy[i] = f.y;
  p.fz[i] = f.z;
  p.tx[i] = t.x;
  p.ty[i] = t.y;
  p.tz[i] = t.z;
}

/// The run's failure law on a bond's undamaged stresses and openings
/// (physics.md §5): updates the damage record of `st` (hybrid) and returns
/// the failure, kFailNone while the bond holds.
ICEDEM_HD ICEDEM_INLINE int bondFailure(const StepParams& s, BondState& st, double sigma,
                                        double tau, double sigma_c, double open_n, double open_s) {
  return s.failure == FailureLaw::Hybrid
             ? s.hybrid_failure.update(st, sigma, tau, sigma_c, open_n, open_s)
             : s.mohr_coulomb.failure(sigma, tau, sigma_c);
}

/// One bond's step in canonical order (a = lower gid) from the state in
/// `slot` (the bond's slot of a or of b): the state before (`was`, as
/// loadBond gave it) and after (`st`), the failure (returned, kFailNone
/// when the bond holds) and, when it holds, its forces `F`. The
/// per-particle sum (BondForceSum) and the CPU's once-per-pair pass
/// (kernels/pair_forces.hpp) both evaluate a bond through it. The results
/// go to the caller's variables rather than one returned struct: ~35
/// doubles in one aggregate are more than GCC breaks into registers, so it
/// kept them on the stack, stored field by field and read back wider (a
/// store-forwarding stall, ~9 % of the CPU's bond pass).
// Inlined on the host too: through memory, its ~35 doubles cost more than
// the call saves.
#if defined(__CUDACC__)
#define ICEDEM_PAIR_INLINE ICEDEM_INLINE
#else
#define ICEDEM_PAIR_INLINE inline __attribute__((always_inline))
#endif
template <class Loads = PlainLoads>
ICEDEM_HD ICEDEM_PAIR_INLINE int stepBond(const ParticleView& p, const StepParams& s, int a, int b,
                                          int slot, BondState& was, BondState& st, BondForces& F) {
  const PairKinematics q = pairKinematics<Loads>(p, a, b, s.radius);
  was = loadBond(p, slot);
  st = was;
  const BondLoad L = parallelBond(s.bond, q.n, q.dist, q.v_rel, q.w_rel, st, s.dt, q.spin_n);
  const int failure = bondFailure(s, st, L.sigma, L.tau, L.sigma_c, L.open_n, L.open_s);
  if (failure == kFailNone) F = bondForces(L, st.damage, s.radius, s.radius, q.n);
  return failure;
}

/// The contact slot of particle i that holds partner gj, or -1; `free_c`
/// gets the first empty slot before it (all slots when there is none).
ICEDEM_HD ICEDEM_INLINE int findContactSlot(const ParticleView& p, int i, int64_t gj, int& free_c) {
  free_c = -1;
  for (int m = 0; m < kMaxContacts; ++m) {
    const int64_t pm = p.contact_partner[contactSlot(p, i, m)];
    if (pm == gj) return m;
    if (pm < 0 && free_c < 0) free_c = m;
  }
  return -1;
}

/// Frees the contact slots of particle i not in `seen` (pairs that stopped
/// touching). An empty slot already holds partner -1 and zero displacement,
/// so only occupied ones are written (the same memory, 32 bytes less
/// traffic an empty slot).
ICEDEM_HD ICEDEM_INLINE void freeUnseenContacts(const ParticleView& p, int i, unsigned seen) {
  for (int m = 0; m < kMaxContacts; ++m) {
    if (seen & (1u << m)) continue;
    const int slot = contactSlot(p, i, m);
    if (p.contact_partner[slot] < 0) continue;
    p.contact_partner[slot] = -1;
    p.cs_x[slot] = 0.0;
    p.cs_y[slot] = 0.0;
    p.cs_z[slot] = 0.0;
  }
}

/// Steps 3-5 of a particle's force, after its pairs: the pile, water and
/// the boundary rows, added to f, t and fn_sum; writes the particle's pile
/// outputs and pile-contact history.
ICEDEM_HD ICEDEM_INLINE void addPileWaterBoundary(const ParticleView& p, const StepParams& s, int i,
                                                  Vec3& f, Vec3& t, double& fn_sum) {
  const double r = s.radius;
  const Vec3 xi = positionOf(p, i), vi = velocityOf(p, i), wi = spinOf(p, i);

  // 3. The pile (physics.md §8).
  double pfx = 0.0, pfy = 0.0, pmz = 0.0;
  int touch = 0;
  {
    const PileKinematics pile = pileKinematics(*s.pile);
    const PileGap g = pileGap(pile, xi, r);
    Vec3 ds{p.pds_x[i], p.pds_y[i], p.pds_z[i]};
    if (g.overlap > 0.0) {
      const PileContactLoad L = pileContact(s.pile_contact, pile, g, xi, r, vi, wi, ds, s.dt);
      f += L.force;
      t += L.torque;
      pfx = L.on_pile.x;
      pfy = L.on_pile.y;
      pmz = L.mz;
      touch = 1;
      fn_sum += norm(L.force);
    } else {
      ds = {0.0, 0.0, 0.0};
    }
    p.pds_x[i] = ds.x;
    p.pds_y[i] = ds.y;
    p.pds_z[i] = ds.z;
  }

  // 4. Water: buoyancy, drag and drag moment (eq. 2).
  const HydroLoad h = hydroLoad(s.water, r, xi, vi, wi, Vec3{s.current_speed, 0.0, 0.0});
  f += h.force;
  t += h.torque;

  // 5. Far-field boundary rows: y and z held to the reference lattice
  // position by the bonds' spring and damper (physics.md §7).
  if (p.flags[i] & kFlagBoundary) {
    f.y += -s.boundary_kn * (xi.y - p.y0[i]) - s.boundary_cn * vi.y;
    f.z += -s.boundary_kn * (xi.z - p.z0[i]) - s.boundary_cn * vi.z;
  }
  p.pile_fx[i] = pfx;
  p.pile_fy[i] = pfy;
  p.pile_mz[i] = pmz;
  p.pile_touch[i] = touch;
}

/// First half of a particle's force: gravity and its parallel bonds. It
/// leaves the partial sums in fx..tz (exact doubles), the failures and the
/// missing partners; ContactForceSum adds the rest. The GPU may run the two
/// halves as two kernels (fewer registers each); the sum is formed in the
/// same order either way, so the results are the same bit for bit.
template <class Loads = PlainLoads>
struct BondForceSumT {
  ParticleView p;
  StepParams s;

  ICEDEM_HD void operator()(int i) const {
    Vec3 f{0.0, 0.0, -s.mass * s.gravity};
    Vec3 t{0.0, 0.0, 0.0};
    int fails = 0, missing = 0;

    // 1. Parallel bonds, in slot order (fixed at lattice build, moves with the particle).
    // With Loads::kReadAhead the next slot's status, partner and pair code
    // are loaded before this bond is evaluated, so their latency overlaps
    // its work (safe: a bond writes only its own slot's status; the same
    // values). With Loads::kPrefetch they are loaded two slots ahead, and
    // the next bond's partner data and state are prefetched (no registers
    // held, nothing read into the sums) while this one is evaluated; with
    // Loads::kPrefetchState the next bond's state alone.
    [[maybe_unused]] int status_next = 0, local_next = 0, pair_next = 0, status_after = 0,
                         local_after = 0, pair_after = 0;
    if constexpr (Loads::kReadAhead) {
      status_next = p.bond_status[bondSlot(p, i, 0)];
      local_next = Loads::at(p.bond_local, bondSlot(p, i, 0));
      pair_next = Loads::at(p.bond_pair, bondSlot(p, i, 0));
    }
    if constexpr (Loads::kPrefetch) {
      status_after = p.bond_status[bondSlot(p, i, 1)];
      local_after = Loads::at(p.bond_local, bondSlot(p, i, 1));
      pair_after = Loads::at(p.bond_pair, bondSlot(p, i, 1));
    }
    // Where bond slot k + 1 will read its state (for the prefetches).
    [[maybe_unused]] const auto next_source = [&](int k1, int j1, int pair1) {
      const int own = bondSlot(p, i, k1);
      return j1 < 0 ? own : bondStateSource(p, bondCopyRole(pair1, p.bond_parity), own, j1, pair1);
    };
    for (int k = 0; k < kMaxBonds; ++k) {
      const int slot = bondSlot(p, i, k);
      int j, pair;
      if constexpr (Loads::kPrefetch) {
        // Slot k's status and partner arrived a bond ago, slot k + 1's then
        // too: its addresses are known, so the prefetch waits on nothing.
        const int status = status_next;
        j = local_next;
        pair = pair_next;
        status_next = status_after;
        local_next = local_after;
        pair_next = pair_after;
        if (k + 2 < kMaxBonds) {
          status_after = p.bond_status[bondSlot(p, i, k + 2)];
          local_after = Loads::at(p.bond_local, bondSlot(p, i, k + 2));
          pair_after = Loads::at(p.bond_pair, bondSlot(p, i, k + 2));
        }
        if (k + 1 < kMaxBonds && status_next == kBondIntact && local_next >= 0)
          Loads::prefetchBond(p, next_source(k + 1, local_next, pair_next), local_next);
        if (status != kBondIntact) continue;
      } else if constexpr (Loads::kReadAhead) {
        const int status = status_next;
        j = local_next;
        pair = pair_next;
        if (k + 1 < kMaxBonds) {
          status_next = p.bond_status[bondSlot(p, i, k + 1)];
          local_next = Loads::at(p.bond_local, bondSlot(p, i, k + 1));
          pair_next = Loads::at(p.bond_pair, bondSlot(p, i, k + 1));
          if constexpr (Loads::kPrefetchState)
            Loads::prefetchState(p, next_source(k + 1, local_next, pair_next));
        }
        if (status != kBondIntact) continue;
      } else {
        if (p.bond_status[slot] != kBondIntact) continue;
        j = Loads::at(p.bond_local, slot);
        pair = Loads::at(p.bond_pair, slot);
      }
      if (j < 0) {
        ++missing;
        continue;
      }
      // The pair code holds gid order (ResolveBondPartners): no partner gid load.
      const bool i_is_a = (pair & kBondPairLower) != 0;
      const BondCopyRole role = bondCopyRole(pair, p.bond_parity);
      BondState was, st;
      BondForces F;
      const int failure = stepBond<Loads>(p, s, i_is_a ? i : j, i_is_a ? j : i,
                                          bondStateSource(p, role, slot, j, pair), was, st, F);
      if (role.stores()) storeBond(p, slot, was, st, !role.reads_own);
      if (failure != kFailNone) {
        // Irreversible; counted once, by the lower gid, with its cause.
        p.bond_status[slot] = role.brokenStatus();
        if (i_is_a) fails = tallyFailure(fails, failure);
        continue;
      }
      if (i_is_a) {
        f += F.force_a;
        t += F.torque_a;
      } else {
        f -= F.force_a;
        t += F.torque_b;
      }
    }

    storeForceAndTorque(p, i, f, t);
    p.failures[i] = fails;
    p.missing[i] = missing;
  }
};

/// Second half, after BondForceSum: contacts, the pile, water and the
/// boundary rows, added to the partial sums in fx..tz.
template <class Loads = PlainLoads>
struct ContactForceSumT {
  ParticleView p;
  StepParams s;

  ICEDEM_HD void operator()(int i) const {
    const double r = s.radius;
    const int64_t gi = Loads::at(p.gid, i);
    Vec3 f{p.fx[i], p.fy[i], p.fz[i]};
    Vec3 t{p.tx[i], p.ty[i], p.tz[i]};
    int overflow = 0;

    // 2. Contacts, every touching pair (bonded or not), neighbours in gid
    // order. Shear history is looked up by the partner's gid; slots of pairs
    // no longer touching are freed at the end.
    unsigned seen = 0u;
    double fn_sum = 0.0;
    const int nn = Loads::at(p.nbr_count, i);
    for (int k = 0; k < nn; ++k) {
      const int j = Loads::at(p.nbr, neighborSlot(p, i, k));
      const int64_t gj = Loads::at(p.gid, j);
      const bool i_is_a = gi < gj;
      // Cheap rejection first: most listed neighbours do not touch. The test
      // uses the canonical difference so both sides agree on touching.
      const int a = i_is_a ? i : j, b = i_is_a ? j : i;
      const double ddx = Loads::at(p.x, b) - Loads::at(p.x, a),
                   ddy = Loads::at(p.y, b) - Loads::at(p.y, a),
                   ddz = Loads::at(p.z, b) - Loads::at(p.z, a);
      if (!(ddx * ddx + ddy * ddy + ddz * ddz < 4.0 * r * r)) continue;
      const PairKinematics kin = pairKinematics<Loads>(p, a, b, r);
      const double overlap = 2.0 * r - kin.dist;
      if (!(overlap > 0.0)) continue;
      int free_c;
      int c = findContactSlot(p, i, gj, free_c);
      Vec3 ds{0.0, 0.0, 0.0};
      if (c >= 0) {
        const int slot = contactSlot(p, i, c);
        ds = {p.cs_x[slot], p.cs_y[slot], p.cs_z[slot]};
      }
      const ContactResult cr =
          linearContact(s.ice_contact, overlap, kin.n, r, r, kin.v_rel, ds, s.dt);
      if (i_is_a) {
        f += cr.force_a;
        t += cr.torque_a;
      } else {
        f -= cr.force_a;
        t += cr.torque_b;
      }
      fn_sum += cr.fn;
      if (c < 0) c = free_c;
      if (c < 0) {
        ++overflow;  // no slot: the history restarts next step (reported)
        continue;
      }
      const int slot = contactSlot(p, i, c);
      p.contact_partner[slot] = gj;
      p.cs_x[slot] = ds.x;
      p.cs_y[slot] = ds.y;
      p.cs_z[slot] = ds.z;
      seen |= (1u << c);
    }
    // Free the slots of pairs that stopped touching.
    freeUnseenContacts(p, i, seen);
    addPileWaterBoundary(p, s, i, f, t, fn_sum);

    storeForceAndTorque(p, i, f, t);
    p.overflow[i] = overflow;
    p.contact_force[i] = fn_sum;
  }
};

/// The whole force on one owned particle: both halves in order.
template <class Loads = PlainLoads>
struct ComputeForcesT {
  ParticleView p;
  StepParams s;

  ICEDEM_HD void operator()(int i) const {
    BondForceSumT<Loads>{p, s}(i);
    ContactForceSumT<Loads>{p, s}(i);
  }
};

using BondForceSum = BondForceSumT<>;
using ContactForceSum = ContactForceSumT<>;
using ComputeForces = ComputeForcesT<>;

}  // namespace icedem
