// The CPU's fused sweep (kernels/pair_forces.hpp FusedForces: blocks of
// evaluators' pairs, then their gathers) against the two passes (every pair,
// then every gather) on a sheet that cracks against the pile: every array of
// every rank's store (forces, torques, bond states and statuses, contact
// slots, counts, the pile's outputs) the same bytes after every step, with
// the sweep cut into 1, 2, 3 and 7 chunks in turn (the chunks of the
// threaded sweep, run one after another, last first; 128-position blocks). On 2 and 3 ranks the
// forces come in an Interior and a Halo part, both swept. A particle
// gathered before one of its pairs is evaluated sums a stale record, or
// files a contact history its pair then reads: a differing byte here. The
// fused sweep takes its bonds four at a time (BondPairPass::four, the AVX2
// build of the sweep, where this processor runs it), two at a time
// (BondPairPass::two) and one at a time in turn, step by step, so the packed
// laws are compared with the scalar one of the two passes (a lane mixed up,
// or a bond whose law is not the scalar one to the bit, is a differing byte)
// at every chunk count. And ICEDEM_CPU_FUSED and ICEDEM_CPU_LANES, which
// pick the paths, validated.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <vector>

#include "environment_flag_check.hpp"
#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/kernels/pair_forces.hpp"
#include "icedem/simulation.hpp"
#include "store_compare.hpp"

using namespace icedem;

namespace {

int64_t occupiedContactSlots(const ParticleStore& h) {
  int64_t n = 0;
  for (int64_t g : h.contact_partner) n += g >= 0;
  return n;
}

}  // namespace

TEST(FusedForces, SameBitsAsTwoPassesOnACrackingSheet) {
  const Communicator comm = Communicator::world();
  // The tiny case to 0.02 s: it meets the pile at ~0.015 s and its bonds
  // fail from then on (tests/cases/tiny.toml), so the comparison covers
  // breaking bonds, contact histories and the pile.
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml");
  c.time.end_time = 0.02;
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation fused(c, comm, ro), two_pass(c, comm, ro);
  fused.setup();
  two_pass.setup();
  two_pass.particles().setFusedForces(false);
  const int chunk_counts[4] = {1, 2, 3, 7};
  // Periods 3 (or 2) and 4: each chunk count meets each lane count.
  const bool four = fusedSweepAvx2Runs();
  const int lane_counts[3] = {four ? 4 : 2, 2, 1};
  const int n_lane_counts = four ? 3 : 2;
  if (!four && comm.isRoot())
    std::printf("[ info     ] no AVX2 sweep here: bonds two and one at a time only\n");
  int64_t mismatches = 0, first_bad_step = -1, loaded_steps = 0, contact_steps = 0;
  std::string first_bad_field;
  while (two_pass.stepIndex() < two_pass.model().steps) {
    fused.particles().setFusedForces(true, chunk_counts[fused.stepIndex() % 4]);
    fused.particles().setBondLanes(lane_counts[fused.stepIndex() % n_lane_counts]);
    fused.step();
    two_pass.step();
    // Every rank runs every step (the steps are collective): no early exit.
    const std::string diff = differingArrays(fused.particles().host(), two_pass.particles().host());
    if (!diff.empty() && mismatches++ == 0) {
      first_bad_step = fused.stepIndex();
      first_bad_field = diff;
    }
    loaded_steps += two_pass.pile().load().fx != 0.0;
    contact_steps += comm.sumAll(occupiedContactSlots(two_pass.particles().host())) > 0;
  }
  fused.collectCounts();
  two_pass.collectCounts();
  EXPECT_EQ(mismatches, 0) << "rank " << comm.rank() << ": first at step " << first_bad_step << ", "
                           << first_bad_field;
  // Not vacuous: bonds broke, the pile was loaded, elements touched.
  EXPECT_GT(two_pass.failuresTotal(), 0);
  EXPECT_EQ(fused.failuresTotal(), two_pass.failuresTotal());
  EXPECT_GT(loaded_steps, 100);
  EXPECT_GT(contact_steps, 100);
  if (comm.isRoot())
    std::printf(
        "[ info     ] %lld steps on %d rank(s): %lld failures, %lld steps loading the pile\n",
        static_cast<long long>(two_pass.stepIndex()), comm.size(),
        static_cast<long long>(two_pass.failuresTotal()), static_cast<long long>(loaded_steps));
}

TEST(FusedForces, ABadFusedValueIsAnErrorNamingIt) {
  // ICEDEM_CPU_FUSED chooses between two paths of the same bits.
  expectBadSwitchValueIsAnError("ICEDEM_CPU_FUSED", "on");
}

TEST(FusedForces, ABadLanesValueIsAnErrorNamingIt) {
  // ICEDEM_CPU_LANES chooses among paths of the same bits: 3 (or "yes") must
  // not silently pick one; 1 and 2 run on any processor.
  const Communicator comm = Communicator::world();
  const Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml");
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  // Constructing a Simulation must throw a ConfigError whose text has
  // every one of `needles`; `what` says which setting was accepted.
  auto expectRefused = [&](const std::string& what, std::initializer_list<const char*> needles) {
    try {
      Simulation sim(c, comm, ro);
      ADD_FAILURE() << what << " was accepted";
    } catch (const ConfigError& e) {
      for (const char* needle : needles)
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  for (const char* bad : {"3", "yes"}) {
    ASSERT_EQ(setenv("ICEDEM_CPU_LANES", bad, 1), 0);
    expectRefused(std::string("ICEDEM_CPU_LANES=") + bad, {"ICEDEM_CPU_LANES", "1, 2 or 4"});
  }
  for (const char* good : {"1", "2"}) {
    ASSERT_EQ(setenv("ICEDEM_CPU_LANES", good, 1), 0);
    Simulation sim(c, comm, ro);
    EXPECT_EQ(sim.particles().bondLanes(), std::atoi(good));
  }
  // 4 runs where the AVX2 sweep does, and is an error naming AVX2 elsewhere.
  ASSERT_EQ(setenv("ICEDEM_CPU_LANES", "4", 1), 0);
  if (fusedSweepAvx2Runs()) {
    Simulation sim(c, comm, ro);
    EXPECT_EQ(sim.particles().bondLanes(), 4);
  } else {
    expectRefused("ICEDEM_CPU_LANES=4 without the AVX2 sweep", {"AVX2"});
  }
  unsetenv("ICEDEM_CPU_LANES");
  // The knob it replaced is an error naming its successor, not ignored.
  ASSERT_EQ(setenv("ICEDEM_CPU_PACKED", "1", 1), 0);
  expectRefused("ICEDEM_CPU_PACKED=1 (silently ignored)", {"ICEDEM_CPU_LANES"});
  unsetenv("ICEDEM_CPU_PACKED");
  // Unset: the widest this processor runs.
  EXPECT_EQ(Simulation(c, comm, ro).particles().bondLanes(), fusedSweepAvx2Runs() ? 4 : 2);
}
