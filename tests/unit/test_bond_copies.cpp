/// \file test_bond_copies.cpp
/// The shared bond copies (kernels/bond_copies.hpp) on the host: the role of
/// each end in each step parity, the pair codes ResolveBondPartners makes,
/// and SettleBondCopies on a hand-made pair of particles.
#include <gtest/gtest.h>

#include <vector>

#include "icedem/kernels/bond_copies.hpp"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {
namespace {

// In every step exactly one end of a shared bond stores, and both read the
// same slot: the one that is not stored. An unshared end (parity -1, or a
// partner that is a ghost) reads and stores its own slot.
TEST(BondCopies, EachStepOneEndStoresAndBothReadTheOther) {
  const int lower = bondPairCode(7, true), higher = bondPairCode(3, false);
  for (int parity : {0, 1}) {
    const BondCopyRole a = bondCopyRole(lower, parity), b = bondCopyRole(higher, parity);
    EXPECT_TRUE(a.shared && b.shared);
    EXPECT_NE(a.stores(), b.stores()) << "parity " << parity;
    // The end that stores reads its partner's slot; the other reads its own.
    EXPECT_EQ(a.reads_own, !a.stores());
    EXPECT_EQ(b.reads_own, !b.stores());
    // Even steps read the lower-gid end's slot (so the higher stores).
    EXPECT_EQ(a.reads_own, parity == 0);
    // A failure seen by the end that read its own slot is settled later.
    EXPECT_EQ(a.brokenStatus(), a.reads_own ? kBondBreaking : kBondBroken);
    EXPECT_EQ(b.brokenStatus(), b.reads_own ? kBondBreaking : kBondBroken);
  }
  for (int code : {lower, higher, int(bondPairCode(kBondPairOwnCopy, true))})
    for (int parity : {-1, 0, 1}) {
      const BondCopyRole r = bondCopyRole(code, parity);
      if (parity >= 0 && (code & kBondPairSlotMask) != kBondPairOwnCopy) continue;
      EXPECT_FALSE(r.shared);
      EXPECT_TRUE(r.reads_own && r.stores());
      EXPECT_EQ(r.brokenStatus(), kBondBroken);
    }
}

/// Two owned particles (gids 5 and 9) bonded through slot 2 of the first and
/// slot 10 of the second, and one ghost (gid 4) bonded to the first's slot 0;
/// particle-major slots (slot_stride 0).
struct Pair {
  ParticleStore s;
  std::vector<int32_t> local_of_gid = std::vector<int32_t>(16, -1);
  ParticleView v;
  Pair() {
    s.resize(2, 3);
    s.gid = {5, 9, 4};
    s.bond_partner[0 * kMaxBonds + 2] = 9;
    s.bond_status[0 * kMaxBonds + 2] = kBondIntact;
    s.bond_partner[1 * kMaxBonds + 10] = 5;
    s.bond_status[1 * kMaxBonds + 10] = kBondIntact;
    s.bond_partner[0 * kMaxBonds + 0] = 4;
    s.bond_status[0 * kMaxBonds + 0] = kBondIntact;
    v = s.view();
    for (int i = 0; i < 3; ++i)
      local_of_gid[static_cast<size_t>(s.gid[static_cast<size_t>(i)])] = i;
    for (int i = 0; i < 2; ++i) ResolveBondPartners{v, local_of_gid.data()}(i);
  }
};

TEST(BondCopies, PairCodesNameThePartnersSlotAndTheGidOrder) {
  Pair p;
  EXPECT_EQ(p.s.bond_local[0 * kMaxBonds + 2], 1);
  EXPECT_EQ(p.s.bond_pair[0 * kMaxBonds + 2], bondPairCode(10, true));   // 5 < 9
  EXPECT_EQ(p.s.bond_pair[1 * kMaxBonds + 10], bondPairCode(2, false));  // 9 > 5
  // The ghost partner keeps its own copy, and the lower bit says 5 > 4.
  EXPECT_EQ(p.s.bond_local[0 * kMaxBonds + 0], 2);
  EXPECT_EQ(p.s.bond_pair[0 * kMaxBonds + 0], bondPairCode(kBondPairOwnCopy, false));
  // The CPU skips the search: every slot its own copy.
  ResolveBondPartners{p.v, p.local_of_gid.data(), false}(0);
  EXPECT_EQ(p.s.bond_pair[0 * kMaxBonds + 2], bondPairCode(kBondPairOwnCopy, true));
}

TEST(BondCopies, SettleLevelsTheStaleCopyAndCompletesABreakingBond) {
  Pair p;
  const int a = 0 * kMaxBonds + 2, b = 1 * kMaxBonds + 10, ghost = 0 * kMaxBonds + 0;
  // After an even step the lower end (a) was read, b holds the new state.
  p.s.us_x[a] = 1.0;
  p.s.us_x[b] = 2.0;
  p.s.gc[b] = 3.0;
  p.s.us_x[ghost] = 7.0;
  for (int i = 0; i < 2; ++i) SettleBondCopies{p.v, 0}(i);
  EXPECT_EQ(p.s.us_x[a], 2.0);
  EXPECT_EQ(p.s.gc[a], 3.0);
  EXPECT_EQ(p.s.us_x[b], 2.0);
  EXPECT_EQ(p.s.us_x[ghost], 7.0) << "a bond to a ghost has no partner copy here";
  // Idempotent: a second settle changes nothing.
  for (int i = 0; i < 2; ++i) SettleBondCopies{p.v, 0}(i);
  EXPECT_EQ(p.s.us_x[a], 2.0);
  EXPECT_EQ(p.s.us_x[b], 2.0);

  // An odd step in which the bond failed: b read its own slot (kBondBreaking),
  // a stored the final state and broke.
  p.s.us_x[a] = 5.0;
  p.s.bond_status[a] = kBondBroken;
  p.s.bond_status[b] = kBondBreaking;
  for (int i = 0; i < 2; ++i) SettleBondCopies{p.v, 1}(i);
  EXPECT_EQ(p.s.bond_status[b], kBondBroken);
  EXPECT_EQ(p.s.us_x[b], 5.0);
  EXPECT_EQ(p.s.us_x[a], 5.0);
}

}  // namespace
}  // namespace icedem
