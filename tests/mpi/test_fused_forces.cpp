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
// fused sweep takes its bonds two at a time in packed doubles
// (BondPairPass::two) in two steps of three and one at a time in the third,
// so the packed law is compared with the scalar one of the two passes (a
// lane mixed up, or a bond whose law is not the scalar one to the bit, is a
// differing byte) at every chunk count. And ICEDEM_CPU_FUSED and
// ICEDEM_CPU_PACKED, which pick the paths, validated.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "environment_flag_check.hpp"
#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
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
  int64_t mismatches = 0, first_bad_step = -1, loaded_steps = 0, contact_steps = 0;
  std::string first_bad_field;
  while (two_pass.stepIndex() < two_pass.model().steps) {
    fused.particles().setFusedForces(true, chunk_counts[fused.stepIndex() % 4]);
    fused.particles().setPackedBonds(fused.stepIndex() % 3 != 2);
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

TEST(FusedForces, ABadPackedValueIsAnErrorNamingIt) {
  // ICEDEM_CPU_PACKED too (bonds two at a time or one at a time).
  expectBadSwitchValueIsAnError("ICEDEM_CPU_PACKED", "yes");
}
