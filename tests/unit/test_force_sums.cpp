/// \file test_force_sums.cpp
/// The assembled force kernels (BondForceSum, ContactForceSum through
/// ComputeForces, kernels/forces.hpp; the CPU's once-per-pair evaluation,
/// kernels/pair_forces.hpp) on small configurations run through the CPU
/// backend, in the manner of HOOMD-blue's and CabanaPD's small-configuration
/// tests: Newton's third law, the same bits when two gids swap, a pair's sum
/// independent of the other pairs, a contact slot freed, the 17th contact's
/// overflow, a failure counted once, the restitution of a simulated
/// collision against the closed form of the law the code builds, and the
/// pair-once evaluation against ComputeForces on every particle, bit for bit.
///
/// The laws come from the configuration through deriveModel, as in a run, so
/// the tests hold whatever the damping and failure constants are: each
/// asserts an invariant or compares with a closed form evaluated from the
/// same law. The pairs are in free space: above the water (no buoyancy or
/// drag), no gravity (it is not a pair force, and the third law is checked
/// bit for bit), the pile far away.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/core/for_each_host.hpp"
#include "icedem/kernels/forces.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_system.hpp"
#include "icedem/physics/bond_state.hpp"
#include "store_compare.hpp"

namespace icedem {
namespace {

// --- Fixture ------------------------------------------------------------------

Config demoCase(const std::vector<std::string>& overrides = {}) {
  return loadConfig(ICEDEM_SOURCE_DIR "/inputs/demo.toml", overrides);
}

/// The run's StepParams (runStepParams, as Simulation::stepParams), for a
/// pair in free space: no gravity, a fixed pile
/// 1 km away.
StepParams freeSpaceParams(const Config& c, const ModelParameters& m) {
  StepParams s = runStepParams(c, m);
  s.gravity = 0.0;
  // Static: the StepParams point at it (as at the backend's pile).
  static PileState far{};
  far.fixed = 1;
  far.x0 = far.y0 = 1.0e3;
  far.radius = m.pile_radius;
  s.pile = &far;
  return s;
}

/// 10 m above the water level: no submerged volume, so no water load.
double airZ(const ModelParameters& m) { return m.water.level + 10.0; }

struct Body {
  int64_t gid;
  Vec3 x, v, w;
};

void rebuild(ParticleSystem& sys, const ModelParameters& m) {
  const double inf = std::numeric_limits<double>::infinity();
  const NeighborBuild nb{m.cutoff, 2.0 * m.radius, 0.5 * m.skin, inf, -inf, inf, m.cutoff};
  ASSERT_EQ(sys.buildNeighbors(nb), 0) << "neighbour list overflow";
}

/// A CPU backend holding `bodies` as owned particles (no ghosts), `bonds`
/// as pairs of indices into `bodies` bonded in slot order, neighbour lists
/// built. gids must be below `global_count`.
ParticleSystem makeSystem(const ModelParameters& m, const std::vector<Body>& bodies,
                          const std::vector<std::pair<int, int>>& bonds, int64_t global_count) {
  ParticleSystem sys(global_count);
  ParticleStore& h = sys.host();
  const int n = static_cast<int>(bodies.size());
  h.resize(n, n);
  std::vector<int> used(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const Body& b = bodies[static_cast<size_t>(i)];
    const size_t k = static_cast<size_t>(i);
    h.gid[k] = b.gid;
    h.flags[k] = 0;
    h.x[k] = h.x0[k] = b.x.x;
    h.y[k] = h.y0[k] = b.x.y;
    h.z[k] = h.z0[k] = b.x.z;
    h.vx[k] = b.v.x;
    h.vy[k] = b.v.y;
    h.vz[k] = b.v.z;
    h.wx[k] = b.w.x;
    h.wy[k] = b.w.y;
    h.wz[k] = b.w.z;
  }
  for (const auto& pr : bonds) {
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? pr.first : pr.second, j = side == 0 ? pr.second : pr.first;
      const size_t slot = static_cast<size_t>(i) * kMaxBonds + used[static_cast<size_t>(i)]++;
      h.bond_partner[slot] = bodies[static_cast<size_t>(j)].gid;
      h.bond_status[slot] = kBondIntact;
    }
  }
  rebuild(sys, m);
  return sys;
}

Vec3 forceOf(ParticleStore& h, int i) {
  const size_t k = static_cast<size_t>(i);
  return {h.fx[k], h.fy[k], h.fz[k]};
}
Vec3 torqueOf(ParticleStore& h, int i) {
  const size_t k = static_cast<size_t>(i);
  return {h.tx[k], h.ty[k], h.tz[k]};
}
Vec3 posOf(ParticleStore& h, int i) {
  const size_t k = static_cast<size_t>(i);
  return {h.x[k], h.y[k], h.z[k]};
}

void expectBitsEqual(Vec3 a, Vec3 b, const std::string& what) {
  EXPECT_EQ(a.x, b.x) << what << " x";
  EXPECT_EQ(a.y, b.y) << what << " y";
  EXPECT_EQ(a.z, b.z) << what << " z";
}

/// Rounding bound for a sum of a few products of O(|scale|) terms: 1e-12
/// relative is ~5000 ulps, far below any wrong term (O(1) relative).
void expectVecNear(Vec3 a, Vec3 b, double scale, const std::string& what) {
  const double tol = 1e-12 * scale;
  EXPECT_NEAR(a.x, b.x, tol) << what << " x";
  EXPECT_NEAR(a.y, b.y, tol) << what << " y";
  EXPECT_NEAR(a.z, b.z, tol) << what << " z";
}

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

/// One step of the run's integrator (Simulation::step without communication).
void step(ParticleSystem& sys, const StepParams& s) {
  sys.kickDrift(s, s.ice_speed);
  sys.computeForces(s);
  sys.kick(s);
}

// An oblique axis so no component mix-up hides behind a coordinate axis.
const Vec3 kAxis = unit(Vec3{1.0, 2.0, 2.0});
// Two directions normal to it.
const Vec3 kT1 = unit(cross(kAxis, Vec3{0.0, 0.0, 1.0}));
const Vec3 kT2 = cross(kAxis, kT1);

// --- Newton's third law -------------------------------------------------------

// The angular momentum of a pair about a's centre changes at
// t_a + t_b + (x_b - x_a) x f_b. Eq. 10 puts each sphere's contact point at r
// from its centre (not at the middle of the overlap), so it is conserved only
// up to (2r - dist) n x f_a, the moment of the pair force over the gap or
// overlap between the two contact points; the bond disc (section 2.4) sits at
// the same points. Returns that residual, which must vanish.
Vec3 angularMomentumResidual(ParticleStore& h, int a, int b, double r) {
  const Vec3 d = posOf(h, b) - posOf(h, a);
  const double dist = norm(d);
  const Vec3 n = (1.0 / dist) * d;
  const Vec3 fa = forceOf(h, a), fb = forceOf(h, b);
  return torqueOf(h, a) + torqueOf(h, b) + cross(d, fb) - (2.0 * r - dist) * cross(n, fa);
}

TEST(ForceSums, BondedPairThirdLawBitForBit) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  // Stretched by 1e-4 D (well below the strength: sigma ~ kn_b 4.5e-6 m =
  // 0.05 MPa), moving and spinning in every direction.
  const Vec3 xa{0.3, -0.2, airZ(m)};
  const std::vector<Body> bodies = {
      {0, xa, {0.01, -0.02, 0.005}, {1.0, -2.0, 0.5}},
      {1, xa + (D * (1.0 + 1e-4)) * kAxis, {-0.015, 0.01, 0.02}, {-0.5, 1.5, 2.0}}};
  ParticleSystem sys = makeSystem(m, bodies, {{0, 1}}, 2);
  sys.computeForces(s);
  ParticleStore& h = sys.host();
  const Vec3 fa = forceOf(h, 0), fb = forceOf(h, 1);
  ASSERT_GT(norm(fa), 0.0);
  ASSERT_EQ(h.bond_status[0], kBondIntact);
  // Each side evaluates the pair in gid order and negates: exact.
  expectBitsEqual(fb, (-1.0) * fa, "f_b = -f_a");
  const Vec3 res = angularMomentumResidual(h, 0, 1, m.radius);
  expectVecNear(res, {0.0, 0.0, 0.0}, D * norm(fa) + norm(torqueOf(h, 0)), "angular momentum");
  // The two copies of the bond state are the same bits.
  EXPECT_EQ(h.us_x[0], h.us_x[kMaxBonds]);
  EXPECT_EQ(h.ts_y[0], h.ts_y[kMaxBonds]);
  EXPECT_EQ(h.tn[0], h.tn[kMaxBonds]);
}

TEST(ForceSums, PureTwistGivesOppositeTorquesAndNoForce) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  // Spins about the bond axis only: no tangential motion at the disc, so the
  // bond's twisting moment is the only load, equal and opposite.
  const Vec3 xa{0.0, 0.0, airZ(m)};
  const std::vector<Body> bodies = {{0, xa, {0, 0, 0}, 3.0 * kAxis},
                                    {1, xa + D * kAxis, {0, 0, 0}, (-2.0) * kAxis}};
  ParticleSystem sys = makeSystem(m, bodies, {{0, 1}}, 2);
  for (int k = 0; k < 3; ++k) step(sys, s);  // the twist accumulates
  ParticleStore& h = sys.host();
  const Vec3 ta = torqueOf(h, 0), tb = torqueOf(h, 1);
  ASSERT_GT(norm(ta), 0.0);
  // Opposite up to rounding: n is computed from the positions, so it is
  // parallel to the spins only to rounding, and the shear spring sees a
  // tangential velocity of that order.
  expectVecNear(tb, (-1.0) * ta, norm(ta), "t_b = -t_a");
  // Along the axis (a twisting moment), and no force beyond rounding of the
  // normal spring (the distance stays D to within rounding).
  EXPECT_NEAR(std::fabs(dot(ta, kAxis)), norm(ta), 1e-12 * norm(ta));
  EXPECT_LT(norm(forceOf(h, 0)), 1e-6 * norm(ta) / D);
}

TEST(ForceSums, ContactPairThirdLawBitForBit) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  // Unbonded, overlapping by 0.5 % of D, sliding and spinning: the normal
  // spring and dashpot and the tangential spring and dashpot all act.
  const Vec3 xa{-0.1, 0.4, airZ(m)};
  const std::vector<Body> bodies = {
      {0, xa, {0.02, 0.0, -0.01}, {0.0, 4.0, -1.0}},
      {1, xa + (D * 0.995) * kAxis, {-0.01, 0.03, 0.0}, {2.0, 0.0, 1.0}}};
  ParticleSystem sys = makeSystem(m, bodies, {}, 2);
  // Positions held: the shear history grows by dt vt each evaluation (a
  // step would push the pair apart within a few steps).
  for (int k = 0; k < 5; ++k) sys.computeForces(s);
  ParticleStore& h = sys.host();
  const Vec3 fa = forceOf(h, 0), fb = forceOf(h, 1);
  ASSERT_GT(norm(fa), 0.0);
  expectBitsEqual(fb, (-1.0) * fa, "f_b = -f_a");
  // Eq. 10: M = r n x Fs on both spheres, the same vector.
  expectBitsEqual(torqueOf(h, 1), torqueOf(h, 0), "t_b = t_a");
  ASSERT_GT(norm(torqueOf(h, 0)), 0.0);
  expectVecNear(angularMomentumResidual(h, 0, 1, m.radius), {0.0, 0.0, 0.0}, D * norm(fa),
                "angular momentum");
  // Both copies of the pair's shear history, same slot, same bits.
  EXPECT_EQ(h.contact_partner[0], 1);
  EXPECT_EQ(h.contact_partner[kMaxContacts], 0);
  EXPECT_EQ(h.cs_x[0], h.cs_x[kMaxContacts]);
  EXPECT_EQ(h.cs_y[0], h.cs_y[kMaxContacts]);
  EXPECT_EQ(h.cs_z[0], h.cs_z[kMaxContacts]);
  EXPECT_GT(std::fabs(h.cs_x[0]) + std::fabs(h.cs_y[0]) + std::fabs(h.cs_z[0]), 0.0);
}

// --- Superposition: a particle's force is its pairs' results in order --------

TEST(ForceSums, ThreeParticlesSumTheirPairsInDocumentedOrder) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  // 0-1 bonded (stretched), 0-2 touching, not bonded (compressed); 1 and 2
  // apart (2.3 r: listed neighbours, not touching).
  const Vec3 x0{0.0, 0.0, airZ(m)};
  const Body b0{0, x0, {0.01, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  const Body b1{1, x0 + (D * 1.0002) * kAxis, {0.0, -0.01, 0.0}, {1.0, 0.0, 0.0}};
  const Body b2{2, x0 + (D * 0.996) * kT1, {0.0, 0.0, 0.02}, {0.0, -1.0, 0.0}};
  ASSERT_GT(norm(b2.x - b1.x), D);
  ParticleSystem all = makeSystem(m, {b0, b1, b2}, {{0, 1}}, 3);
  ParticleSystem p01 = makeSystem(m, {b0, b1}, {{0, 1}}, 3);
  ParticleSystem p02 = makeSystem(m, {b0, b2}, {}, 3);
  for (ParticleSystem* sys : {&all, &p01, &p02}) sys->computeForces(s);
  ParticleStore &h = all.host(), &h01 = p01.host(), &h02 = p02.host();
  // Particle 0: bonds first (slot order), then contacts (gid order); each
  // pair's result does not depend on the other pairs, so the sum is the
  // same additions in the same order (ARCHITECTURE.md, "Sums are in fixed
  // order"): the same bits.
  expectBitsEqual(forceOf(h, 0), forceOf(h01, 0) + forceOf(h02, 0), "f_0");
  expectBitsEqual(torqueOf(h, 0), torqueOf(h01, 0) + torqueOf(h02, 0), "t_0");
  expectBitsEqual(forceOf(h, 1), forceOf(h01, 1), "f_1");
  expectBitsEqual(forceOf(h, 2), forceOf(h02, 1), "f_2");
  // And the three forces cancel (rounding of one addition on particle 0).
  const Vec3 total = forceOf(h, 0) + forceOf(h, 1) + forceOf(h, 2);
  expectVecNear(total, {0.0, 0.0, 0.0}, norm(forceOf(h01, 0)) + norm(forceOf(h02, 0)), "sum f");
  ASSERT_GT(norm(forceOf(h01, 0)), 0.0);
  ASSERT_GT(norm(forceOf(h02, 0)), 0.0);
}

// --- The same bits when two gids swap ----------------------------------------

// A bonded pair squeezed below D, sliding and spinning, run for 40 steps
// twice: once with P = gid 0, Q = gid 1 stored in that order, once with the
// gids swapped and the storage order reversed. The pair is then evaluated
// from the other side (n reversed, every relative quantity negated), which
// IEEE arithmetic does exactly: positions, velocities, forces are the same
// bits at every step, and the stored shear histories (of b relative to a)
// are the negatives. The pair oscillates about D, so the contact acts in
// part of the steps (counted, so the test cannot pass without it).
TEST(ForceSums, SwappingTheGidsOfAPairGivesTheSameBits) {
  for (const char* model : {"hybrid", "mohr_coulomb"}) {
    const Config c = demoCase({std::string("bond.model=") + model});
    const ModelParameters m = deriveModel(c);
    const StepParams s = freeSpaceParams(c, m);
    const double D = 2.0 * m.radius;
    const Vec3 xp{0.05, 0.05, airZ(m)};
    const Vec3 xq = xp + (D * 0.9999) * kAxis + (1e-5 * D) * kT2;
    const Vec3 vp{0.001, -0.002, 0.003}, vq{-0.002, 0.001, 0.0};
    const Vec3 wp{0.1, -0.3, 0.2}, wq{-0.2, 0.05, 0.1};
    ParticleSystem a = makeSystem(m, {{0, xp, vp, wp}, {1, xq, vq, wq}}, {{0, 1}}, 2);
    ParticleSystem b = makeSystem(m, {{0, xq, vq, wq}, {1, xp, vp, wp}}, {{0, 1}}, 2);
    ParticleStore &ha = a.host(), &hb = b.host();
    int contact_steps = 0;
    for (int k = 0; k < 40; ++k) {
      step(a, s);
      step(b, s);
      contact_steps += ha.contact_partner[0] == 1;
      // P is local 0 in a, local 1 in b.
      for (int pa = 0; pa < 2; ++pa) {
        const int pb = 1 - pa;
        const std::string who =
            std::string(model) + (pa == 0 ? " P " : " Q ") + "step " + std::to_string(k) + " ";
        expectBitsEqual(posOf(hb, pb), posOf(ha, pa), who + "position");
        expectBitsEqual(forceOf(hb, pb), forceOf(ha, pa), who + "force");
        expectBitsEqual(torqueOf(hb, pb), torqueOf(ha, pa), who + "torque");
        const size_t ka = static_cast<size_t>(pa), kb = static_cast<size_t>(pb);
        EXPECT_EQ(hb.vx[kb], ha.vx[ka]) << who;
        EXPECT_EQ(hb.wz[kb], ha.wz[ka]) << who;
        const size_t ca = ka * kMaxContacts, cb = kb * kMaxContacts;
        EXPECT_EQ(hb.cs_y[cb], -ha.cs_y[ca]) << who << "contact shear";
        const size_t sa = ka * kMaxBonds, sb = kb * kMaxBonds;
        EXPECT_EQ(hb.us_x[sb], -ha.us_x[sa]) << who << "bond shear";
        EXPECT_EQ(hb.ts_z[sb], -ha.ts_z[sa]) << who << "bond bending";
        EXPECT_EQ(hb.tn[sb], ha.tn[sa]) << who << "bond twist";
      }
      if (::testing::Test::HasFailure()) break;
    }
    // The comparison is not vacuous: both laws acted and the bond held.
    EXPECT_GT(contact_steps, 0) << model << ": the contact never acted";
    EXPECT_LT(contact_steps, 40) << model << ": the pair never opened";
    EXPECT_NE(ha.us_x[0], 0.0) << model;
    EXPECT_EQ(ha.bond_status[0], kBondIntact) << model;
  }
}

// --- Contact slots ------------------------------------------------------------

int occupiedSlots(ParticleStore& h, int i) {
  int n = 0;
  for (int k = 0; k < kMaxContacts; ++k)
    n += h.contact_partner[static_cast<size_t>(i) * kMaxContacts + k] >= 0;
  return n;
}

TEST(ForceSums, ContactSlotFreedWhenThePairStopsTouching) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  const Vec3 xa{0.0, 0.0, airZ(m)};
  const Vec3 vt = 0.05 * kT1;  // b slides past a
  ParticleSystem sys = makeSystem(
      m, {{0, xa, {0, 0, 0}, {0, 0, 0}}, {1, xa + 0.999 * D * kAxis, vt, {0, 0, 0}}}, {}, 2);
  ParticleStore& h = sys.host();
  sys.computeForces(s);
  sys.computeForces(s);
  ASSERT_EQ(occupiedSlots(h, 0), 1);
  ASSERT_EQ(occupiedSlots(h, 1), 1);
  ASSERT_GT(std::fabs(h.cs_x[0]) + std::fabs(h.cs_y[0]) + std::fabs(h.cs_z[0]), 0.0);
  // Apart, still in each other's neighbour list (1.001 D < cutoff): freed
  // on both sides, displacement zeroed.
  h.x[1] = xa.x + 1.001 * D * kAxis.x;
  h.y[1] = xa.y + 1.001 * D * kAxis.y;
  h.z[1] = xa.z + 1.001 * D * kAxis.z;
  sys.computeForces(s);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(occupiedSlots(h, i), 0) << i;
    const size_t q = static_cast<size_t>(i) * kMaxContacts;
    EXPECT_EQ(h.cs_x[q], 0.0);
    EXPECT_EQ(h.cs_y[q], 0.0);
    EXPECT_EQ(h.cs_z[q], 0.0);
    EXPECT_EQ(forceOf(h, i).x, 0.0);
  }
  // Touching again: the history restarts at one step of sliding, dt vt
  // (the stored displacement of the earlier contact is gone).
  h.x[1] = xa.x + 0.999 * D * kAxis.x;
  h.y[1] = xa.y + 0.999 * D * kAxis.y;
  h.z[1] = xa.z + 0.999 * D * kAxis.z;
  sys.computeForces(s);
  ASSERT_EQ(h.contact_partner[0], 1);
  expectVecNear(Vec3{h.cs_x[0], h.cs_y[0], h.cs_z[0]}, s.dt * vt, s.dt * norm(vt), "fresh history");
}

// Fibonacci points on a sphere: an even spread of n directions.
std::vector<Vec3> sphereDirections(int n) {
  std::vector<Vec3> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    d.push_back({rho * std::cos(golden * k), rho * std::sin(golden * k), z});
  }
  return d;
}

struct Crowd {
  int64_t overflow;
  int centre_slots;
  bool highest_partner_stored;
  Vec3 total_force;
  double force_scale;
};

// A centre (gid 8) with `n` overlapping spheres around it at 1.9 r, gids 0-7
// and 9..n: every pair with the centre touches; the outer ones touch a few
// of each other, well under 16 each.
Crowd crowd(int n) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double r = m.radius;
  const Vec3 centre{0.0, 0.0, airZ(m)};
  std::vector<Body> bodies = {{8, centre, {0, 0, 0}, {0, 0, 0}}};
  int64_t g = 0;
  for (const Vec3& d : sphereDirections(n)) {
    if (g == 8) ++g;
    bodies.push_back({g++, centre + (1.9 * r) * d, 0.01 * d, {0, 0, 0}});
  }
  ParticleSystem sys = makeSystem(m, bodies, {}, g);
  sys.computeForces(s);
  ParticleStore& h = sys.host();
  Crowd out{};
  out.overflow = sys.counts().overflow;
  out.centre_slots = occupiedSlots(h, 0);
  for (int k = 0; k < kMaxContacts; ++k)
    out.highest_partner_stored |= h.contact_partner[k] == g - 1;
  for (int i = 0; i < h.nOwned(); ++i) {
    out.total_force += forceOf(h, i);
    out.force_scale += norm(forceOf(h, i));
  }
  return out;
}

TEST(ForceSums, SeventeenthContactOverflowsAndStillActs) {
  // 16 contacts fit the 16 slots.
  const Crowd full = crowd(kMaxContacts);
  EXPECT_EQ(full.overflow, 0);
  EXPECT_EQ(full.centre_slots, kMaxContacts);
  EXPECT_TRUE(full.highest_partner_stored);
  // The 17th, in gid order the highest partner, finds no slot: counted once
  // (only the centre has more than 16 contacts), its history not kept.
  const Crowd over = crowd(kMaxContacts + 1);
  EXPECT_EQ(over.overflow, 1);
  EXPECT_EQ(over.centre_slots, kMaxContacts);
  EXPECT_FALSE(over.highest_partner_stored);
  // It still pushes: every pair acts on both sides, so the forces cancel
  // (rounding of 18 sums of up to 17 terms; a dropped contact would leave
  // one pair force, O(force_scale / 17), uncancelled).
  expectVecNear(over.total_force, {0.0, 0.0, 0.0}, 10.0 * over.force_scale, "sum of forces");
  ASSERT_GT(over.force_scale, 0.0);
}

// --- A bond failing is counted once -------------------------------------------

// A bonded pair pulled apart at a constant rate (displacement controlled, so
// no damping value matters), one force evaluation per step; each step opens
// the bond by 1/20 of the opening at which it reaches its tensile strength.
struct Pull {
  int64_t failures = 0;   ///< summed over the steps
  int fail_step = -1;     ///< step of the first failure
  int damaged_steps = 0;  ///< steps with damage in (0, 1) before failing
  bool lower_gid_counts = false;
  bool both_broken = false;
};

Pull pull(const std::string& model) {
  const Config c = demoCase({"bond.model=" + model});
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  const double D = 2.0 * m.radius;
  const double open_at_strength = c.bond.tensile_strength / m.bond.knb;
  const double rate = open_at_strength / 20.0 / s.dt;  // [m/s]
  const Vec3 xa{0.0, 0.0, airZ(m)};
  // b is local 0 with the higher gid: the count must come from a's record.
  ParticleSystem sys =
      makeSystem(m, {{1, xa + D * kAxis, rate * kAxis, {0, 0, 0}}, {0, xa, {0, 0, 0}, {0, 0, 0}}},
                 {{0, 1}}, 2);
  ParticleStore& h = sys.host();
  Pull p;
  for (int k = 1; k <= 400; ++k) {
    const Vec3 xb = xa + (D + k * rate * s.dt) * kAxis;
    h.x[0] = xb.x;
    h.y[0] = xb.y;
    h.z[0] = xb.z;
    sys.computeForces(s);
    const int64_t f = sys.counts().failures;
    p.failures += f;
    if (f > 0 && p.fail_step < 0) {
      p.fail_step = k;
      p.lower_gid_counts = h.failures[1] != 0 && h.failures[0] == 0;
    }
    if (p.fail_step < 0 && h.damage[0] > 0.0) ++p.damaged_steps;
  }
  p.both_broken = h.bond_status[0] == kBondBroken && h.bond_status[kMaxBonds] == kBondBroken;
  return p;
}

TEST(ForceSums, BondFailureCountedOnceByTheLowerGid) {
  for (const char* model : {"mohr_coulomb", "hybrid"}) {
    const Pull p = pull(model);
    EXPECT_EQ(p.failures, 1) << model;
    EXPECT_GT(p.fail_step, 0) << model;
    EXPECT_TRUE(p.lower_gid_counts) << model;
    EXPECT_TRUE(p.both_broken) << model;
    // Mohr-Coulomb breaks as the strength is passed (step 21 of 20 to the
    // strength); the hybrid bond softens first (eqs. 16-17) and fails later.
    if (std::string(model) == "mohr_coulomb") {
      EXPECT_EQ(p.damaged_steps, 0);
      EXPECT_LE(p.fail_step, 21);
    } else {
      EXPECT_GT(p.damaged_steps, 0);
      EXPECT_GT(p.fail_step, 21);
    }
  }
}

// --- Restitution of a simulated collision -------------------------------------

/// Restitution of the linear spring-dashpot with a compression-only force
/// (Schwager & Poeschel 2007, Phys. Rev. E 75, 051304): with the damping
/// ratio zeta < 1 of m x'' + c x' + k x = 0, beta = zeta w0, w = w0 sqrt(1 -
/// zeta^2), the force k x + c x' reaches zero at w t_c = pi - atan2(2 beta w,
/// w^2 - beta^2), before the overlap does, and e = exp(-beta t_c).
double clampedRestitution(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta), beta = zeta;  // in units of w0
  const double wtc = M_PI - std::atan2(2.0 * beta * w, w * w - beta * beta);
  return std::exp(-beta / w * wtc);
}

/// Two unbonded spheres approaching head-on at 2 v0 along kAxis from a gap,
/// stepped with the run's integrator at dt / refine until they separate.
/// Returns the restitution (separation speed over approach speed).
double simulatedRestitution(const ModelParameters& m, StepParams s, int refine) {
  s.dt = m.dt / refine;
  const double D = 2.0 * m.radius, v0 = 0.1;
  const Vec3 xa{0.0, 0.0, airZ(m)};
  const double gap = 1e-3 * D;  // closes in a few steps at the run's dt
  ParticleSystem sys = makeSystem(
      m, {{0, xa, v0 * kAxis, {0, 0, 0}}, {1, xa + (D + gap) * kAxis, (-v0) * kAxis, {0, 0, 0}}},
      {}, 2);
  ParticleStore& h = sys.host();
  sys.computeForces(s);
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    step(sys, s);
    const bool touching = norm(posOf(h, 1) - posOf(h, 0)) < D;
    touched |= touching;
    if (touched && !touching) break;
  }
  const Vec3 vrel = Vec3{h.vx[1], h.vy[1], h.vz[1]} - Vec3{h.vx[0], h.vy[0], h.vz[0]};
  return dot(vrel, kAxis) / (2.0 * v0);
}

TEST(ForceSums, SimulatedRestitutionIsTheClampedDashpotsClosedForm) {
  const Config c = demoCase();
  const ModelParameters m = deriveModel(c);
  const StepParams s = freeSpaceParams(c, m);
  // The law as built: m_ij = m/2 for equal spheres; zeta = Cn / (2 sqrt(m_ij Kn)).
  const double mij = 0.5 * m.mass;
  const double zeta = m.ice_contact.cn / (2.0 * std::sqrt(mij * m.ice_contact.kn));
  ASSERT_LT(zeta, 1.0);
  const double expected = clampedRestitution(zeta);
  const double unclamped = std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta));
  const double w0_dt = std::sqrt(m.ice_contact.kn / mij) * m.dt;
  std::printf("restitution: input %.3f, closed form %.5f (unclamped %.5f), w0 dt = %.3f\n",
              c.ice.restitution, expected, unclamped, w0_dt);
  // The scheme is first order in the dashpot (the force at x(t+dt) sees
  // v(t+dt/2)), and the dashpot's force jumps to Cn v at a first touch that
  // falls inside a step, so the error is O(zeta w0 dt), its sign depending on
  // where the touch and the end fall (the springs alone are second order).
  // Measured |error| <= 0.48 zeta w0 dt over refinements 1-256 of the run's
  // step, for the law of Cn = xi sqrt(2 m_ij Kn) (zeta 0.25, e 0.50) and
  // for Cn = 2 zeta sqrt(m_ij Kn) inverting the clamped closed form (zeta
  // 0.42, e 0.30). The bound, zeta w0 dt + (w0 dt)^2, is at least twice that;
  // at dt/256 it is ~4e-4, so a missing clamp (0.06-0.13 away) or a factor
  // sqrt 2 in Cn fails by far.
  auto bound = [&](int refine) {
    const double h = w0_dt / refine;
    return zeta * h + h * h;
  };
  for (int refine : {1, 8, 64, 256}) {
    const double e = simulatedRestitution(m, s, refine);
    std::printf("  at dt/%d: %.5f (bound %.2g)\n", refine, e, bound(refine));
    EXPECT_NEAR(e, expected, bound(refine)) << "dt/" << refine;
  }
  EXPECT_GT(std::fabs(expected - unclamped), 100 * bound(256));
}

// --- Once per pair = ComputeForces on every particle, bit for bit -------------

/// The evaluation the GPU runs (and the CPU ran before pair-once): every
/// particle evaluates each of its pairs itself (ComputeForces).
class PerParticleSystem : public ParticleSystem {
 public:
  using ParticleSystem::computeForces;
  using ParticleSystem::ParticleSystem;
  void computeForces(const StepParams& s, ForcePart) override {
    const ParticleView v = host().view();
    forEachHost(v.n_owned, ComputeForces{v, s});
  }
};

// A crowd of 17 around a centre (its 17th contact has no slot, so the two
// ends of that pair keep different histories: the pair-once pass must
// evaluate each end from its own), the centre bonded to six of them and
// three pairs of the outer ones bonded, one of those pairs flying apart (it
// softens and breaks), all moving and spinning: 60 steps of the run's
// integrator with each evaluation, every field compared after every step.
TEST(ForceSums, PairOnceEqualsComputeForcesOnEveryParticle) {
  for (const char* model : {"hybrid", "mohr_coulomb"}) {
    const Config c = demoCase({std::string("bond.model=") + model});
    const ModelParameters m = deriveModel(c);
    const StepParams s = freeSpaceParams(c, m);
    const double r = m.radius;
    const Vec3 centre{0.0, 0.0, airZ(m)};
    std::vector<Body> bodies = {{8, centre, {0.001, 0.0, 0.0}, {0.2, -0.1, 0.3}}};
    int64_t g = 0;
    int k = 0;
    for (const Vec3& d : sphereDirections(kMaxContacts + 1)) {
      if (g == 8) ++g;
      // Outward and sideways at a few cm/s, spinning: every term acts.
      const Vec3 side = cross(d, kAxis);
      bodies.push_back({g++, centre + (1.9 * r) * d, 0.01 * d + (0.003 * (k % 3)) * side,
                        (0.5 * ((k % 5) - 2)) * kT1});
      ++k;
    }
    std::vector<std::pair<int, int>> bonds = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 6}};
    for (int a : {7, 9, 11}) {
      // Outer neighbours bonded where they are closest.
      int best = -1;
      double best_d = 1e300;
      for (int b = 1; b < static_cast<int>(bodies.size()); ++b) {
        if (b == a || b <= 6) continue;
        const double dd = norm(bodies[static_cast<size_t>(b)].x - bodies[static_cast<size_t>(a)].x);
        if (dd < best_d) best_d = dd, best = b;
      }
      bonds.push_back({a, best});
    }
    // The first outer pair flies apart fast: tension past the strength.
    const int fa = bonds[6].first, fb = bonds[6].second;
    const Vec3 apart = unit(bodies[static_cast<size_t>(fb)].x - bodies[static_cast<size_t>(fa)].x);
    bodies[static_cast<size_t>(fb)].v = bodies[static_cast<size_t>(fb)].v + 0.5 * apart;
    ParticleSystem once = makeSystem(m, bodies, bonds, g);
    PerParticleSystem each(g);
    static_cast<ParticleSystem&>(each) = once;
    int64_t failures = 0, overflow = 0, history_steps = 0, slot_changes = 0;
    // The centre's contact partners slot by slot: the lists are never
    // rebuilt here, so the pair pass finds the histories from the slots the
    // last gather filed them in (PairView::contact_hint); a contact that ends
    // frees a slot that a pair without one then takes.
    auto centreSlots = [&] {
      std::vector<int64_t> partners;  // the centre is body 0, local index 0
      for (int u = 0; u < kMaxContacts; ++u)
        partners.push_back(once.host().contact_partner[static_cast<size_t>(u)]);
      return partners;
    };
    std::vector<int64_t> slots = centreSlots();
    // A copy made while the histories build up (the contacts here last to
    // step ~6): a ParticleSystem copies its pair lists without the last
    // step's records (PairLists' ContactRecordBuffers), so the copy's first
    // step reads the histories from the slots, the later ones from its own
    // records, and it must go on with the same bits.
    std::unique_ptr<ParticleSystem> copy;
    for (int n = 0; n < 60; ++n) {
      if (n == 2) copy = std::make_unique<ParticleSystem>(once);
      step(once, s);
      step(each, s);
      const std::string diff = differingArrays(once.host(), each.host());
      ASSERT_TRUE(diff.empty()) << model << " step " << n << ": " << diff << " differ";
      if (copy) {
        step(*copy, s);
        const std::string cdiff = differingArrays(once.host(), copy->host());
        ASSERT_TRUE(cdiff.empty()) << model << " step " << n << ", the copy: " << cdiff;
      }
      failures += once.counts().failures;
      overflow += once.counts().overflow;
      double hist = 0.0;
      for (double v : once.host().cs_x) hist += std::fabs(v);
      history_steps += hist > 0.0;
      const std::vector<int64_t> now = centreSlots();
      slot_changes += now != slots && n > 0;
      slots = now;
    }
    // Not vacuous: a bond broke, a contact found no slot, histories built up,
    // and the centre's slots changed hands between rebuilds.
    EXPECT_GE(failures, 1) << model;
    EXPECT_GE(overflow, 1) << model;
    EXPECT_GE(history_steps, 2) << model;
    EXPECT_GE(slot_changes, 1) << model;
  }
}

}  // namespace
}  // namespace icedem
