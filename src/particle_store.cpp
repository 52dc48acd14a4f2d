#include "icedem/particle_store.hpp"

#include <cstddef>

#include "icedem/physics/bond_state.hpp"

namespace icedem {

void ParticleStore::resize(int n_owned, int n_total) {
  const size_t nt = static_cast<size_t>(n_total), no = static_cast<size_t>(n_owned);
#define ICEDEM_RESIZE(name) name.resize(nt, 0.0);
  ICEDEM_PARTICLE_REALS(ICEDEM_RESIZE)
#undef ICEDEM_RESIZE
#define ICEDEM_RESIZE(name) name.resize(no* kMaxBonds, 0.0);
  ICEDEM_BOND_REALS(ICEDEM_RESIZE)
#undef ICEDEM_RESIZE
#define ICEDEM_RESIZE(name) name.resize(no* kMaxContacts, 0.0);
  ICEDEM_CONTACT_REALS(ICEDEM_RESIZE)
#undef ICEDEM_RESIZE
  gid.resize(nt, -1);
  flags.resize(nt, 0);
  bond_partner.resize(no * kMaxBonds, -1);
  bond_status.resize(no * kMaxBonds, kBondEmpty);
  bond_local.resize(no * kMaxBonds, -1);
  contact_partner.resize(no * kMaxContacts, -1);
  nbr.resize(no * kMaxNeighbors, -1);
  nbr_count.resize(no, 0);
  for (auto* v : {&pile_fx, &pile_fy, &pile_mz, &contact_force, &xr, &yr, &zr, &slack2})
    v->resize(no, 0.0);
  for (auto* v : {&pile_touch, &failures, &overflow, &missing}) v->resize(no, 0);
  m_n_owned = n_owned;
  m_n_total = n_total;
}

ParticleView ParticleStore::view() {
  ParticleView v;
  v.n_owned = m_n_owned;
  v.n_total = m_n_total;
#define ICEDEM_POINT(name) v.name = name.data();
  ICEDEM_PARTICLE_REALS(ICEDEM_POINT)
  ICEDEM_BOND_REALS(ICEDEM_POINT)
  ICEDEM_CONTACT_REALS(ICEDEM_POINT)
  ICEDEM_POINT(gid)
  ICEDEM_POINT(flags)
  ICEDEM_POINT(bond_partner)
  ICEDEM_POINT(bond_status)
  ICEDEM_POINT(bond_local)
  ICEDEM_POINT(contact_partner)
  ICEDEM_POINT(nbr)
  ICEDEM_POINT(nbr_count)
  ICEDEM_POINT(pile_fx)
  ICEDEM_POINT(pile_fy)
  ICEDEM_POINT(pile_mz)
  ICEDEM_POINT(pile_touch)
  ICEDEM_POINT(failures)
  ICEDEM_POINT(overflow)
  ICEDEM_POINT(missing)
  ICEDEM_POINT(contact_force)
  ICEDEM_POINT(xr)
  ICEDEM_POINT(yr)
  ICEDEM_POINT(zr)
  ICEDEM_POINT(slack2)
#undef ICEDEM_POINT
  return v;
}

}  // namespace icedem
