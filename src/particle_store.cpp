#include "icedem/particle_store.hpp"

#include <cstddef>

#include "icedem/physics/bond_state.hpp"

namespace icedem {

void ParticleStore::resize(int n_owned, int n_total) {
  const size_t nt = static_cast<size_t>(n_total), no = static_cast<size_t>(n_owned);
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  name.resize(((rows) == kRowsOwned ? no : nt) * (slots), static_cast<T>(empty));
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
  m_n_owned = n_owned;
  m_n_total = n_total;
}

ParticleView ParticleStore::view() {
  ParticleView v;
  v.n_owned = m_n_owned;
  v.n_total = m_n_total;
#define ICEDEM_ARRAY(name, T, empty, slots, rows) v.name = name.data();
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
  return v;
}

}  // namespace icedem
