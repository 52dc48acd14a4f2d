// Undamped energy conservation of a bonded block (issue 14): with every
// dashpot off (restitution 1, bond.damping_ratio 0), no friction, no water
// drag and negligible gravity, the sheet is a conservative system. Its
// energy (kinetic, translational and rotational, plus the elastic energy of
// the bonds, the compressed contacts and the boundary springs) must not
// drift over 1e4 steps of velocity Verlet, from random small velocities that
// excite every lattice mode. A bond law that is not the gradient of its
// energy makes it drift: 10 % too much bending stiffness in the energy sum
// reads as a drift of 2.5e-3, above the 1e-3 allowed (observed 6e-5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/simulation.hpp"

using namespace icedem;

namespace {

/// Total mechanical energy of the sheet [J]. One rank holds every element.
double sheetEnergy(Simulation& sim) {
  ParticleStore& h = sim.particles().host();
  const ModelParameters& m = sim.model();
  const ParticleView v = h.view();
  const BondLaw& b = m.bond;
  const double r = m.radius;
  double e = 0.0;
  for (int i = 0; i < h.nOwned(); ++i) {
    const size_t k = static_cast<size_t>(i);
    e += 0.5 * m.mass * (h.vx[k] * h.vx[k] + h.vy[k] * h.vy[k] + h.vz[k] * h.vz[k]);
    e += 0.5 * m.inertia * (h.wx[k] * h.wx[k] + h.wy[k] * h.wy[k] + h.wz[k] * h.wz[k]);
    if (h.flags[k] & kFlagBoundary) {
      const double dy = h.y[k] - h.y0[k], dz = h.z[k] - h.z0[k];
      e += 0.5 * m.boundary_kn * (dy * dy + dz * dz);
    }
    for (int s = 0; s < kMaxBonds; ++s) {
      const int q = bondSlot(v, i, s);
      if (v.bond_status[q] != kBondIntact) continue;
      const int j = v.bond_local[q];
      if (!(v.gid[i] < v.gid[j])) continue;  // each bond once
      const double dx = v.x[j] - v.x[i], dy = v.y[j] - v.y[i], dz = v.z[j] - v.z[i];
      const double un = std::sqrt(dx * dx + dy * dy + dz * dz) - b.length;
      const double us2 = v.us_x[q] * v.us_x[q] + v.us_y[q] * v.us_y[q] + v.us_z[q] * v.us_z[q];
      const double ts2 = v.ts_x[q] * v.ts_x[q] + v.ts_y[q] * v.ts_y[q] + v.ts_z[q] * v.ts_z[q];
      e += 0.5 * b.knb * b.area * un * un + 0.5 * b.ksb * b.area * us2;
      e += 0.5 * b.ksb * b.polar * v.tn[q] * v.tn[q] + 0.5 * b.knb * b.inert * ts2;
    }
    for (int n = 0; n < v.nbr_count[i]; ++n) {  // contacts: normal spring only (no friction)
      const int j = v.nbr[neighborSlot(v, i, n)];
      if (!(v.gid[i] < v.gid[j])) continue;
      const double dx = v.x[j] - v.x[i], dy = v.y[j] - v.y[i], dz = v.z[j] - v.z[i];
      const double overlap = 2.0 * r - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (overlap > 0.0) e += 0.5 * m.ice_contact.kn * overlap * overlap;
    }
  }
  return e;
}

}  // namespace

TEST(EnergyConservation, UndampedBondedBlockDoesNotDrift) {
  const Communicator comm = Communicator::world();
  if (comm.size() > 1) GTEST_SKIP() << "the energy sum reads every element on one rank";
  Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/confined_block.toml");
  c.ice.restitution = 1.0;  // zeta 0: no contact dashpot
  c.bond.damping_ratio = 0.0;
  c.ice.friction = 0.0;  // no tangential contact spring (it loses its energy on release)
  c.water.drag = 0.0;
  c.water.drag_moment = 0.0;
  c.water.gravity = 1e-9;         // buoyancy and weight ~1e-10 N: no potential to track
  c.ice.speed = 1e-12;            // the boundary rows stay put (their x is prescribed)
  c.run.max_speed_factor = 1e12;  // the guard off: x max(V, 0.01 m/s) = 1e10 m/s
  c.pile.gap = 5.0;               // far away
  // An eighth of the undamped critical step, omega_max dt = 0.25. The
  // contacts make the forces non-smooth (a kink where an overlap opens), and
  // Verlet's energy error then drifts with (omega dt)^2 as energy spreads
  // between modes: measured over these 1e4 steps, -6e-5 of E0 at dt_crit /
  // 8, 3.5e-3 at dt_crit / 4, 0.13 at dt_crit / 2 (docs/validation.md). At
  // dt_crit / 8 what remains is the laws' own balance.
  const double dt_crit = deriveModel(c).dt_critical;
  c.time.dt = 0.125 * dt_crit;
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  {
    ParticleStore& h = sim.particles().host();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < h.nOwned(); ++i) {
      const size_t k = static_cast<size_t>(i);
      if (h.flags[k] & kFlagBoundary) continue;  // prescribed x velocity
      h.vx[k] = 1e-3 * u(rng);
      h.vy[k] = 1e-3 * u(rng);
      h.vz[k] = 1e-3 * u(rng);
      h.wx[k] = 0.05 * u(rng);
      h.wy[k] = 0.05 * u(rng);
      h.wz[k] = 0.05 * u(rng);
    }
  }
  const double e0 = sheetEnergy(sim);
  // Sampled every 5 steps (the top modes' period is ~25 steps at this dt;
  // the window means do not need every step).
  constexpr int kSteps = 10000, kWindow = 500, kEvery = 5;
  constexpr double kSamples = kWindow / kEvery;
  double first = 0.0, last = 0.0, lo = e0, hi = e0;
  for (int s = 1; s <= kSteps; ++s) {
    sim.step();
    if (s % kEvery != 0) continue;
    const double e = sheetEnergy(sim);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    if (s <= kWindow) first += e / kSamples;
    if (s > kSteps - kWindow) last += e / kSamples;
  }
  std::printf(
      "energy: E0 %.6g J, mean of the first / last %d steps %.6g / %.6g J (drift %.2e), "
      "range %.2e of E0\n",
      e0, kWindow, first, last, (last - first) / e0, (hi - lo) / e0);
  // Drift: window means agree to 1e-3 of E0 (observed 6e-5). The oscillation
  // averages out over a window of 500 steps (1.2 ms, more than a period of
  // the block's lowest mode, ~0.7 ms).
  EXPECT_LT(std::fabs(last - first), 1e-3 * e0);
  // Bounded: the instantaneous energy stays within 10 % of E0 (observed 0.5 %).
  EXPECT_LT(hi - lo, 0.1 * e0);
  sim.collectCounts();  // the tallies since the last history sample
  EXPECT_EQ(sim.failuresTotal(), 0);
}
