// The batched rebuild check (Simulation::checkInterval's bound): checked
// every few steps instead of every step, the neighbour lists are rebuilt on
// exactly the same steps, and the run is the same bit for bit, on any rank
// count; and the batching does skip checks (the host's per-step round trip
// it exists to remove).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/simulation.hpp"

using namespace icedem;

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(RebuildSchedule, BatchedChecksRebuildOnTheSameSteps) {
  const Communicator comm = Communicator::world();
  // One rank, and two for the collective check (agree); three would add
  // about a minute of CI on two cores for nothing new.
  if (comm.size() > 2) GTEST_SKIP() << "run at 1 and 2 ranks";
  // The tiny case into its first contact with the pile (at ~0.015 s): the
  // sheet drifts at 1 m/s, elements are pushed along the pile.
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml");
  c.time.end_time = 0.02;
  // A tenth of the default skin: half a skin is ~50 steps of the drift, so
  // lists are rebuilt often and the checks run close to their limit.
  c.neighbor.skin = 0.02;
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  RunOptions every = ro;
  every.check_rebuild_every_step = true;
  Simulation batched(c, comm, ro), reference(c, comm, every);
  batched.setup();
  reference.setup();
  std::vector<int64_t> steps_batched, steps_reference;
  int64_t load_mismatch = 0, loaded_steps = 0;
  while (reference.stepIndex() < reference.model().steps) {
    const int64_t rb = batched.timers().rebuilds, rr = reference.timers().rebuilds;
    batched.step();
    reference.step();
    if (batched.timers().rebuilds != rb) steps_batched.push_back(batched.stepIndex());
    if (reference.timers().rebuilds != rr) steps_reference.push_back(reference.stepIndex());
    load_mismatch += !sameBits(batched.pile().load().fx, reference.pile().load().fx);
    loaded_steps += reference.pile().load().fx != 0.0;
  }
  batched.collectCounts();
  reference.collectCounts();
  if (comm.isRoot())
    std::printf("[ info     ] %zu rebuilds in %lld steps; %lld checks batched, %lld every step\n",
                steps_reference.size(), static_cast<long long>(reference.stepIndex()),
                static_cast<long long>(batched.timers().checks),
                static_cast<long long>(reference.timers().checks));
  // Rebuilds happen here, so the comparison has something to compare.
  EXPECT_GT(steps_reference.size(), 10u);
  EXPECT_EQ(steps_batched, steps_reference);
  EXPECT_EQ(load_mismatch, 0);
  EXPECT_GT(loaded_steps, 100);  // the pile is loaded: contacts are compared too
  EXPECT_EQ(batched.failuresTotal(), reference.failuresTotal());
  // Every step was a check in the reference; the bound allows up to 8 steps
  // between checks away from a rebuild, so at least half are skipped.
  EXPECT_EQ(reference.timers().checks, reference.stepIndex() - steps_reference.size());
  EXPECT_LT(2 * batched.timers().checks, reference.timers().checks)
      << batched.timers().checks << " checks batched, " << steps_reference.size() << " rebuilds";
}
