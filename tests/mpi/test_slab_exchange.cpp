// Slab decomposition on 1, 2 and 3 ranks: bonds across a rank boundary break
// on both sides in the same step, particles migrate with their bonds and
// contact histories, and the two stored copies of every bond and contact stay
// bit-identical. Each check is combined over all ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "environment_flag_check.hpp"
#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/kernels/pack.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/simulation.hpp"

using namespace icedem;

namespace {

Config smallCase() {
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/mpi_small.toml");
  c.neighbor.rebalance_interval = 0;  // keep the cuts where the test puts them
  return c;
}

/// No history file, no progress lines.
RunOptions quiet() {
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  return ro;
}

/// Rows (gid, partner, status, state words) of every intact-or-broken bond
/// slot on this rank, gathered to rank 0.
std::vector<double> bondRows(Simulation& sim) {
  ParticleStore& h = sim.particles().host();
  std::vector<double> rows;
  for (int i = 0; i < h.nOwned(); ++i)
    for (int s = 0; s < kMaxBonds; ++s) {
      const size_t k = static_cast<size_t>(i) * kMaxBonds + static_cast<size_t>(s);
      if (h.bond_status[k] == kBondEmpty) continue;
      rows.push_back(wordFromInt(h.gid[static_cast<size_t>(i)]));
      rows.push_back(wordFromInt(h.bond_partner[k]));
      rows.push_back(wordFromInt(h.bond_status[k]));
#define ICEDEM_ROW(name) rows.push_back(h.name[k]);
      ICEDEM_BOND_REALS(ICEDEM_ROW)
#undef ICEDEM_ROW
    }
  return rows;
}
constexpr size_t kBondRow = 3 + 12;

/// Checks on rank 0 that the two copies of every bond agree bit for bit.
/// Returns the number of broken bonds (counted once), or -1 on a mismatch.
int64_t checkBondCopies(const Communicator& comm, const std::vector<double>& all) {
  if (!comm.isRoot()) return 0;
  std::map<std::pair<int64_t, int64_t>, size_t> at;
  for (size_t r = 0; r + kBondRow <= all.size(); r += kBondRow)
    at[{intFromWord(all[r]), intFromWord(all[r + 1])}] = r;
  int64_t broken = 0;
  for (const auto& [key, r] : at) {
    const auto other = at.find({key.second, key.first});
    if (other == at.end()) return -1;
    if (std::memcmp(&all[r + 2], &all[other->second + 2], (kBondRow - 2) * sizeof(double)) != 0)
      return -1;
    if (key.first < key.second && intFromWord(all[r + 2]) == kBondBroken) ++broken;
  }
  return broken;
}

/// The cut of a 2-rank run through the crushing zone: half a pile diameter
/// behind the sheet's front edge, so failures happen on both sides of it.
void cutThroughCrushingZone(Simulation& sim) {
  const int p = sim.comm().size();
  if (p == 1) return;
  std::vector<double> cuts = sim.decomposition().cuts();
  const double front = sim.lattice().xMax();
  for (int r = p - 1; r >= 1; --r)
    cuts[static_cast<size_t>(r)] =
        front - 0.5 * sim.config().pile.diameter - (p - 1 - r) * 2.0 * sim.model().cutoff;
  sim.decomposition().setCuts(cuts);
  sim.requestRebuild();
}

}  // namespace

TEST(SlabExchange, StraddlingBondsBreakIdenticallyOnBothSides) {
  const Communicator comm = Communicator::world();
  Simulation sim(smallCase(), comm, quiet());
  sim.setup();
  cutThroughCrushingZone(sim);
  int64_t straddling_broken = 0;
  bool consistent = true;
  // 0.032 s of simulated time (whatever the step: the bound depends on the
  // damping inputs), checked every 1/10 of it.
  const int64_t n = std::llround(0.032 / sim.model().dt), every = n / 10;
  for (int64_t k = 0; k < n && consistent; ++k) {
    sim.step();
    // Bonds whose partner is a ghost straddle the cut: record how many are broken.
    ParticleStore& h = sim.particles().host();
    int64_t mine = 0;
    for (int i = 0; i < h.nOwned(); ++i)
      for (int s = 0; s < kMaxBonds; ++s) {
        const size_t q = static_cast<size_t>(i) * kMaxBonds + static_cast<size_t>(s);
        if (h.bond_status[q] != kBondBroken) continue;
        const int64_t partner = h.bond_partner[q];
        bool partner_owned = false;
        for (int j = 0; j < h.nOwned() && !partner_owned; ++j)
          partner_owned = h.gid[static_cast<size_t>(j)] == partner;
        if (!partner_owned) ++mine;
      }
    if (k % every == every - 1) {
      const int64_t b = checkBondCopies(comm, comm.gatherv(bondRows(sim), 0));
      consistent = !comm.anyAll(b < 0);
      straddling_broken = comm.sumAll(mine);
    }
  }
  EXPECT_TRUE(consistent) << "the two copies of a bond differ";
  EXPECT_GT(sim.failuresTotal(), 0);
  if (comm.size() > 1) {
    EXPECT_GT(straddling_broken, 0) << "no bond across the cut broke";
  }
}

TEST(SlabExchange, MigratedParticlesKeepBondsAndContactHistory) {
  const Communicator comm = Communicator::world();
  Config c = smallCase();
  Simulation sim(c, comm, quiet());
  sim.setup();
  // Fixed cuts while the sheet drifts at 1 m/s: every particle near a cut
  // crosses it within a few hundred steps.
  // 0.039 s: ~3 cm of drift, most of a lattice column (D = 4.48 cm), by time
  // not steps (the step depends on the damping inputs).
  for (int64_t k = 0; k < std::llround(0.039 / sim.model().dt); ++k) sim.step();
  const int64_t migrated = comm.sumAll(sim.timers().migrated);
  if (comm.size() > 1) {
    EXPECT_GT(migrated, 0);
  }
  // Bond copies bit-identical after the migrations.
  const int64_t b = checkBondCopies(comm, comm.gatherv(bondRows(sim), 0));
  EXPECT_FALSE(comm.anyAll(b < 0));
  // Contact histories: the copy held by each side is the same vector.
  ParticleStore& h = sim.particles().host();
  std::vector<double> rows;
  for (int i = 0; i < h.nOwned(); ++i)
    for (int s = 0; s < kMaxContacts; ++s) {
      const size_t q = static_cast<size_t>(i) * kMaxContacts + static_cast<size_t>(s);
      if (h.contact_partner[q] < 0) continue;
      rows.insert(rows.end(), {wordFromInt(h.gid[static_cast<size_t>(i)]),
                               wordFromInt(h.contact_partner[q]), h.cs_x[q], h.cs_y[q], h.cs_z[q]});
    }
  const std::vector<double> all = comm.gatherv(rows, 0);
  bool ok = true;
  int64_t pairs = 0;
  if (comm.isRoot()) {
    std::map<std::pair<int64_t, int64_t>, size_t> at;
    for (size_t r = 0; r + 5 <= all.size(); r += 5)
      at[{intFromWord(all[r]), intFromWord(all[r + 1])}] = r;
    for (const auto& [key, r] : at) {
      const auto o = at.find({key.second, key.first});
      if (o == at.end() || std::memcmp(&all[r + 2], &all[o->second + 2], 3 * sizeof(double)) != 0)
        ok = false;
      ++pairs;
    }
  }
  EXPECT_FALSE(comm.anyAll(!ok)) << "contact histories differ between the two sides";
  EXPECT_GT(comm.sumAll(pairs), 0) << "no contact history to compare";
}

TEST(SlabExchange, ForcePartsSplitOwnedParticlesAtTheGhosts) {
  // The per-step ghost refresh overlaps the Interior forces: every owned
  // particle must be in exactly one part, and no Interior particle may read
  // a ghost (a listed neighbour or an intact bond partner beyond the owned
  // range), or its forces would use last step's ghost positions. Histories
  // equal on 1, 2 and 3 ranks (history_equality.sh) then follow.
  const Communicator comm = Communicator::world();
  Simulation sim(smallCase(), comm, quiet());
  sim.setup();
  cutThroughCrushingZone(sim);
  // 0.026 s: the sheet at the pile for ~15 ms, bonds across the cut broken,
  // so some particles read a ghost through a contact alone.
  for (int64_t k = 0; k < std::llround(0.026 / sim.model().dt); ++k) sim.step();
  ParticleSystem& ps = sim.particles();
  const std::vector<int32_t> interior = ps.forcePartList(ForcePart::Interior);
  const std::vector<int32_t> halo = ps.forcePartList(ForcePart::Halo);
  const ParticleView v = ps.host().view();
  std::vector<int> seen(static_cast<size_t>(v.n_owned), 0);
  bool ascending =
      std::is_sorted(interior.begin(), interior.end()) && std::is_sorted(halo.begin(), halo.end());
  int64_t ghost_by_contact_only = 0;  // read a ghost neighbour, no ghost bond partner
  auto readsGhost = [&](int i) {
    bool bond = false, nbr = false;
    for (int k = 0; k < kMaxBonds; ++k) {
      const int slot = bondSlot(v, i, k);
      if (v.bond_status[slot] == kBondIntact && v.bond_local[slot] >= v.n_owned) bond = true;
    }
    for (int k = 0; k < v.nbr_count[i]; ++k)
      if (v.nbr[neighborSlot(v, i, k)] >= v.n_owned) nbr = true;
    if (nbr && !bond) ++ghost_by_contact_only;
    return bond || nbr;
  };
  int64_t interior_reading_ghosts = 0, halo_not_reading = 0;
  for (int32_t i : interior) {
    ++seen[static_cast<size_t>(i)];
    if (readsGhost(i)) ++interior_reading_ghosts;
  }
  for (int32_t i : halo) {
    ++seen[static_cast<size_t>(i)];
    if (!readsGhost(i)) ++halo_not_reading;
  }
  const bool partition = std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; });
  EXPECT_FALSE(comm.anyAll(!partition)) << "a particle is in no part or in both";
  EXPECT_FALSE(comm.anyAll(!ascending));
  EXPECT_EQ(comm.sumAll(interior_reading_ghosts), 0);
  // Halo holds exactly the particles that read ghosts (none on one rank).
  EXPECT_EQ(comm.sumAll(halo_not_reading), 0);
  const int64_t halo_total = comm.sumAll(static_cast<int64_t>(halo.size()));
  if (comm.size() == 1) {
    EXPECT_EQ(halo_total, 0);
  } else {
    // Every rank has a neighbour, hence ghosts its particles read, and the
    // outer slabs (wider than two ghost widths here) have interior ones.
    EXPECT_FALSE(comm.anyAll(halo.empty())) << "a rank has no particle reading its ghosts";
    if (comm.rank() == 0 || comm.rank() == comm.size() - 1) {
      EXPECT_FALSE(interior.empty());
    }
    // In the intact lattice every ghost neighbour is also a bond partner;
    // the check must also have seen particles that read a ghost through a
    // broken bond's neighbour alone.
    EXPECT_GT(comm.sumAll(ghost_by_contact_only), 0);
  }
}

TEST(SlabExchange, TooManyRanksIsAnErrorBeforeAnyWork) {
  // 0.5 m of sheet (plus boundary rows) cannot be cut into slabs of at least
  // the ghost width 2r + skin = 0.0538 m for 100 ranks.
  EXPECT_THROW(SlabDecomposition(100, 0.0, 0.5, 0.0538), std::runtime_error);
  EXPECT_NO_THROW(SlabDecomposition(3, 0.0, 0.5, 0.0538));
}

TEST(SlabExchange, ABadGhostOverlapValueIsAnErrorNamingIt) {
  // ICEDEM_GHOST_OVERLAP chooses between two paths of the same bits (docs/gpu.md).
  expectBadSwitchValueIsAnError("ICEDEM_GHOST_OVERLAP", "yes");
}

TEST(SlabExchange, RebalanceCutsAtEqualCost) {
  const Communicator comm = Communicator::world();
  // Each rank holds the same ramp of costs along x: the cuts must split the
  // total cost evenly (to one bin) whatever the rank count.
  std::vector<double> x;
  std::vector<int32_t> cost;
  for (int i = 0; i < 1000; ++i) {
    x.push_back(i * 0.001);
    cost.push_back(1 + i / 100);
  }
  SlabDecomposition d(comm.size(), 0.0, 1.0, 0.01);
  const double imbalance = d.rebalance(comm, x.data(), cost.data(), static_cast<int>(x.size()));
  // One histogram bin holds at most 1/8192 of the range: the predicted
  // imbalance stays within a few percent of 1.
  EXPECT_LT(imbalance, 1.03);
}
