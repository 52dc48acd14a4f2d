#pragma once
/// \file pair_records.hpp
/// The CPU's once-per-pair force evaluation's lists and scratch as plain
/// records (PairLists builds and owns them; kernels/pair_forces.hpp, the
/// passes, reads and writes them). Apart from the passes so that the
/// headers that hold a PairLists (particle_system.hpp, seen by the CUDA
/// sources too) need not see the CPU-only passes.
#include <cstdint>

#include "icedem/core/vec3.hpp"

namespace icedem {

/// A bonded pair of one rank: e0 evaluates it (owned), e1 is the partner
/// (owned or ghost); s0, s1 their bond slots (s1 = -1: one-sided).
struct BondPair {
  int32_t e0, e1, s0, s1;
};

/// A listed pair: e0 evaluates it (owned), e1 the partner; two_sided: e1 is
/// owned and lists e0, so it takes the result too.
struct ContactPair {
  int32_t e0, e1, two_sided, pad;
};

/// What one end of a bond gets this step (per bond slot).
struct BondEnd {
  Vec3 f, t;
};

/// One evaluated touching pair: the results for both ends, and each end's
/// contact slot holding the pair's history at the start of the step (-1:
/// none). When the two ends' histories differed, the pair has two records:
/// the first for e0, the second for e1.
struct ContactRecord {
  Vec3 force_a, torque_a, torque_b;
  Vec3 ds;  ///< the new history
  double fn;
  int32_t slot0, slot1;
};

/// A contact pair end's hint (PairView::contact_hint): >= 0, the slot its
/// gather filed the history in last step; kHintAbsent, the last gather
/// filed none (the pair was apart, or had no free slot), so the end holds
/// no history for it now; kHintUnknown, not gathered since the lists were
/// built: the slots must be searched.
constexpr int8_t kHintAbsent = -1;
constexpr int8_t kHintUnknown = -2;

/// The CPU's scratch for one force evaluation, as plain pointers.
struct PairView {
  const BondPair* bond_pairs = nullptr;
  const ContactPair* contact_pairs = nullptr;
  BondEnd* bond_end = nullptr;       ///< per bond slot
  int8_t* bond_fail = nullptr;       ///< per bond slot: failure cause this step, 0 none
  const int32_t* nbr_end = nullptr;  ///< per neighbour slot: 2 x pair + end (0: e0, 1: e1)
  int32_t* contact_rec = nullptr;    ///< per contact pair: 2 x record + diverged, -1 apart
  /// Per contact pair end (2 x pair + end): the contact slot holding the
  /// pair's history after the last gather (kHintUnknown after a build).
  int8_t* contact_hint = nullptr;
  ContactRecord* records = nullptr;  ///< 2 per contact pair at most
  /// The records of the last evaluation with these lists, which the gather
  /// filed into the slots the hints name (contactHistory reads a history
  /// from here rather than from the slots); null when there were none (the
  /// first step after a copy of the lists): the slots are read.
  const ContactRecord* prev_records = nullptr;
  int32_t* record_count = nullptr;  ///< records handed out this step
};

/// The fused sweep's schedule (PairLists::build), per evaluator position k:
/// particle order[k] lists bond pairs [bond_at[k], bond_at[k + 1]) and
/// contact pairs [contact_at[k], contact_at[k + 1]); lo[k] <= k is the
/// lowest position among the pairs its gather reads.
struct FusedSchedule {
  const int32_t* order = nullptr;
  const int32_t* bond_at = nullptr;
  const int32_t* contact_at = nullptr;
  const int32_t* lo = nullptr;
};

}  // namespace icedem
