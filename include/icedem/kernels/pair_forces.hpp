#pragma once
/// \file pair_forces.hpp
/// The CPU's force evaluation: each pair once per rank, then a per-particle
/// gather, with the same bits as ComputeForces (kernels/forces.hpp), which
/// evaluates every pair from both of its particles.
///
/// How the bits stay those of ComputeForces, on any number of ranks:
/// - A pair is evaluated through the same functions (stepBond,
///   pairKinematics, linearContact) in canonical order (a = lower gid), from
///   the same inputs, so its result is the one either particle would compute.
/// - The pair pass writes each end's contribution (the force and torque on
///   that particle: +force_a or -force_a, which is exact) into a slot of that
///   end: bonds into a per-bond-slot record, contacts into a record the end's
///   neighbour slot points to. It adds nothing.
/// - The gather then sums, for each particle, gravity, its bond slots in slot
///   order and its touching neighbours in neighbour (gid) order, then the
///   pile, water and boundary rows: the additions ComputeForces makes, in its
///   order, of the same terms. Which particle, rank or pass evaluated a pair
///   does not enter the sums.
/// - The bond state is in both ends' slots (ARCHITECTURE.md): the pass loads
///   the evaluating end's copy (both copies are the same bits) and stores the
///   result into both, as each end would have stored it; a break is written
///   to both slots. Contact histories stay keyed by gid in each end's slots:
///   the pass reads each end's copy and, in the rare case the two differ (one
///   end had no free slot, so its history restarted), evaluates each end from
///   its own copy; the gather files the new history into the end's slots in
///   neighbour order, as ComputeForces does, so slot numbers are the same.
/// - A pair whose partner is a ghost, or not listed back by its partner, is
///   one-sided: only the owned, listing end gets its result (the other rank,
///   or nobody, evaluates the other end), as before.
/// The pair lists are built with the neighbour lists (PairLists).
///
/// The fused sweep (FusedForces, ICEDEM_CPU_FUSED=1, the default): the same
/// passes and gather, interleaved over blocks of particles. The owned
/// particles in (part, index) order are the evaluator positions; for each
/// block of positions the sweep evaluates the bond pairs, then the contact
/// pairs the block's particles list, then gathers the block's particles.
/// The two-pass path writes every record of the rank before any is read
/// back; the sweep reads a record back within a block and a few hundred
/// positions (a lattice neighbour's index) of writing it, from the cache.
/// Why a particle can be gathered once the pairs of its own position are
/// evaluated, with the same bits as after all pairs:
/// - What its gather reads: the records, status and causes of its bond
///   slots, written by the bond pairs it is e0 of (slot s0) or two-sided e1
///   of (s1); the contact records its neighbour slots point to (nbr_end:
///   the pairs it is e0 or two-sided e1 of). A two-sided pair is listed by
///   its end of lower position (PairLists::build), a one-sided one by the
///   particle itself: all are evaluated at its position or before. (So the
///   last position among its pairs, "hi", is always its own: buckets of
///   particles by hi would be one particle each.)
/// - What its gather writes: its force, torque, counts, contact force, pile
///   outputs and pile history (no pair pass reads them), its contact slots
///   and its slots' causes (read and written only by the pairs above,
///   already evaluated). A later pair that has it as a one-sided e1 (the
///   partner lists it, it does not list the partner back) reads only its
///   gid, position, velocity and spin, which no gather writes.
/// - Bond and contact passes share nothing (bond slots against contact
///   slots and records), so interleaving them changes no input; contact
///   records are handed out in another order, which is storage only.
/// Each particle's sum is thus the same terms added in the same order.
/// Threads (forEachHost's rule: more than kHostParallelMin positions): the
/// positions [first, last) of a call are cut into contiguous chunks
/// [a, b), one a thread. Phase 1: each chunk sweeps its positions block by
/// block and gathers order[k] after its block's pairs unless lo[k] < a
/// (lo: the lowest position among the pairs its gather reads), which means
/// a pair it reads is another chunk's (for the first chunk, positions
/// before `first` count as done: the Halo call follows the Interior call);
/// a barrier; phase 2: each chunk gathers those it deferred. Each particle
/// has one position, in one chunk, where it is gathered in exactly one of
/// the two phases, for any number of chunks. No race: a particle gathered
/// in phase 1 has every pair that reads or writes what its gather touches
/// in [lo[k], k], inside its own chunk, evaluated before by the same
/// thread; concurrent pairs write disjoint slots and records (the record
/// counter is atomic), as in the two-pass path. Chunks run one after
/// another (too few positions for threads, or a test's count) go last to
/// first, so that a particle gathered before an earlier chunk's pair would
/// show in the tests as a wrong sum rather than pass by luck.
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/kernels/bond_lanes.hpp"
#include "icedem/kernels/forces.hpp"
#include "icedem/kernels/pair_records.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {

/// A pair-pass body run over pairs [offset, offset + n) of a list.
template <class Body>
struct OffsetBy {
  int offset;
  Body body;
  void operator()(int k) const { body(offset + k); }
};

/// Evaluates bonded pair k once: both ends' state, status and contribution.
struct BondPairPass {
  ParticleView p;
  StepParams s;
  PairView q;
  void operator()(int k) const {
    const BondPair b = q.bond_pairs[k];
    if (p.bond_status[b.s0] != kBondIntact) return;  // broke in an earlier step
    const bool e0_is_a = p.gid[b.e0] < p.gid[b.e1];
    BondState was, st;
    BondForces F;
    const int failure =
        stepBond(p, s, e0_is_a ? b.e0 : b.e1, e0_is_a ? b.e1 : b.e0, b.s0, was, st, F);
    finish(b, e0_is_a, failure, was, st, F);
  }

  /// Bonded pairs k and k + 1 at once, with the same bits as one at a time
  /// (core/packed_double.hpp: each lane runs the scalar operations): the two
  /// pairs' kinematics and the bond law (stepBond's pairKinematics and
  /// parallelBond, the same templates) in the two lanes of packed doubles,
  /// then each bond's failure law and stores as operator() makes them. The
  /// bond law is one long dependent chain (five square roots, five
  /// divisions); two independent bonds in one instruction stream overlap
  /// their chains. The two pairs share no slot, so evaluating them together
  /// is evaluating them in turn. A pair already broken leaves both to
  /// operator().
  void two(int k) const {
    const BondPair b0 = q.bond_pairs[k], b1 = q.bond_pairs[k + 1];
    if (p.bond_status[b0.s0] != kBondIntact || p.bond_status[b1.s0] != kBondIntact) {
      (*this)(k);
      (*this)(k + 1);
      return;
    }
    using lanes::Double2;
    const bool a0 = p.gid[b0.e0] < p.gid[b0.e1], a1 = p.gid[b1.e0] < p.gid[b1.e1];
    const int i0 = a0 ? b0.e0 : b0.e1, j0 = a0 ? b0.e1 : b0.e0;
    const int i1 = a1 ? b1.e0 : b1.e1, j1 = a1 ? b1.e1 : b1.e0;
    const PairKinematicsT<Double2> kin =
        pairKinematicsOf(lanes::pack(positionOf(p, i0), positionOf(p, i1)),
                         lanes::pack(positionOf(p, j0), positionOf(p, j1)),
                         lanes::pack(velocityOf(p, i0), velocityOf(p, i1)),
                         lanes::pack(velocityOf(p, j0), velocityOf(p, j1)),
                         lanes::pack(spinOf(p, i0), spinOf(p, i1)),
                         lanes::pack(spinOf(p, j0), spinOf(p, j1)), s.radius);
    const BondState was0 = loadBond(p, b0.s0), was1 = loadBond(p, b1.s0);
    BondStateT<Double2> st2;  // the law reads and advances the deformation only
    st2.us = lanes::pack(was0.us, was1.us);
    st2.tn = Double2::of(was0.tn, was1.tn);
    st2.ts = lanes::pack(was0.ts, was1.ts);
    const BondLoadT<Double2> L =
        parallelBond(s.bond, kin.n, kin.dist, kin.v_rel, kin.w_rel, st2, s.dt, kin.spin_n);
    BondState st0 = was0, st1 = was1;
    st0.us = lanes::lane(st2.us, 0);
    st1.us = lanes::lane(st2.us, 1);
    st0.tn = st2.tn.lane0();
    st1.tn = st2.tn.lane1();
    st0.ts = lanes::lane(st2.ts, 0);
    st1.ts = lanes::lane(st2.ts, 1);
    const int f0 = bondFailure(s, st0, L.sigma.lane0(), L.tau.lane0(), L.sigma_c.lane0(),
                               L.open_n.lane0(), L.open_s.lane0());
    const int f1 = bondFailure(s, st1, L.sigma.lane1(), L.tau.lane1(), L.sigma_c.lane1(),
                               L.open_n.lane1(), L.open_s.lane1());
    BondForces F0, F1;
    if (f0 == kFailNone && f1 == kFailNone) {
      const BondForcesT<Double2> F =
          bondForces(L, Double2::of(st0.damage, st1.damage), s.radius, s.radius, kin.n);
      F0 = lanes::lane(F, 0);
      F1 = lanes::lane(F, 1);
    } else if (f0 == kFailNone) {
      F0 = bondForces(lanes::lane(L, 0), st0.damage, s.radius, s.radius, lanes::lane(kin.n, 0));
    } else if (f1 == kFailNone) {
      F1 = bondForces(lanes::lane(L, 1), st1.damage, s.radius, s.radius, lanes::lane(kin.n, 1));
    }
    finish(b0, a0, f0, was0, st0, F0);
    finish(b1, a1, f1, was1, st1, F1);
  }

#if defined(__AVX__)
  /// Bonded pairs k .. k + 3 at once in the four lanes of lanes::Double4,
  /// with the same bits as one at a time (core/packed_double.hpp), as two() does for
  /// two. Compiled only where the translation unit is built for AVX
  /// (src/cpu/fused_sweep_avx2.cpp, -mavx2): elsewhere the 256-bit vectors
  /// would be two SSE2 halves, measured no faster than two() (four as two
  /// halves, docs/benchmarks.md "Contact slots found from the last
  /// gather"). With 256-bit instructions the law's divisions and square
  /// roots go four to an instruction (docs/benchmarks.md "Bonds four at a
  /// time"). A pair already broken among the four leaves them to two().
  void four(int k) const {
    BondPair b[4];
    for (int u = 0; u < 4; ++u) b[u] = q.bond_pairs[k + u];
    if (p.bond_status[b[0].s0] != kBondIntact || p.bond_status[b[1].s0] != kBondIntact ||
        p.bond_status[b[2].s0] != kBondIntact || p.bond_status[b[3].s0] != kBondIntact) {
      two(k);
      two(k + 2);
      return;
    }
    using lanes::Double4;
    bool a[4];
    int i[4], j[4];
    for (int u = 0; u < 4; ++u) {
      a[u] = p.gid[b[u].e0] < p.gid[b[u].e1];
      i[u] = a[u] ? b[u].e0 : b[u].e1;
      j[u] = a[u] ? b[u].e1 : b[u].e0;
    }
    const PairKinematicsT<Double4> kin = pairKinematicsOf(
        lanes::pack(positionOf(p, i[0]), positionOf(p, i[1]), positionOf(p, i[2]),
                    positionOf(p, i[3])),
        lanes::pack(positionOf(p, j[0]), positionOf(p, j[1]), positionOf(p, j[2]),
                    positionOf(p, j[3])),
        lanes::pack(velocityOf(p, i[0]), velocityOf(p, i[1]), velocityOf(p, i[2]),
                    velocityOf(p, i[3])),
        lanes::pack(velocityOf(p, j[0]), velocityOf(p, j[1]), velocityOf(p, j[2]),
                    velocityOf(p, j[3])),
        lanes::pack(spinOf(p, i[0]), spinOf(p, i[1]), spinOf(p, i[2]), spinOf(p, i[3])),
        lanes::pack(spinOf(p, j[0]), spinOf(p, j[1]), spinOf(p, j[2]), spinOf(p, j[3])), s.radius);
    BondState was[4], st[4];
    for (int u = 0; u < 4; ++u) was[u] = loadBond(p, b[u].s0);
    BondStateT<Double4> s4;
    s4.us = lanes::pack(was[0].us, was[1].us, was[2].us, was[3].us);
    s4.tn = Double4::of(was[0].tn, was[1].tn, was[2].tn, was[3].tn);
    s4.ts = lanes::pack(was[0].ts, was[1].ts, was[2].ts, was[3].ts);
    const BondLoadT<Double4> L =
        parallelBond(s.bond, kin.n, kin.dist, kin.v_rel, kin.w_rel, s4, s.dt, kin.spin_n);
    int f[4];
    bool all = true;
    for (int u = 0; u < 4; ++u) {
      st[u] = was[u];
      st[u].us = lanes::lane(s4.us, u);
      st[u].tn = s4.tn.v[u];
      st[u].ts = lanes::lane(s4.ts, u);
      f[u] = bondFailure(s, st[u], L.sigma.v[u], L.tau.v[u], L.sigma_c.v[u], L.open_n.v[u],
                         L.open_s.v[u]);
      all = all && f[u] == kFailNone;
    }
    BondForces F[4];
    if (all) {
      const BondForcesT<Double4> G =
          bondForces(L, Double4::of(st[0].damage, st[1].damage, st[2].damage, st[3].damage),
                     s.radius, s.radius, kin.n);
      for (int u = 0; u < 4; ++u) F[u] = lanes::lane(G, u);
    } else {
      for (int u = 0; u < 4; ++u)
        if (f[u] == kFailNone) {
          F[u] = bondForces(lanes::lane(L, u), st[u].damage, s.radius, s.radius,
                            lanes::lane(kin.n, u));
        }
    }
    for (int u = 0; u < 4; ++u) finish(b[u], a[u], f[u], was[u], st[u], F[u]);
  }
#endif

  /// Stores one evaluated bond: each end's contribution when it holds, the
  /// state into both ends' slots, a break into both.
  ICEDEM_PAIR_INLINE void finish(const BondPair& b, bool e0_is_a, int failure, const BondState& was,
                                 const BondState& st, const BondForces& F) const {
    if (failure == kFailNone) {
      // a gets (force_a, torque_a), b (-force_a, torque_b): negation is
      // exact. Stored from registers, one branch per order: a select between
      // two BondEnd values went through the stack and was read back wider
      // than it was written (a store-forwarding stall), as stepBond's
      // returned struct was. Before the state's stores: F is live less long.
      BondEnd& r0 = q.bond_end[b.s0];
      BondEnd* r1 = b.s1 >= 0 ? &q.bond_end[b.s1] : nullptr;
      if (e0_is_a) {
        r0.f = F.force_a;
        r0.t = F.torque_a;
        if (r1) {
          r1->f = -F.force_a;
          r1->t = F.torque_b;
        }
      } else {
        r0.f = -F.force_a;
        r0.t = F.torque_b;
        if (r1) {
          r1->f = F.force_a;
          r1->t = F.torque_a;
        }
      }
    }
    storeBond(p, b.s0, was, st);
    if (b.s1 >= 0) storeBond(p, b.s1, was, st);
    if (failure != kFailNone) {
      // Irreversible; the gather counts it once, at the lower gid.
      p.bond_status[b.s0] = kBondBroken;
      q.bond_fail[b.s0] = static_cast<int8_t>(failure);
      if (b.s1 >= 0) {
        p.bond_status[b.s1] = kBondBroken;
        q.bond_fail[b.s1] = static_cast<int8_t>(failure);
      }
    }
  }
};

/// The history particle i (end `end` of its pair) keeps for partner gj (zero
/// without a slot) and the slot holding it (-1), found from the end's hint:
/// the hint is what the end's last gather filed, and nothing writes a
/// particle's contact slots between its gather and the next step's pair
/// pass but the rebuild, which resets the hints (kHintUnknown: search the
/// slots, as findContactSlot). So kHintAbsent means no slot holds gj, and a
/// slot hint means that slot holds gj with the history the gather filed
/// there, which is the `ds` of the pair's record of the last evaluation
/// (`prev_rc`, the pair's contact_rec then): read from there, one record in
/// the order the pass wrote them, instead of a slot's partner and three
/// history components in four arrays (a particle's 16 slots each; the
/// pass's most waited-on loads, docs/benchmarks.md "Contact histories from
/// the last records"). The same bits: the gather copied them from that
/// record. Without last records (the first step after a copy of the lists)
/// the slot is read and checked, and a hint that does not hold gj (it
/// cannot happen) falls back on the search.
inline Vec3 contactHistory(const ParticleView& p, const PairView& q, int i, int64_t gj, int8_t hint,
                           int32_t prev_rc, int end, int32_t& slot) {
  if (hint == kHintAbsent) {
    slot = -1;
    return {0.0, 0.0, 0.0};
  }
  if (hint >= 0 && q.prev_records && prev_rc >= 0) {
    slot = hint;
    return q.prev_records[(prev_rc >> 1) + ((prev_rc & 1) ? end : 0)].ds;
  }
  if (hint >= 0 && p.contact_partner[contactSlot(p, i, hint)] == gj) {
    slot = hint;
  } else {
    int free_c;
    slot = findContactSlot(p, i, gj, free_c);
  }
  if (slot < 0) return {0.0, 0.0, 0.0};
  const int cq = contactSlot(p, i, slot);
  return {p.cs_x[cq], p.cs_y[cq], p.cs_z[cq]};
}

inline bool sameBits(const Vec3& u, const Vec3& v) {
  // Bit patterns, not values: -0.0 and 0.0 must not be taken for each other.
  const double a[3] = {u.x, u.y, u.z}, b[3] = {v.x, v.y, v.z};
  for (int d = 0; d < 3; ++d) {
    uint64_t x, y;
    __builtin_memcpy(&x, &a[d], 8);
    __builtin_memcpy(&y, &b[d], 8);
    if (x != y) return false;
  }
  return true;
}

/// Evaluates listed pair k once if it touches (ComputeForces' test, in
/// canonical order), into one record (two if the ends' histories differ).
struct ContactPairPass {
  ParticleView p;
  StepParams s;
  PairView q;
  void operator()(int k) const {
    const ContactPair c = q.contact_pairs[k];
    const int64_t g0 = p.gid[c.e0], g1 = p.gid[c.e1];
    const bool e0_is_a = g0 < g1;
    const int a = e0_is_a ? c.e0 : c.e1, b = e0_is_a ? c.e1 : c.e0;
    const double r = s.radius;
    const double ddx = p.x[b] - p.x[a], ddy = p.y[b] - p.y[a], ddz = p.z[b] - p.z[a];
    const int32_t prev_rc = q.contact_rec[k];  // the last evaluation's (contactHistory)
    q.contact_rec[k] = -1;
    if (!(ddx * ddx + ddy * ddy + ddz * ddz < 4.0 * r * r)) return;
    const PairKinematics kin = pairKinematics(p, a, b, r);
    const double overlap = 2.0 * r - kin.dist;
    if (!(overlap > 0.0)) return;
    int32_t slot0, slot1 = -1;
    const Vec3 ds0 = contactHistory(p, q, c.e0, g1, q.contact_hint[2 * k], prev_rc, 0, slot0);
    Vec3 ds1 = ds0;
    if (c.two_sided)
      ds1 = contactHistory(p, q, c.e1, g0, q.contact_hint[2 * k + 1], prev_rc, 1, slot1);
    const bool diverged = !sameBits(ds0, ds1);
    const int32_t need = diverged ? 2 : 1;
    // One atomic add (OpenMP threads share the counter; relaxed order: the
    // records are read after the pass's implicit barrier).
    const int32_t rec = __atomic_fetch_add(q.record_count, need, __ATOMIC_RELAXED);
    // Records are handed out in no fixed order under OpenMP; they are only
    // storage, found through contact_rec: the sums do not depend on it.
    ContactRecord& o = q.records[rec];
    o.ds = ds0;
    const ContactResult cr =
        linearContact(s.ice_contact, overlap, kin.n, r, r, kin.v_rel, o.ds, s.dt);
    o.force_a = cr.force_a;
    o.torque_a = cr.torque_a;
    o.torque_b = cr.torque_b;
    o.fn = cr.fn;
    o.slot0 = slot0;
    o.slot1 = slot1;
    if (diverged) {
      ContactRecord& o1 = q.records[rec + 1];
      o1.ds = ds1;
      const ContactResult c1 =
          linearContact(s.ice_contact, overlap, kin.n, r, r, kin.v_rel, o1.ds, s.dt);
      o1.force_a = c1.force_a;
      o1.torque_a = c1.torque_a;
      o1.torque_b = c1.torque_b;
      o1.fn = c1.fn;
      o1.slot0 = slot0;
      o1.slot1 = slot1;
    }
    q.contact_rec[k] = 2 * rec + (diverged ? 1 : 0);
  }
};

/// The force on owned particle list[k] (k itself without a list) from the
/// pair passes' records, in ComputeForces' order; then its pile, water and
/// boundary terms. Writes what ComputeForces writes.
struct GatherForces {
  ParticleView p;
  StepParams s;
  PairView q;
  const int32_t* list = nullptr;
  void operator()(int k) const {
    const int i = list ? list[k] : k;
    const int64_t gi = p.gid[i];
    Vec3 f{0.0, 0.0, -s.mass * s.gravity};
    Vec3 t{0.0, 0.0, 0.0};
    int fails = 0, missing = 0, overflow = 0;

    // 1. Bonds in slot order.
    for (int m = 0; m < kMaxBonds; ++m) {
      const int slot = bondSlot(p, i, m);
      const int status = p.bond_status[slot];
      if (status == kBondIntact) {
        if (p.bond_local[slot] < 0) {
          ++missing;
          continue;
        }
        f += q.bond_end[slot].f;
        t += q.bond_end[slot].t;
      } else if (q.bond_fail[slot] != 0) {
        // Broke this step: counted once, by the lower gid, with its cause.
        if (gi < p.bond_partner[slot]) fails = tallyFailure(fails, q.bond_fail[slot]);
        q.bond_fail[slot] = 0;
      }
    }

    // 2. Touching neighbours in neighbour (gid) order; the new histories
    // go into the slots ComputeForces would choose.
    unsigned seen = 0u;
    double fn_sum = 0.0;
    const int nn = p.nbr_count[i];
    for (int m = 0; m < nn; ++m) {
      const int ns = neighborSlot(p, i, m);
      const int32_t pe = q.nbr_end[ns];
      const int32_t rc = q.contact_rec[pe >> 1];
      // Each end's hint is written here only (pe is this particle's end):
      // where this gather files the pair's history, read by the next step's
      // pass (contactHistory).
      int8_t& hint = q.contact_hint[pe];
      if (rc < 0) {
        hint = kHintAbsent;  // apart: freeUnseenContacts frees its slot
        continue;
      }
      const int end = pe & 1;
      const ContactRecord& o = q.records[(rc >> 1) + ((rc & 1) ? end : 0)];
      const bool i_is_a = gi < p.gid[p.nbr[ns]];
      if (i_is_a) {
        f += o.force_a;
        t += o.torque_a;
      } else {
        f -= o.force_a;
        t += o.torque_b;
      }
      fn_sum += o.fn;
      int c = end ? o.slot1 : o.slot0;
      if (c < 0) {
        // A new contact: the first free slot now (earlier neighbours of
        // this gather may have taken some), as ComputeForces picks it.
        for (int u = 0; u < kMaxContacts && c < 0; ++u)
          if (p.contact_partner[contactSlot(p, i, u)] < 0) c = u;
      }
      if (c < 0) {
        ++overflow;  // no slot: the history restarts next step (reported)
        hint = kHintAbsent;
        continue;
      }
      hint = static_cast<int8_t>(c);
      const int cq = contactSlot(p, i, c);
      p.contact_partner[cq] = p.gid[p.nbr[ns]];
      p.cs_x[cq] = o.ds.x;
      p.cs_y[cq] = o.ds.y;
      p.cs_z[cq] = o.ds.z;
      seen |= (1u << c);
    }
    freeUnseenContacts(p, i, seen);
    addPileWaterBoundary(p, s, i, f, t, fn_sum);

    storeForceAndTorque(p, i, f, t);
    p.failures[i] = fails;
    p.missing[i] = missing;
    p.overflow[i] = overflow;
    p.contact_force[i] = fn_sum;
  }
};

/// The fused sweep over evaluator positions (the header's argument): one
/// chunk's two phases.
struct FusedForces {
  ParticleView p;
  StepParams s;
  PairView q;
  FusedSchedule f;
  /// Positions a block: its pairs, then its gathers. 128 positions hold
  /// ~0.3 MB of bond records and states, a core's L2 (AMD EPYC: 512 KB);
  /// measured (docs/benchmarks.md) 32 to 512 gave the same, 2048 lost most
  /// of the gain, and 1 (each particle's pairs, then its gather) was 8-16 %
  /// slower than the two passes: three short loops a particle.
  enum { block = 128 };  // not an inline variable: fused_sweep_avx2.cpp is -fno-weak
  /// Bond pairs a time: 1, 2 (BondPairPass::two) or 4 (BondPairPass::four,
  /// only in the AVX2 build of the sweep: fusedSweepAvx2); ICEDEM_CPU_LANES.
  /// The same bits whichever.
  int lanes = 2;
  /// Phase 1 over positions [a, b), block by block: the block's pairs, then
  /// the gathers of its positions, except those that read a pair below
  /// `done`, another chunk's (`done` is a; the first chunk passes the call's
  /// first position: the pairs before it are an earlier call's, evaluated).
  void sweep(int a, int b, int done) const {
    const BondPairPass bonds{p, s, q};
    const ContactPairPass contacts{p, s, q};
    const GatherForces gather{p, s, q, f.order};
    for (int k0 = a; k0 < b; k0 += block) {
      const int k1 = k0 + block < b ? k0 + block : b;
      int mb = f.bond_at[k0];
      const int eb = f.bond_at[k1];
#if defined(__AVX__)
      if (lanes == 4)
        for (; mb + 3 < eb; mb += 4) bonds.four(mb);
#endif
      if (lanes >= 2)
        for (; mb + 1 < eb; mb += 2) bonds.two(mb);
      for (; mb < eb; ++mb) bonds(mb);
      for (int m = f.contact_at[k0], e = f.contact_at[k1]; m < e; ++m) contacts(m);
      for (int k = k0; k < k1; ++k)
        if (f.lo[k] >= done) gather(k);
    }
  }
  /// Phase 2 over [a, b), after every chunk's phase 1: the deferred gathers.
  void deferred(int a, int b, int done) const {
    const GatherForces gather{p, s, q, f.order};
    for (int k = a; k < b; ++k)
      if (f.lo[k] < done) gather(k);
  }
};

/// The fused sweep's phase 1 (FusedForces::sweep) built for AVX2
/// (src/cpu/fused_sweep_avx2.cpp, -mavx2 -fno-weak), where `lanes` 4 takes
/// the bonds four at a time. Call only where fusedSweepAvx2Runs().
void fusedSweepAvx2(const FusedForces& body, int a, int b, int done);
/// Whether this build has the AVX2 sweep and this processor runs it.
bool fusedSweepAvx2Runs();

}  // namespace icedem
