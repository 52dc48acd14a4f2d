// A sheet at rest on calm water with no pile in reach stays at rest: the
// lattice starts at hydrostatic equilibrium of each column, the bonds carry
// the small imbalance between layers, and nothing breaks or drifts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/simulation.hpp"

using namespace icedem;

TEST(SheetAtRest, FloatsWithoutDriftOrFailure) {
  const Communicator comm = Communicator::world();
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/mpi_small.toml");
  c.ice.speed = 0.0;
  c.pile.gap = 0.5;  // far away
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  for (int k = 0; k < 1500; ++k) sim.step();  // 0.025 s, ~8 periods of a layer's bounce
  ParticleStore& h = sim.particles().host();
  double vmax = 0.0, dz = 0.0, dxy = 0.0;
  for (int i = 0; i < h.nOwned(); ++i) {
    const size_t k = static_cast<size_t>(i);
    vmax = std::max(vmax, std::sqrt(h.vx[k] * h.vx[k] + h.vy[k] * h.vy[k] + h.vz[k] * h.vz[k]));
    dz = std::max(dz, std::fabs(h.z[k] - h.z0[k]));
    dxy = std::max(dxy, std::hypot(h.x[k] - h.x0[k], h.y[k] - h.y0[k]));
  }
  vmax = comm.maxAll(vmax);
  dz = comm.maxAll(dz);
  dxy = comm.maxAll(dxy);
  if (comm.isRoot())
    std::printf("settling: max |dz| %.3g m, max |dxy| %.3g m, max |v| %.3g m/s\n", dz, dxy, vmax);
  // The layers settle against their bonds: the weight-buoyancy imbalance of
  // one element is at most m g = 0.42 N, on a bond of Kn = 1.7e7 N/m 2.5e-8 m,
  // a few bonds in series and the dynamic overshoot ~1e-7 m (observed 9e-8):
  // 1e-6 m bounds it. The settling velocity is ~omega x amplitude ~ 4e4 x 1e-7
  // ~ 4e-3 m/s at most (observed 3e-5): 1e-3 m/s. A sign error in buoyancy,
  // gravity or a bond would move the sheet by millimetres.
  EXPECT_LT(dz, 1e-6);
  EXPECT_LT(dxy, 1e-6);
  EXPECT_LT(vmax, 1e-3);
  EXPECT_EQ(sim.failuresTotal(), 0);
}

TEST(SheetUnderLoad, NoSpuriousFailuresAtTheDefaultStep) {
  // A 5-layer Bohai sheet (3 m x 1.5 m) pushed by its boundary rows with a
  // short ramp (0.05 s), no pile contact: at eq. 4's step (1.69e-5 s) the
  // lattice blew up within 300 steps (2,052 bonds broken, velocities of
  // 1.6 m/s; docs/validation.md); at the default step (the damped bound,
  // 9.35e-6 s) nothing breaks and the sheet moves with the boundary, V(t) =
  // 0.024 m/s at 6 ms.
  const Communicator comm = Communicator::world();
  // The step's stability does not depend on the rank count (the histories are
  // the same bit for bit on any number, tests/mpi/history_equality.sh), so
  // one rank.
  if (comm.size() > 1)
    GTEST_SKIP() << "run on one rank: stability does not depend on the rank count";
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/inputs/bohai_hybrid.toml");
  // 3 m x 1.5 m (about 14,400 elements, ~20 s on a loaded 2-core VM; the 6 m x
  // 3 m sheet took 80 s): an unstable step grows locally, not with the
  // sheet's size. Checked: the same sheet at 1.45 x the critical step
  // (time.stability_safety set in code past its (0, 1] input range) fails
  // the speed bound below (0.17 m/s) in these 640 steps.
  c.ice.length = 3.0;
  c.ice.width = 1.5;
  c.ice.ramp_time = 0.05;
  c.time.end_time = 0.006;
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  while (sim.stepIndex() < sim.model().steps) sim.step();
  ParticleStore& h = sim.particles().host();
  double vmax = 0.0;
  for (int i = 0; i < h.nOwned(); ++i) {
    const size_t k = static_cast<size_t>(i);
    vmax = std::max(vmax, std::sqrt(h.vx[k] * h.vx[k] + h.vy[k] * h.vy[k] + h.vz[k] * h.vz[k]));
  }
  vmax = comm.maxAll(vmax);
  EXPECT_EQ(sim.failuresTotal(), 0);
  // The far field moves at V(t) <= 0.024 m/s; the compression wave from the
  // boundary adds at most its own particle velocity (observed 0.034 m/s at
  // half the step): 0.1 m/s bounds it, an instability gives ~1 m/s.
  EXPECT_LT(vmax, 0.1);
}
