#include "icedem/ice_feed.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "icedem/core/for_each_host.hpp"
#include "icedem/kernels/pack.hpp"
#include "icedem/number_text.hpp"

namespace icedem {

namespace {

/// Word offsets of the state arrays in a migration record (PackParticles).
enum RecordOffset : int {
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  kRec_##name, kRecLast_##name = kRec_##name + (slots)-1,
  ICEDEM_STATE_ARRAYS
#undef ICEDEM_ARRAY
};

double clearDownstream(const Config& c) {
  return c.ice.clear_downstream >= 0.0 ? c.ice.clear_downstream : 2.0 * c.pile.diameter;
}

/// Union-find root with path halving.
int root(std::vector<int>& up, int k) {
  while (up[static_cast<size_t>(k)] != k) {
    up[static_cast<size_t>(k)] = up[static_cast<size_t>(up[static_cast<size_t>(k)])];
    k = up[static_cast<size_t>(k)];
  }
  return k;
}

bool contains(const std::vector<int64_t>& sorted, int64_t g) {
  return std::binary_search(sorted.begin(), sorted.end(), g);
}

}  // namespace

IceFeed::IceFeed(const Config& c, const ModelParameters&, const HcpLattice& lat, double axis_x,
                 double axis_y)
    : m_lat(lat),
      m_d(c.ice.diameter),
      m_tolerance(1e-6 * c.ice.diameter),
      m_ny(lat.ny()),
      m_nz(lat.nz()),
      m_nb(c.ice.boundary_rows),
      m_fragment_size(c.ice.clear_fragment_size) {
  const double rp = 0.5 * c.pile.diameter;
  const double down = clearDownstream(c);
  if (!(down > rp + c.ice.diameter))
    throw ConfigError("ice.clear_downstream", shortestDecimal(c.ice.clear_downstream),
                      "clears elements touching the pile; expected a distance past the pile axis "
                      "above Dp/2 + D = " +
                          shortestDecimal(rp + c.ice.diameter) + " m, or < 0 for 2 Dp");
  m_rule.x_down = axis_x + down;
  // Laterally: one element diameter outside the lattice's y extent.
  double x, y_lo, y_hi, z;
  lat.position(0, 0, 0, x, y_lo, z);
  lat.position(0, m_ny - 1, 1, x, y_hi, z);
  m_rule.y_lo = y_lo - c.ice.diameter;
  m_rule.y_hi = y_hi + c.ice.diameter;
  m_rule.axis_x = axis_x;
  m_rule.axis_y = axis_y;
  m_rule.frag_r =
      c.ice.clear_fragment_distance >= 0.0 ? c.ice.clear_fragment_distance : c.pile.diameter;
  m_rule.x_up = -1e300;  // set at each event (rule())
  m_state.particles = lat.count();
}

double IceFeed::feedZoneEdge() const {
  const int c = -static_cast<int>(m_state.columns_fed + 1);  // the next column's ix
  double front = -1e300;
  for (int iy = 0; iy < m_ny; ++iy)
    for (int iz = 0; iz < m_nz; ++iz) {
      double x, y, z;
      m_lat.position(c, iy, iz, x, y, z);
      front = std::max(front, x);
    }
  return front + m_state.shift + m_d;
}

ClearRule IceFeed::rule() const {
  ClearRule r = m_rule;
  r.x_up = feedZoneEdge();
  return r;
}

int64_t IceFeed::gidCount() const {
  return m_lat.count() + m_state.columns_fed * static_cast<int64_t>(m_ny) * m_nz;
}

int64_t IceFeed::gidOf(int ix, int iy, int iz) const {
  if (ix >= 0) return m_lat.gidOf(ix, iy, iz);
  return m_lat.count() + (static_cast<int64_t>(-ix - 1) * m_ny + iy) * m_nz + iz;
}

std::vector<int64_t> IceFeed::clearing(ParticleSystem& ps, const Communicator& comm,
                                       std::vector<int32_t>& keep) const {
  std::vector<int32_t> marks;
  ps.clearMarks(rule(), marks);
  std::vector<int32_t> gone, cand;
  for (int32_t i = 0; i < static_cast<int32_t>(marks.size()); ++i) {
    if (marks[static_cast<size_t>(i)] == 1) gone.push_back(i);
    if (marks[static_cast<size_t>(i)] == 2) cand.push_back(i);
  }
  // Records of the removed and the fragment candidates only (on the GPU:
  // packed on the device, these few cross PCIe).
  std::vector<int32_t> both(gone);
  both.insert(both.end(), cand.begin(), cand.end());
  std::vector<double> rec;
  ps.packParticles(both, rec);
  auto word = [&](size_t k, int off) { return rec[k * kParticleRecordWords + off]; };
  // Message: [n_gone, gids..., n_cand, (gid, n_partners, partners...)...].
  std::vector<double> msg;
  msg.push_back(static_cast<double>(gone.size()));
  for (size_t k = 0; k < gone.size(); ++k) msg.push_back(word(k, kRec_gid));
  msg.push_back(static_cast<double>(cand.size()));
  std::vector<int64_t> my_cand_gid;
  for (size_t k = gone.size(); k < both.size(); ++k) {
    my_cand_gid.push_back(intFromWord(word(k, kRec_gid)));
    msg.push_back(word(k, kRec_gid));
    const size_t at = msg.size();
    msg.push_back(0.0);
    int np = 0;
    for (int s = 0; s < kMaxBonds; ++s)
      if (intFromWord(word(k, kRec_bond_status + s)) == kBondIntact) {
        msg.push_back(word(k, kRec_bond_partner + s));
        ++np;
      }
    msg[at] = static_cast<double>(np);
  }
  std::vector<double> all = comm.gatherv(msg, 0);
  comm.broadcast(all, 0);
  // Every rank parses the same words: the same decision everywhere.
  std::vector<int64_t> removed, cand_gid;
  std::vector<std::vector<int64_t>> cand_partners;
  for (size_t k = 0; k < all.size();) {
    const size_t ng = static_cast<size_t>(all[k++]);
    for (size_t q = 0; q < ng; ++q) removed.push_back(intFromWord(all[k++]));
    const size_t nc = static_cast<size_t>(all[k++]);
    for (size_t q = 0; q < nc; ++q) {
      cand_gid.push_back(intFromWord(all[k++]));
      const size_t np = static_cast<size_t>(all[k++]);
      std::vector<int64_t> p;
      for (size_t r = 0; r < np; ++r) p.push_back(intFromWord(all[k++]));
      cand_partners.push_back(std::move(p));
    }
  }
  std::sort(removed.begin(), removed.end());
  // Fragments: components of the intact-bond graph among the candidates; one
  // bonded to an element outside the region (nearer the pile, upstream) is
  // anchored and stays.
  std::vector<int> order(cand_gid.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return cand_gid[static_cast<size_t>(a)] < cand_gid[static_cast<size_t>(b)];
  });
  std::vector<int64_t> sorted_gid(cand_gid.size());
  for (size_t k = 0; k < order.size(); ++k) sorted_gid[k] = cand_gid[static_cast<size_t>(order[k])];
  const int nc = static_cast<int>(sorted_gid.size());
  std::vector<int> up(static_cast<size_t>(nc));
  std::iota(up.begin(), up.end(), 0);
  std::vector<char> anchored(static_cast<size_t>(nc), 0);
  for (int k = 0; k < nc; ++k)
    for (int64_t pg : cand_partners[static_cast<size_t>(order[static_cast<size_t>(k)])]) {
      if (contains(removed, pg)) continue;
      const auto it = std::lower_bound(sorted_gid.begin(), sorted_gid.end(), pg);
      if (it == sorted_gid.end() || *it != pg) {
        anchored[static_cast<size_t>(k)] = 1;
        continue;
      }
      const int a = root(up, k), b = root(up, static_cast<int>(it - sorted_gid.begin()));
      if (a != b) up[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> size(static_cast<size_t>(nc), 0);
  std::vector<char> comp_anchored(static_cast<size_t>(nc), 0);
  for (int k = 0; k < nc; ++k) {
    const int r = root(up, k);
    ++size[static_cast<size_t>(r)];
    comp_anchored[static_cast<size_t>(r)] |= anchored[static_cast<size_t>(k)];
  }
  std::vector<int64_t> fragments;
  for (int k = 0; k < nc; ++k) {
    const int r = root(up, k);
    if (!comp_anchored[static_cast<size_t>(r)] && size[static_cast<size_t>(r)] < m_fragment_size)
      fragments.push_back(sorted_gid[static_cast<size_t>(k)]);
  }
  // This rank's survivors.
  std::vector<char> drop(marks.size(), 0);
  for (int32_t i : gone) drop[static_cast<size_t>(i)] = 1;
  for (size_t k = 0; k < cand.size(); ++k)
    if (std::binary_search(fragments.begin(), fragments.end(), my_cand_gid[k]))
      drop[static_cast<size_t>(cand[k])] = 1;
  keep.clear();
  for (int32_t i = 0; i < static_cast<int32_t>(marks.size()); ++i)
    if (!drop[static_cast<size_t>(i)]) keep.push_back(i);
  removed.insert(removed.end(), fragments.begin(), fragments.end());
  std::sort(removed.begin(), removed.end());
  return removed;
}

void IceFeed::feed(ParticleSystem& ps, const SlabDecomposition& dec, const Communicator& comm,
                   double speed) {
  const int c = -static_cast<int>(m_state.columns_fed + 1);  // the new column's ix
  struct Site {
    int64_t gid;
    int ix, iy, iz;
    double x, y, z;  ///< reference lattice position
  };
  // The new column and the two downstream of it hold every partner of the
  // new elements (a bond spans at most D in x, the column offsets D/2).
  std::vector<Site> sites;
  for (int ix = c; ix <= c + 2; ++ix)
    for (int iy = 0; iy < m_ny; ++iy)
      for (int iz = 0; iz < m_nz; ++iz) {
        Site s{gidOf(ix, iy, iz), ix, iy, iz, 0, 0, 0};
        m_lat.position(ix, iy, iz, s.x, s.y, s.z);
        sites.push_back(s);
      }
  auto at = [&](int ix, int iy, int iz) -> const Site& {
    return sites[(static_cast<size_t>(ix - c) * m_ny + iy) * m_nz + iz];
  };
  FeedEditLists e;
  std::vector<std::pair<int64_t, int64_t>> adds;  // (existing element, new partner)
  ParticleStore fresh;
  std::vector<int32_t> mine;
  const int me = comm.rank();
  for (int iy = 0; iy < m_ny; ++iy)
    for (int iz = 0; iz < m_nz; ++iz) {
      const Site& s = at(c, iy, iz);
      // Every touching site (distance D, the lattice's rule) is bonded.
      std::vector<int64_t> partners;
      for (int ix = c; ix <= c + 2; ++ix)
        for (int y = std::max(0, iy - 1); y <= std::min(m_ny - 1, iy + 1); ++y)
          for (int z = std::max(0, iz - 1); z <= std::min(m_nz - 1, iz + 1); ++z) {
            const Site& t = at(ix, y, z);
            if (t.gid == s.gid) continue;
            const double d = std::sqrt((t.x - s.x) * (t.x - s.x) + (t.y - s.y) * (t.y - s.y) +
                                       (t.z - s.z) * (t.z - s.z));
            if (std::fabs(d - m_d) > m_tolerance) continue;
            partners.push_back(t.gid);
            if (ix != c) adds.emplace_back(t.gid, s.gid);
          }
      std::sort(partners.begin(), partners.end());
      const double x = s.x + m_state.shift;
      if (dec.owner(x) != me) continue;
      const int o = fresh.nOwned();
      fresh.resize(o + 1, o + 1);
      const size_t k = static_cast<size_t>(o);
      fresh.gid[k] = s.gid;
      fresh.flags[k] = kFlagBoundary;
      fresh.x[k] = fresh.x0[k] = x;
      fresh.y[k] = fresh.y0[k] = s.y;
      fresh.z[k] = fresh.z0[k] = s.z;
      fresh.vx[k] = speed;
      for (size_t b = 0; b < partners.size() && b < static_cast<size_t>(kMaxBonds); ++b) {
        fresh.bond_partner[k * kMaxBonds + b] = partners[b];
        fresh.bond_status[k * kMaxBonds + b] = kBondIntact;
      }
      mine.push_back(o);
    }
  std::vector<double> arrivals(mine.size() * kParticleRecordWords);
  forEachHost(static_cast<int>(mine.size()),
              PackParticles{fresh.view(), mine.data(), arrivals.data()});

  std::vector<int32_t> keep;
  e.removed = clearing(ps, comm, keep);
  ps.replaceOwned(keep, arrivals);
  ps.growGidSpace(gidCount() + static_cast<int64_t>(m_ny) * m_nz);

  std::sort(adds.begin(), adds.end());
  for (const auto& a : adds) {
    e.add_gid.push_back(a.first);
    e.add_partner.push_back(a.second);
  }
  // The oldest driven column joins the sheet; its lateral rows stay driven.
  const int released = c + m_nb;
  e.release_lo = gidOf(released, 0, 0);
  e.release_hi = e.release_lo + static_cast<int64_t>(m_ny) * m_nz;
  e.layers = m_nz;
  e.row_lo = m_nb;
  e.row_hi = m_ny - m_nb;
  ps.applyFeedEdit(e);

  const int64_t column = static_cast<int64_t>(m_ny) * m_nz;
  ++m_state.columns_fed;
  m_state.fed += column;
  m_state.removed += static_cast<int64_t>(e.removed.size());
  m_state.particles += column - static_cast<int64_t>(e.removed.size());
}

double domainLengthWithoutFeed(const Config& c) {
  return c.ice.speed * c.time.end_time + 2.0 * c.pile.diameter;
}

double domainLengthWithFeed(const Config& c) {
  const double gap = c.pile.gap >= 0.0 ? c.pile.gap : c.ice.diameter;
  return c.ice.boundary_rows * c.ice.diameter + c.ice.length + 0.5 * c.ice.diameter + gap +
         0.5 * c.pile.diameter + clearDownstream(c);
}

}  // namespace icedem
