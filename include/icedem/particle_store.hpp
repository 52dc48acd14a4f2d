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

#define ICEDEM_DECLARE(name) std::vector<double> name;
  ICEDEM_PARTICLE_REALS(ICEDEM_DECLARE)
  ICEDEM_BOND_REALS(ICEDEM_DECLARE)
  ICEDEM_CONTACT_REALS(ICEDEM_DECLARE)
#undef ICEDEM_DECLARE
  std::vector<int64_t> gid;
  std::vector<int32_t> flags;
  std::vector<int64_t> bond_partner;
  std::vector<int32_t> bond_status;
  std::vector<int32_t> bond_local;
  std::vector<int64_t> contact_partner;
  std::vector<int32_t> nbr, nbr_count;
  std::vector<double> pile_fx, pile_fy, pile_mz, contact_force;
  std::vector<int32_t> pile_touch, failures, overflow, missing;
  std::vector<double> xr, yr, zr, slack2;

 private:
  int m_n_owned = 0;
  int m_n_total = 0;
};

/// Words (8 bytes) in the migration record of one particle: every state field.
constexpr int kParticleRecordWords =
#define ICEDEM_COUNT(name) +1
    ICEDEM_PARTICLE_REALS(ICEDEM_COUNT) + 2 /* gid, flags */ +
    kMaxBonds * (2 /* partner, status */ ICEDEM_BOND_REALS(ICEDEM_COUNT)) +
    kMaxContacts * (1 /* partner */ ICEDEM_CONTACT_REALS(ICEDEM_COUNT));
/// Words in the ghost record: the fields a pair evaluation reads, gid, flags.
constexpr int kGhostRecordWords = ICEDEM_GHOST_REALS(ICEDEM_COUNT) + 2;
#undef ICEDEM_COUNT

}  // namespace icedem
