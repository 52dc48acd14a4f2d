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

// The bound's assumption (speeds and accelerations grow at most G-fold
// between checks) is verified afterwards: an element kicked between two
// batched checks to 50 times the sheet's drift speed moves farther in one
// step than the bound allowed for the whole interval (its bonds pull it
// back within a few steps: an oscillation of ~2 mm, so the kick must be
// large to show); the next check must see the largest overrun grow past the
// bound, count a miss and double G. Without the kick
// the same run has no miss (the reference of the first test shows 0).
TEST(RebuildSchedule, AnElementOutrunningTheBoundIsCaughtAtTheNextCheck) {
  const Communicator comm = Communicator::world();
  if (comm.size() > 2) GTEST_SKIP() << "run at 1 and 2 ranks";
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml");
  c.time.end_time = 0.006;  // drift only: before the first pile contact (~0.015 s)
  c.neighbor.skin = 0.02;
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  // Half way, just after a check that batched at least 4 steps (so the kick
  // falls inside a batched interval, not on a check).
  const int64_t half = sim.model().steps / 2;
  while (sim.stepIndex() < half || sim.nextCheckStep() - sim.stepIndex() < 4) {
    ASSERT_LT(sim.stepIndex(), sim.model().steps) << "no batched check to kick after";
    sim.step();
  }
  EXPECT_EQ(sim.timers().check_bound_misses, 0) << "no miss before the kick";
  // Kick the first free owned element of rank 0 along +x (the drift, so the
  // motion adds to the drift's) at 50 m/s (the sheet drifts at 1 m/s; the
  // guard allows 1000 m/s; the boundary
  // rows' velocity is prescribed, so a kick there would be undone).
  if (comm.isRoot()) {
    ParticleView v = sim.particles().host().view();
    int i = 0;
    while (i < v.n_owned && (v.flags[i] & kFlagBoundary)) ++i;
    ASSERT_LT(i, v.n_owned);
    v.vx[i] += 50.0;
  }
  const int64_t checks_before = sim.timers().checks + sim.timers().rebuilds;
  while (sim.stepIndex() < sim.model().steps) sim.step();
  EXPECT_GT(sim.timers().checks + sim.timers().rebuilds, checks_before + 2);
  EXPECT_GE(sim.timers().check_bound_misses, 1) << "the kicked element was not caught";
}
