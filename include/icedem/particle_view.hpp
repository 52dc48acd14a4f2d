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
  /// The parity of this force evaluation when a bond's two copies are shared
  /// as a double buffer (kernels/bond_copies.hpp; the GPU's force shapes
  /// with the suffix "o"); -1: each slot is its own bond's copy.
  int bond_parity = -1;

  /// Every array of particle_fields.hpp (its comments say what each holds).
#define ICEDEM_ARRAY(name, T, empty, slots, rows) T* name = nullptr;
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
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
/// Index of element k of particle i in an array of K elements a particle
/// (K = 1: the per-particle arrays).
template <int K>
ICEDEM_HD ICEDEM_INLINE int fieldIndex(const ParticleView& p, int i, int k) {
  return K == 1 ? i : slotIndex<K>(p, i, k);
}

}  // namespace icedem
