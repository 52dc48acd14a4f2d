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

/// Writes the full state of particle src_index[k] to record k.
struct PackParticles {
  ParticleView p;
  const int32_t* src_index;
  double* out;
  ICEDEM_HD void operator()(int k) const {
    const int i = src_index[k];
    double* w = out + static_cast<int64_t>(k) * kParticleRecordWords;
#define ICEDEM_PUT(name) *w++ = p.name[i];
    ICEDEM_PARTICLE_REALS(ICEDEM_PUT)
    *w++ = wordFromInt(p.gid[i]);
    *w++ = wordFromInt(p.flags[i]);
    for (int s = 0; s < kMaxBonds; ++s) {
      const int j = bondSlot(p, i, s);
      *w++ = wordFromInt(p.bond_partner[j]);
      *w++ = wordFromInt(p.bond_status[j]);
#define ICEDEM_PUT_SLOT(name) *w++ = p.name[j];
      ICEDEM_BOND_REALS(ICEDEM_PUT_SLOT)
    }
    for (int c = 0; c < kMaxContacts; ++c) {
      const int j = contactSlot(p, i, c);
      *w++ = wordFromInt(p.contact_partner[j]);
      ICEDEM_CONTACT_REALS(ICEDEM_PUT_SLOT)
    }
#undef ICEDEM_PUT_SLOT
#undef ICEDEM_PUT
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
#define ICEDEM_GET(name) p.name[i] = *w++;
    ICEDEM_PARTICLE_REALS(ICEDEM_GET)
    p.gid[i] = intFromWord(*w++);
    p.flags[i] = static_cast<int32_t>(intFromWord(*w++));
    for (int s = 0; s < kMaxBonds; ++s) {
      const int j = bondSlot(p, i, s);
      p.bond_partner[j] = intFromWord(*w++);
      p.bond_status[j] = static_cast<int32_t>(intFromWord(*w++));
#define ICEDEM_GET_SLOT(name) p.name[j] = *w++;
      ICEDEM_BOND_REALS(ICEDEM_GET_SLOT)
    }
    for (int c = 0; c < kMaxContacts; ++c) {
      const int j = contactSlot(p, i, c);
      p.contact_partner[j] = intFromWord(*w++);
      ICEDEM_CONTACT_REALS(ICEDEM_GET_SLOT)
    }
#undef ICEDEM_GET_SLOT
#undef ICEDEM_GET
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
