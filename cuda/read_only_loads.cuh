#pragma once
/// \file read_only_loads.cuh
/// The force bodies' read-only arrays (kernels/forces.hpp, PlainLoads) read
/// through the non-coherent path, ld.global.nc (`__ldg`). The arrays so read
/// are not written while the force kernel runs (positions, velocities,
/// spins, gids, bond partners, neighbour lists: the kick-drift, the halo
/// and the rebuild write them, in earlier launches), so the loads return
/// what plain ones would: the same bits. What may change is the schedule:
/// with plain loads the compiler must assume a store of bond or contact
/// state can alias the next pair's partner data, and keeps the next pair's
/// gathers behind it; a non-coherent load has no such order. With it the
/// bond loop also reads the next slot's status and partner a bond ahead
/// (kReadAhead). Force shapes with the suffix "r" (lb4r, b128r;
/// ICEDEM_GPU_FORCE_READONLY) use it.
///
/// PrefetchLoads adds prefetches. Kinds 1 and 2: the bond loop reads status
/// and partner two slots ahead and, while bond k is evaluated, asks for the
/// lines of bond k + 1's partner (position, velocity, spin, gid) and state
/// (the eight doubles loadBond reads first) to be brought into L1 (kind 1)
/// or L2 (kind 2). Kinds 3 and 4: bond k + 1's state alone, into L1 or L2:
/// its addresses need no load, so the loop reads nothing further ahead (for
/// each kind's registers and spills: tools/force-kernel-registers.sh). With
/// shared bond copies the state is the slot the bond will read (its own or
/// its partner's, kernels/bond_copies.hpp). A prefetch holds no register and
/// returns nothing: the loads that follow read the same values, so the same
/// bits; what it can change is how long they wait (run 5: the kernel is
/// latency-bound, half its stalls on global loads). Shapes with the suffix
/// "rp1" to "rp4" (ICEDEM_GPU_FORCE_PREFETCH).
#include <cuda_runtime.h>

#include "icedem/core/hd.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {
namespace gpu {

struct ReadOnlyLoads {
  /// BondForceSumT reads the next bond slot's status and partner ahead
  /// (kernels/forces.hpp): the same values, loaded a bond earlier.
  enum : bool { kReadAhead = true, kPrefetch = false, kPrefetchState = false };  // as PlainLoads's
  template <class T>
  ICEDEM_HD ICEDEM_INLINE static T at(const T* a, int i) {
#if defined(__CUDA_ARCH__)
    return __ldg(a + i);
#else
    return a[i];  // the host build of the launchers (the emulated GPU): plain
#endif
  }
};

/// ReadOnlyLoads with the next bond's lines prefetched: its partner and
/// state (Kind 1 into L1, 2 into L2) or its state alone (3 into L1, 4 into L2).
template <int Kind>
struct PrefetchLoads : ReadOnlyLoads {
  static_assert(Kind >= 1 && Kind <= 4, "prefetch kinds 1 to 4");
  enum : bool { kReadAhead = true, kPrefetch = Kind <= 2, kPrefetchState = Kind >= 3 };
  ICEDEM_HD ICEDEM_INLINE static void line(const void* a) {
#if defined(__CUDA_ARCH__)
    if constexpr (Kind % 2 == 1)
      asm volatile("prefetch.L1 [%0];" ::"l"(a));  // generic address
    else
      asm volatile("prefetch.L2 [%0];" ::"l"(a));
#else
    (void)a;      // the emulated GPU: nothing to prefetch
#endif
  }
  /// What a bond with partner local index j will read first, its state from
  /// slot `slot`.
  ICEDEM_HD ICEDEM_INLINE static void prefetchBond(const ParticleView& p, int slot, int j) {
    const void* const lines[] = {
        p.x + j,       p.y + j,     p.z + j,       p.vx + j,      p.vy + j,      p.vz + j,
        p.wx + j,      p.wy + j,    p.wz + j,      p.gid + j,     p.us_x + slot, p.us_y + slot,
        p.us_z + slot, p.tn + slot, p.ts_x + slot, p.ts_y + slot, p.ts_z + slot, p.d0 + slot};
    for (const void* a : lines) line(a);
  }
  /// What a bond will read first of its state, at slot `slot`.
  ICEDEM_HD ICEDEM_INLINE static void prefetchState(const ParticleView& p, int slot) {
    const double* const arrays[] = {p.us_x, p.us_y, p.us_z, p.tn, p.ts_x, p.ts_y, p.ts_z, p.d0};
    for (const double* a : arrays) line(a + slot);
  }
};

}  // namespace gpu
}  // namespace icedem
