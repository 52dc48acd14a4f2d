#pragma once
/// \file particle_store.hpp
/// Host storage of one rank's particles, struct of arrays: owned particles in
/// [0, n_owned), ghosts after them. Bond and contact state live in fixed
/// slots per particle keyed by the partner's global id, so they move with the
/// particle on migration and go into checkpoints unchanged.
#include <cstdint>
#include <vector>

#include "icedem/particle_view.hpp"

namespace icedem {

class ParticleStore {
 public:
  /// Sets the owned and total counts. Owned state is kept for indices that
  /// stay owned; new slots are empty (partner -1).
  void resize(int n_owned, int n_total);
  int nOwned() const { return m_n_owned; }
  int nTotal() const { return m_n_total; }

  ParticleView view();

/// Every array of particle_fields.hpp.
#define ICEDEM_ARRAY(name, T, empty, slots, rows) std::vector<T> name;
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY

 private:
  int m_n_owned = 0;
  int m_n_total = 0;
};

/// Words (8 bytes) in the migration record of one particle: every state field.
constexpr int kParticleRecordWords = 0
#define ICEDEM_ARRAY(name, T, empty, slots, rows) +(slots)
    ICEDEM_STATE_ARRAYS;
#undef ICEDEM_ARRAY
/// Words in the ghost record: the fields a pair evaluation reads, gid, flags.
constexpr int kGhostRecordWords =
#define ICEDEM_COUNT(name) +1
    ICEDEM_GHOST_REALS(ICEDEM_COUNT) + 2;
#undef ICEDEM_COUNT

}  // namespace icedem
