#pragma once
/// \file bond_copies.hpp
/// A bond's state is kept in the slots of both its particles (the store's
/// layout: slots move with their particle, migrate and go into checkpoints).
/// Every force evaluation reads one copy and writes the updated state; the
/// per-particle force body (kernels/forces.hpp, the GPU's) evaluates each
/// bond twice, once from each end, in canonical order, to the same bits.
///
/// Written by both ends, the two copies cost a bond 2 x 56 bytes of stores a
/// step. With the copies shared (ParticleView::bond_parity >= 0) a bond
/// whose two particles are owned by the rank uses them as a double buffer:
/// in a step of parity 0 both ends read the lower-gid particle's slot and
/// the higher-gid particle writes the new state into its own; in a step of
/// parity 1 the other way round. The slot read is never written in the same
/// step, so the order of threads does not matter, and each end reads what a
/// CPU that writes both slots would read: the same bits, half the stores.
/// A bond to a ghost (the pair split over two ranks) keeps both copies as
/// before: each rank has one end and reads and writes its own slot.
///
/// Between steps one copy is a step behind: before anything else reads or
/// moves the bond arrays (a download, a migration, a feed event, the
/// rebuild's partner refresh) SettleBondCopies brings it up to date, so the
/// store looks as if both ends had written every step. A bond that fails
/// from the side that was read cannot write its final state (the other end
/// may still be reading it); it becomes kBondBreaking, and the settle copies
/// its final state from the partner's slot and makes it kBondBroken.
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

/// bond_pair codes: bits 0-3 the partner's slot holding this bond, or
/// kBondPairOwnCopy (partner a ghost, absent, or the bond not intact at the
/// last refresh); kBondPairLower when this particle has the lower gid.
constexpr int kBondPairSlotMask = 0x0f;
constexpr int kBondPairOwnCopy = 0x0f;
constexpr int kBondPairLower = 0x10;
static_assert(kMaxBonds <= kBondPairOwnCopy, "a partner slot must fit below kBondPairOwnCopy");

ICEDEM_HD ICEDEM_INLINE int8_t bondPairCode(int partner_slot, bool lower) {
  return static_cast<int8_t>((partner_slot & kBondPairSlotMask) | (lower ? kBondPairLower : 0));
}

/// How one end of a bond takes part in a step of parity `parity` (-1: the
/// copies are not shared).
struct BondCopyRole {
  bool shared;     ///< both copies on this rank, used as a double buffer
  bool reads_own;  ///< reads its own slot (else the partner's)
  /// Writes the updated state into its own slot: every unshared end, and the
  /// shared end that did not read its own.
  ICEDEM_HD ICEDEM_INLINE bool stores() const { return !shared || !reads_own; }
  /// The status it gives a failed bond: a shared end that read its own slot
  /// did not write the final state (kBondBreaking, settled later).
  ICEDEM_HD ICEDEM_INLINE int brokenStatus() const {
    return shared && reads_own ? kBondBreaking : kBondBroken;
  }
};

ICEDEM_HD ICEDEM_INLINE BondCopyRole bondCopyRole(int pair, int parity) {
  BondCopyRole r;
  r.shared = parity >= 0 && (pair & kBondPairSlotMask) != kBondPairOwnCopy;
  // Parity 0 reads the lower-gid end's slot, parity 1 the higher's.
  r.reads_own = !r.shared || (((pair & kBondPairLower) != 0) == (parity == 0));
  return r;
}

/// The slot a bond end reads its state from: its own, or its partner j's.
ICEDEM_HD ICEDEM_INLINE int bondStateSource(const ParticleView& p, const BondCopyRole& r, int slot,
                                            int j, int pair) {
  return r.reads_own ? slot : bondSlot(p, j, pair & kBondPairSlotMask);
}

/// After steps with shared copies, the last of parity `last_parity`: each
/// slot that was read and not written in that step takes its partner's
/// copy, and each kBondBreaking slot its partner's final state (then
/// kBondBroken). A thread writes only its own slots and reads only slots
/// that their owner does not write here: no races. Idempotent.
struct SettleBondCopies {
  ParticleView p;
  int last_parity;
  ICEDEM_HD void operator()(int i) const {
    for (int k = 0; k < kMaxBonds; ++k) {
      const int slot = bondSlot(p, i, k);
      const int pair = p.bond_pair[slot];
      const BondCopyRole r = bondCopyRole(pair, last_parity);
      if (!r.shared) continue;
      const int status = p.bond_status[slot];
      if (status != kBondBreaking && !(status == kBondIntact && r.reads_own)) continue;
      const int from = bondSlot(p, p.bond_local[slot], pair & kBondPairSlotMask);
#define ICEDEM_COPY(name) p.name[slot] = p.name[from];
      ICEDEM_BOND_REALS(ICEDEM_COPY)
#undef ICEDEM_COPY
      if (status == kBondBreaking) p.bond_status[slot] = kBondBroken;
    }
  }
};

}  // namespace icedem
