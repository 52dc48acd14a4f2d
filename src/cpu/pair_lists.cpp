#include "icedem/pair_lists.hpp"

#include <algorithm>

#include "icedem/physics/bond_state.hpp"

namespace icedem {

namespace {

/// The slot of particle j holding an intact bond to gid g, or -1.
int mirrorBondSlot(const ParticleView& v, int j, int64_t g) {
  for (int k = 0; k < kMaxBonds; ++k) {
    const int slot = bondSlot(v, j, k);
    if (v.bond_status[slot] == kBondIntact && v.bond_partner[slot] == g) return slot;
  }
  return -1;
}

/// The neighbour slot of particle j listing particle i, or -1.
int mirrorNeighborSlot(const ParticleView& v, int j, int i) {
  const int nn = v.nbr_count[j];
  for (int k = 0; k < nn; ++k) {
    const int ns = neighborSlot(v, j, k);
    if (v.nbr[ns] == i) return ns;
  }
  return -1;
}

}  // namespace

void PairLists::build(const ParticleView& v, const int32_t* halo) {
  const int no = v.n_owned;
  // Evaluation order key: (part, index), ghosts after every owned particle.
  auto part = [&](int i) { return i >= no ? 2 : halo[i]; };
  auto evaluates = [&](int i, int j) {
    const int pi = part(i), pj = part(j);
    return pi < pj || (pi == pj && i < j);
  };
  m_bond_pairs.clear();
  m_contact_pairs.clear();
  m_nbr_end.assign(static_cast<size_t>(no) * kMaxNeighbors, -1);
  m_order.clear();
  m_bond_at.clear();
  m_contact_at.clear();
  for (int pass = 0; pass < 2; ++pass) {
    m_bond_begin[pass] = static_cast<int>(m_bond_pairs.size());
    m_contact_begin[pass] = static_cast<int>(m_contact_pairs.size());
    m_position_begin[pass] = static_cast<int>(m_order.size());
    for (int i = 0; i < no; ++i) {
      if (part(i) != pass) continue;
      // Its evaluator position: the pairs it lists (e0 = i, pushed only
      // here) follow, so the lists are grouped by position.
      m_order.push_back(i);
      m_bond_at.push_back(static_cast<int32_t>(m_bond_pairs.size()));
      m_contact_at.push_back(static_cast<int32_t>(m_contact_pairs.size()));
      const int64_t gi = v.gid[i];
      for (int k = 0; k < kMaxBonds; ++k) {
        const int slot = bondSlot(v, i, k);
        const int j = v.bond_local[slot];
        if (v.bond_status[slot] != kBondIntact || j < 0) continue;
        const int mirror = j < no ? mirrorBondSlot(v, j, gi) : -1;
        // Two-sided pairs are listed by their evaluating end; a partner
        // without the mirror slot leaves each end on its own.
        if (evaluates(i, j) || mirror < 0) m_bond_pairs.push_back({i, j, slot, mirror});
      }
      const int nn = v.nbr_count[i];
      for (int k = 0; k < nn; ++k) {
        const int ns = neighborSlot(v, i, k);
        const int j = v.nbr[ns];
        const int mirror = j < no ? mirrorNeighborSlot(v, j, i) : -1;
        if (!evaluates(i, j) && mirror >= 0) continue;  // j lists it, with i as e1
        const int32_t pair = static_cast<int32_t>(m_contact_pairs.size());
        m_contact_pairs.push_back({i, j, mirror >= 0 ? 1 : 0, 0});
        m_nbr_end[static_cast<size_t>(ns)] = 2 * pair;
        if (mirror >= 0) m_nbr_end[static_cast<size_t>(mirror)] = 2 * pair + 1;
      }
    }
  }
  m_bond_begin[2] = static_cast<int>(m_bond_pairs.size());
  m_contact_begin[2] = static_cast<int>(m_contact_pairs.size());
  m_position_begin[2] = static_cast<int>(m_order.size());
  m_bond_at.push_back(static_cast<int32_t>(m_bond_pairs.size()));
  m_contact_at.push_back(static_cast<int32_t>(m_contact_pairs.size()));
  buildLowestPositions();
  m_bond_end.resize(static_cast<size_t>(no) * kMaxBonds);
  m_bond_fail.assign(static_cast<size_t>(no) * kMaxBonds, 0);
  m_contact_rec.assign(m_contact_pairs.size(), -1);
  // Particles may have moved in memory and pairs been renumbered: every
  // end's slot is searched once, at its first step.
  m_contact_hint.assign(2 * m_contact_pairs.size(), kHintUnknown);
  m_records.reserve(2 * m_contact_pairs.size() + 1);
  m_owned = no;
  m_total = v.n_total;
  m_built = true;
}

void PairLists::buildLowestPositions() {
  // lo of a position: the lowest evaluator position among the pairs whose
  // results its particle's gather reads (FusedForces): its own pairs (at
  // its position) and the two-sided pairs it is e1 of (at the partner's,
  // always lower: the evaluator is the end of lower position).
  const int n = static_cast<int>(m_order.size());
  std::vector<int32_t> position_of(static_cast<size_t>(n), -1);  // every owned particle has one
  for (int k = 0; k < n; ++k) position_of[static_cast<size_t>(m_order[static_cast<size_t>(k)])] = k;
  m_lo.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) m_lo[static_cast<size_t>(k)] = k;
  for (int k = 0; k < n; ++k) {
    const size_t sk = static_cast<size_t>(k);
    for (int m = m_bond_at[sk]; m < m_bond_at[sk + 1]; ++m) {
      const BondPair& b = m_bond_pairs[static_cast<size_t>(m)];
      if (b.s1 < 0) continue;  // one-sided: e1's gather does not read it
      int32_t& lo = m_lo[static_cast<size_t>(position_of[static_cast<size_t>(b.e1)])];
      lo = std::min(lo, static_cast<int32_t>(k));
    }
    for (int m = m_contact_at[sk]; m < m_contact_at[sk + 1]; ++m) {
      const ContactPair& c = m_contact_pairs[static_cast<size_t>(m)];
      if (!c.two_sided) continue;
      int32_t& lo = m_lo[static_cast<size_t>(position_of[static_cast<size_t>(c.e1)])];
      lo = std::min(lo, static_cast<int32_t>(k));
    }
  }
}

FusedSchedule PairLists::schedule() const {
  return {m_order.data(), m_bond_at.data(), m_contact_at.data(), m_lo.data()};
}

PairView PairLists::view() {
  PairView q;
  q.bond_pairs = m_bond_pairs.data();
  q.contact_pairs = m_contact_pairs.data();
  q.bond_end = m_bond_end.data();
  q.bond_fail = m_bond_fail.data();
  q.nbr_end = m_nbr_end.data();
  q.contact_rec = m_contact_rec.data();
  q.contact_hint = m_contact_hint.data();
  q.records = m_records.now();
  q.prev_records = m_records.previous();
  q.record_count = &m_record_count;
  return q;
}

double PairLists::bytesPerParticle() {
  // Bond records and causes per slot, a neighbour end per slot, half the
  // bonds and neighbours as pairs (with their two slot hints), two records
  // (this step's, the last step's) for every pair that can hold a contact
  // slot (the records of pairs apart are never touched), and the fused
  // sweep's four words per position.
  const double bond = kMaxBonds * (sizeof(BondEnd) + 1.0) + kMaxBonds / 2.0 * sizeof(BondPair);
  const double pairs = kMaxNeighbors / 2.0 * (sizeof(ContactPair) + 4.0 + 2.0);
  const double schedule = 4 * sizeof(int32_t);  // order, bond_at, contact_at, lo
  // Records: this step's and the last step's (ContactRecordBuffers).
  return bond + kMaxNeighbors * 4.0 + pairs + 2 * kMaxContacts / 2.0 * sizeof(ContactRecord) +
         schedule;
}

}  // namespace icedem
