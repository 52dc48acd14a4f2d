#pragma once
/// \file store_compare.hpp
/// Bit-for-bit comparison of two particle stores, over every array of
/// particle_fields.hpp's one list (state, per-step outputs, work arrays): the
/// check of every "same bits" test (pair-once, fused sweep, launch tuner).
#include <cstring>
#include <string>

#include "icedem/particle_store.hpp"

namespace icedem {

/// The names of the arrays of `a` whose bytes differ from `b`'s, ", "
/// separated; "" when none.
inline std::string differingArrays(const ParticleStore& a, const ParticleStore& b) {
  std::string out;
  // (The macro's parameter names must not be words of its body.)
#define ICEDEM_ARRAY(name, T_, empty_, slots_, rows_)                                    \
  if (a.name.size() != b.name.size() ||                                                  \
      std::memcmp(a.name.data(), b.name.data(), a.name.size() * sizeof(a.name[0])) != 0) \
    out += std::string(out.empty() ? "" : ", ") + #name;
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
  return out;
}

}  // namespace icedem
