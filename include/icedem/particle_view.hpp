#pragma once
/// \file particle_view.hpp
/// Plain pointers to the particle arrays of one rank, host or device. The
/// kernels in include/icedem/kernels take a ParticleView, so the CPU loop and
/// the CUDA kernel run the same bodies over either memory.
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/particle_fields.hpp"

namespace icedem {

struct ParticleView {
  int n_owned = 0;  ///< owned particles occupy [0, n_owned)
  int n_total = 0;  ///< owned + ghosts; ghosts occupy [n_owned, n_total)
  /// Where slot k of particle i is in the bond, contact and neighbour arrays
  /// (bondSlot, contactSlot, neighborSlot below). 0: particle-major, i*K + k
  /// (the host store, checkpoints and records: a particle's slots are
  /// adjacent, which suits a CPU core's cache lines). > 0: slot-major,
  /// k*slot_stride + i (the CUDA backend, slot_stride = its capacity: the 32
  /// threads of a warp read slot k of 32 consecutive particles in one
  /// coalesced request).
  int slot_stride = 0;

#define ICEDEM_DECLARE(name) double* name = nullptr;
  ICEDEM_PARTICLE_REALS(ICEDEM_DECLARE)
  ICEDEM_BOND_REALS(ICEDEM_DECLARE)
  ICEDEM_CONTACT_REALS(ICEDEM_DECLARE)
#undef ICEDEM_DECLARE
  int64_t* gid = nullptr;    ///< global id, [0, n_total)
  int32_t* flags = nullptr;  ///< ParticleFlag bits, [0, n_total)

  int64_t* bond_partner = nullptr;     ///< partner gid per bond slot, -1 empty
  int32_t* bond_status = nullptr;      ///< BondStatus per slot
  int32_t* bond_local = nullptr;       ///< partner's local index per slot, -1 when absent
  int64_t* contact_partner = nullptr;  ///< partner gid per contact slot, -1 empty

  int32_t* nbr = nullptr;        ///< neighbour local indices (neighborSlot), sorted by gid
  int32_t* nbr_count = nullptr;  ///< neighbours per owned particle

  // Per-step outputs of the force kernel, per owned particle.
  double* pile_fx = nullptr;  ///< force on the pile from this particle [N]
  double* pile_fy = nullptr;
  double* pile_mz = nullptr;      ///< moment on the pile about its axis [N m]
  int32_t* pile_touch = nullptr;  ///< 1 when touching the pile
  int32_t* failures = nullptr;    ///< bonds failed this step, counted once (lower gid), packed by
                                  ///< cause (tallyFailure)
  int32_t* overflow = nullptr;    ///< contacts without a free history slot this step
  int32_t* missing = nullptr;     ///< intact bonds whose partner is not on this rank (must stay 0)
  double* contact_force = nullptr;  ///< sum of contact normal force magnitudes [N] (snapshots)

  // Positions at the last neighbour-list build, per owned particle.
  double* xr = nullptr;
  double* yr = nullptr;
  double* zr = nullptr;
  /// Squared rebuild allowance beyond half the skin, per owned particle
  /// (RebuildAllowance; 0 for most): DisplacementSq subtracts it.
  double* slack2 = nullptr;
};

/// Index of slot k of particle i in an array of K slots a particle.
template <int K>
ICEDEM_HD ICEDEM_INLINE int slotIndex(const ParticleView& p, int i, int k) {
  return p.slot_stride > 0 ? k * p.slot_stride + i : i * K + k;
}
ICEDEM_HD ICEDEM_INLINE int bondSlot(const ParticleView& p, int i, int k) {
  return slotIndex<kMaxBonds>(p, i, k);
}
ICEDEM_HD ICEDEM_INLINE int contactSlot(const ParticleView& p, int i, int k) {
  return slotIndex<kMaxContacts>(p, i, k);
}
ICEDEM_HD ICEDEM_INLINE int neighborSlot(const ParticleView& p, int i, int k) {
  return slotIndex<kMaxNeighbors>(p, i, k);
}

}  // namespace icedem
