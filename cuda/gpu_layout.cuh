#pragma once
/// \file gpu_layout.cuh
/// The device layout of a ParticleStore: every array with its device mirror
/// (forEachArray), and the glue bodies that move rows between the host's
/// particle-major and the device's slot-major slot arrays, or compact them
/// (migration). No physics.
#include <cuda_runtime.h>

#include <cstdint>

#include "icedem/particle_store.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {
namespace gpu {

/// Every array of a ParticleStore with its device mirror in a ParticleView:
/// f(host vector, device pointer, elements per particle, sized by owned?).
/// The lists are particle_fields.hpp's, the same set ParticleStore::view()
/// points at.
template <class F>
inline void forEachArray(ParticleStore& h, ParticleView& d, F&& f) {
#define ICEDEM_ARRAY(name, T, empty, slots, rows) f(h.name, d.name, (slots), (rows) == kRowsOwned);
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
}

/// Particle-major (i*per + k: host, records) to slot-major (k*stride + i:
/// device), item q = i*per + k.
template <class T>
struct ToSlotMajorBody {
  const T* in;
  T* out;
  int per, stride;
  __device__ void operator()(int q) const {
    const int i = q / per, k = q - i * per;
    out[k * stride + i] = in[q];
  }
};

/// Slot-major to particle-major, item q = i*per + k.
template <class T>
struct ToParticleMajorBody {
  const T* in;
  T* out;
  int per, stride;
  __device__ void operator()(int q) const {
    const int i = q / per, k = q - i * per;
    out[q] = in[k * stride + i];
  }
};

/// out row k, position m = in row k, position keep[m] (slot-major rows of
/// `stride`), item q = k*n_keep + m: the stable compaction of migration.
template <class T>
struct GatherKeptBody {
  const T* in;
  T* out;
  const int32_t* keep;
  int n_keep, stride;
  __device__ void operator()(int q) const {
    const int k = q / n_keep, m = q - k * n_keep;
    out[k * stride + m] = in[k * stride + keep[m]];
  }
};

}  // namespace gpu
}  // namespace icedem
