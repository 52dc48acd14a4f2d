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
#include <cuda_runtime.h>

#include "icedem/core/hd.hpp"

namespace icedem {
namespace gpu {

struct ReadOnlyLoads {
  /// BondForceSumT reads the next bond slot's status and partner ahead
  /// (kernels/forces.hpp): the same values, loaded a bond earlier.
  enum : bool { kReadAhead = true };  // an enumerator, as PlainLoads's
  template <class T>
  ICEDEM_HD ICEDEM_INLINE static T at(const T* a, int i) {
#if defined(__CUDA_ARCH__)
    return __ldg(a + i);
#else
    return a[i];  // the host build of the launchers (the emulated GPU): plain
#endif
  }
};

}  // namespace gpu
}  // namespace icedem
