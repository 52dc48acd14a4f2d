#pragma once
/// \file pack.hpp
/// Per-particle bodies that copy a particle's state into, and out of, a flat
/// record of 8-byte words: migration and ghost buffers. The same bodies run
/// on the CPU and on the GPU (the record then goes through pinned memory).
#include <cstdint>
#include <cstring>

#include "icedem/core/hd.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {

ICEDEM_HD ICEDEM_INLINE double wordFromInt(int64_t v) {
  double d;
  memcpy(&d, &v, sizeof d);
  return d;
}
ICEDEM_HD ICEDEM_INLINE int64_t intFromWord(double d) {
  int64_t v;
  memcpy(&v, &d, sizeof v);
  return v;
}

/// A state value as a record word and back (integers bit-cast, exact).
ICEDEM_HD ICEDEM_INLINE double toWord(double v) { return v; }
ICEDEM_HD ICEDEM_INLINE double toWord(int64_t v) { return wordFromInt(v); }
ICEDEM_HD ICEDEM_INLINE double toWord(int32_t v) { return wordFromInt(v); }
ICEDEM_HD ICEDEM_INLINE void fromWord(double w, double& v) { v = w; }
ICEDEM_HD ICEDEM_INLINE void fromWord(double w, int64_t& v) { v = intFromWord(w); }
ICEDEM_HD ICEDEM_INLINE void fromWord(double w, int32_t& v) {
  v = static_cast<int32_t>(intFromWord(w));
}

/// Writes the full state of particle src_index[k] to record k: the state
/// arrays of particle_fields.hpp in their order, each with its slots.
struct PackParticles {
  ParticleView p;
  const int32_t* src_index;
  double* out;
  ICEDEM_HD void operator()(int k) const {
    const int i = src_index[k];
    double* w = out + static_cast<int64_t>(k) * kParticleRecordWords;
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  for (int s = 0; s < (slots); ++s) *w++ = toWord(p.name[fieldIndex<(slots)>(p, i, s)]);
    ICEDEM_STATE_ARRAYS
#undef ICEDEM_ARRAY
  }
};

/// Reads record k into particle dst_first + k.
struct UnpackParticles {
  ParticleView p;
  int dst_first;
  const double* in;
  ICEDEM_HD void operator()(int k) const {
    const int i = dst_first + k;
    const double* w = in + static_cast<int64_t>(k) * kParticleRecordWords;
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  for (int s = 0; s < (slots); ++s) fromWord(*w++, p.name[fieldIndex<(slots)>(p, i, s)]);
    ICEDEM_STATE_ARRAYS
#undef ICEDEM_ARRAY
  }
};

/// Ghost record of particle src_index[k].
struct PackGhosts {
  ParticleView p;
  const int32_t* src_index;
  double* out;
  ICEDEM_HD void operator()(int k) const {
    const int i = src_index[k];
    double* w = out + static_cast<int64_t>(k) * kGhostRecordWords;
#define ICEDEM_PUT(name) *w++ = p.name[i];
    ICEDEM_GHOST_REALS(ICEDEM_PUT)
#undef ICEDEM_PUT
    *w++ = wordFromInt(p.gid[i]);
    *w++ = wordFromInt(p.flags[i]);
  }
};

struct UnpackGhosts {
  ParticleView p;
  int dst_first;
  const double* in;
  ICEDEM_HD void operator()(int k) const {
    const int i = dst_first + k;
    const double* w = in + static_cast<int64_t>(k) * kGhostRecordWords;
#define ICEDEM_GET(name) p.name[i] = *w++;
    ICEDEM_GHOST_REALS(ICEDEM_GET)
#undef ICEDEM_GET
    p.gid[i] = intFromWord(*w++);
    p.flags[i] = static_cast<int32_t>(intFromWord(*w++));
  }
};

}  // namespace icedem
