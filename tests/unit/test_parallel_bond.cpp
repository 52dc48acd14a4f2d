/// \file test_parallel_bond.cpp
/// Parallel bond (Potyondy & Cundall 2004; paper section 2.4, eqs. 11-12,
/// physics.md §4): stiffness in each of the four modes and the peak stresses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "icedem/physics/bond_state.hpp"
#include "icedem/physics/parallel_bond.hpp"
#include "test_support.hpp"

namespace icedem {
namespace {

// Bohai bond: D = 4.48 cm, Rb = r, Kn = 1.72e7 N/m, Ks = 1.72e6 N/m.
constexpr double kR = 0.0224;
constexpr double kKn = 1.72e7;
constexpr double kKs = 1.72e6;

BondLaw bohaiLaw(double cn = 0.0, double cs = 0.0) {
  return makeBondLaw(kR, kKn, kKs, cn, cs, 2.0 * kR);
}

// An oblique bond axis with a tangent t and binormal b.
const Vec3 kN = (1.0 / 3.0) * Vec3{1.0, 2.0, 2.0};
const Vec3 kT = (1.0 / 3.0) * Vec3{2.0, 1.0, -2.0};
const Vec3 kB = cross(kN, kT);

BondState freshState() { return BondState{}; }

TEST(ParallelBond, DiscGeometryEq12) {
  const BondLaw law = bohaiLaw();
  const double r4 = kR * kR * kR * kR;
  EXPECT_NEAR(law.area, M_PI * kR * kR, kRel * law.area);
  EXPECT_NEAR(law.inert, M_PI * r4 / 4.0, kRel * law.inert);
  EXPECT_NEAR(law.polar, M_PI * r4 / 2.0, kRel * law.polar);
  // kn_b = Kn / A: the bond's axial stiffness equals the contact's.
  EXPECT_NEAR(law.knb * law.area, kKn, kRel * kKn);
  EXPECT_NEAR(law.ksb * law.area, kKs, kRel * kKs);
}

TEST(ParallelBond, AxialStiffnessTensionAndCompression) {
  const BondLaw law = bohaiLaw();
  // The stretch as the bond sees it: dist - L0 rounds the 1e-6 m (cancellation,
  // ~1e-11 relative), so the reference uses the same representable stretch.
  const double dist = law.length + 1.0e-6;
  const double un = dist - law.length;
  BondState s = freshState();
  BondLoad L = parallelBond(law, kN, dist, {0, 0, 0}, {0, 0, 0}, s, 1e-5);
  const double fn = law.knb * law.area * un;  // = Kn un = 17.2 N
  EXPECT_NEAR(L.fn, fn, kRel * fn);
  // Tension pulls a towards b (+n).
  expectVecNear(L.fn_a, fn * kN, kRel * fn);
  EXPECT_NEAR(L.sigma, fn / law.area, kRel * fn / law.area);
  EXPECT_EQ(L.tau, 0.0);
  EXPECT_EQ(L.sigma_c, 0.0);
  EXPECT_NEAR(L.open_n, un, kRel * un);  // sigma / kn_b recovers the stretch
  // Compression pushes a away from b; the compressive stress is reported.
  s = freshState();
  const double dist_c = law.length - 1.0e-6;
  const double fc = law.knb * law.area * (law.length - dist_c);
  L = parallelBond(law, kN, dist_c, {0, 0, 0}, {0, 0, 0}, s, 1e-5);
  EXPECT_NEAR(L.fn, -fc, kRel * fc);
  expectVecNear(L.fn_a, (-fc) * kN, kRel * fc);
  EXPECT_NEAR(L.sigma, -fc / law.area, kRel * fc / law.area);
  EXPECT_NEAR(L.sigma_c, fc / law.area, kRel * fc / law.area);
  EXPECT_EQ(L.open_n, 0.0);
}

TEST(ParallelBond, ShearStiffnessFromOneStepOfTangentialVelocity) {
  const BondLaw law = bohaiLaw();
  const double v = 0.02, dt = 1.0e-5;  // us = 2e-7 m
  BondState s = freshState();
  const BondLoad L = parallelBond(law, kN, law.length, v * kT, {0, 0, 0}, s, dt);
  const double us = v * dt;
  expectVecNear(s.us, us * kT, kRel * us);
  const double fs = law.ksb * law.area * us;  // |Fs| = ks_b A |us|
  // The spring drags a along b's displacement (+t); -Fs acts on b.
  expectVecNear(L.fs_a, fs * kT, kRel * fs);
  EXPECT_EQ(L.fn, 0.0);
  EXPECT_NEAR(L.tau, fs / law.area, kRel * fs / law.area);
  EXPECT_NEAR(L.open_s, us, kRel * us);
  EXPECT_EQ(L.sigma, 0.0);
}

TEST(ParallelBond, TwistStiffnessAndTauUsesPolarMoment) {
  const BondLaw law = bohaiLaw();
  const double w = 3.0, dt = 1.0e-5;  // tn = 3e-5 rad
  BondState s = freshState();
  const BondLoad L = parallelBond(law, kN, law.length, {0, 0, 0}, w * kN, s, dt);
  const double tn = w * dt;
  EXPECT_NEAR(s.tn, tn, kRel * tn);
  const double mn = law.ksb * law.polar * tn;  // Mn = ks_b J tn
  // Restoring: the moment on b turns it back (-n for a positive twist).
  expectVecNear(L.m_b, (-mn) * kN, kRel * mn);
  // eq. 11 with J: tau = Mn Rb / J = ks_b tn Rb. The paper's I would double it.
  const double tau = mn * law.rb / law.polar;
  EXPECT_NEAR(L.tau, tau, kRel * tau);
  EXPECT_NEAR(L.tau, law.ksb * tn * law.rb, kRel * tau);
  EXPECT_GT(std::fabs(L.tau - mn * law.rb / law.inert), 0.4 * tau);
  EXPECT_EQ(L.sigma, 0.0);
  expectVecNear(L.fs_a, {0.0, 0.0, 0.0}, 0.0);
}

TEST(ParallelBond, BendingStiffnessAndSigmaUsesSecondMoment) {
  const BondLaw law = bohaiLaw();
  const double w = 3.0, dt = 1.0e-5;
  BondState s = freshState();
  const BondLoad L = parallelBond(law, kN, law.length, {0, 0, 0}, w * kT, s, dt);
  const double ts = w * dt;
  expectVecNear(s.ts, ts * kT, kRel * ts);
  EXPECT_EQ(s.tn, 0.0);
  const double ms = law.knb * law.inert * ts;  // Ms = kn_b I ts
  expectVecNear(L.m_b, (-ms) * kT, kRel * ms);
  // eq. 11: sigma = |Ms| Rb / I = kn_b ts Rb (the most stretched fibre).
  const double sigma = ms * law.rb / law.inert;
  EXPECT_NEAR(L.sigma, sigma, kRel * sigma);
  EXPECT_NEAR(L.sigma, law.knb * ts * law.rb, kRel * sigma);
  EXPECT_EQ(L.tau, 0.0);
  EXPECT_NEAR(L.open_n, ts * law.rb, kRel * ts * law.rb);
}

TEST(ParallelBond, PeakStressesEq11AllModesTogether) {
  const BondLaw law = bohaiLaw();
  const double un = 2.0e-6, dt = 1.0e-5;
  const Vec3 v = 0.01 * kB;               // shear along b
  const Vec3 w = 2.0 * kN + (-4.0) * kT;  // twist and bending
  BondState s = freshState();
  const BondLoad L = parallelBond(law, kN, law.length + un, v, w, s, dt);
  const double fn = law.knb * law.area * un;
  const double fs = law.ksb * law.area * 0.01 * dt;
  const double mn = law.ksb * law.polar * 2.0 * dt;
  const double ms = law.knb * law.inert * 4.0 * dt;
  const double sigma = fn / law.area + ms * law.rb / law.inert;
  const double tau = fs / law.area + mn * law.rb / law.polar;
  EXPECT_NEAR(L.sigma, sigma, kRel * sigma);
  EXPECT_NEAR(L.tau, tau, kRel * tau);
  expectVecNear(L.m_b, (-mn) * kN + (4.0 * law.knb * law.inert * dt) * kT, kRel * ms);
  EXPECT_NEAR(L.open_n, sigma / law.knb, kRel * sigma / law.knb);
  EXPECT_NEAR(L.open_s, tau / law.ksb, kRel * tau / law.ksb);
}

TEST(ParallelBond, DeformationAccumulatesAndTurnsWithTheAxis) {
  const BondLaw law = bohaiLaw();
  const double dt = 1.0e-5;
  BondState s = freshState();
  for (int i = 0; i < 10; ++i) parallelBond(law, kN, law.length, 0.01 * kT, {0, 0, 0}, s, dt);
  const double us = 10 * 0.01 * dt;
  EXPECT_NEAR(norm(s.us), us, kRel * us);
  // The axis turns by 0.2 rad about b; with no further motion the stored
  // shear keeps its length, tangent to the new axis.
  const double a = 0.2;
  const Vec3 n2 = std::cos(a) * kN + std::sin(a) * kT;
  const BondLoad L = parallelBond(law, n2, law.length, {0, 0, 0}, {0, 0, 0}, s, dt);
  EXPECT_NEAR(norm(s.us), us, kRel * us);
  EXPECT_NEAR(dot(s.us, n2), 0.0, kRel * us);
  EXPECT_NEAR(norm(L.fs_a), law.ksb * law.area * us, kRel * kKs * us);
}

TEST(ParallelBond, ViscousDampingResistsRelativeVelocity) {
  const double cn = 40.0, cs = 4.0;
  const BondLaw law = bohaiLaw(cn, cs);
  const double vn = 0.1, vt = 0.05, dt = 1.0e-5;
  BondState s = freshState();
  const BondLoad L = parallelBond(law, kN, law.length, vn * kN + vt * kT, {0, 0, 0}, s, dt);
  // Separating: the dashpot pulls a towards b; the elastic part is zero.
  expectVecNear(L.fn_a, (cn * vn) * kN, kRel * cn);
  EXPECT_EQ(L.fn, 0.0);  // stresses are elastic only
  expectVecNear(L.fs_a, (kKs * vt * dt + cs * vt) * kT, kRel * cn);
}

TEST(ParallelBond, BondForcesScaleWithDamageAndConserveAngularMomentum) {
  const BondLaw law = bohaiLaw();
  const double dt = 1.0e-5, damage = 0.25;
  BondState s = freshState();
  const BondLoad L =
      parallelBond(law, kN, law.length + 1e-6, 0.02 * kT, 1.0 * kN + 2.0 * kB, s, dt);
  const double ra = kR, rb = kR;  // disc at the touching point
  const BondForces f = bondForces(L, damage, ra, rb, kN);
  const BondForces f0 = bondForces(L, 0.0, ra, rb, kN);
  // eq. 17: every load scales by (1 - D).
  expectVecNear(f.force_a, (1.0 - damage) * f0.force_a, kRel * norm(f0.force_a));
  expectVecNear(f.torque_a, (1.0 - damage) * f0.torque_a, kRel * norm(f0.torque_a));
  expectVecNear(f.torque_b, (1.0 - damage) * f0.torque_b, kRel * norm(f0.torque_b));
  // Undamaged: the force on a is the bond's.
  expectVecNear(f0.force_a, L.fn_a + L.fs_a, kRel * norm(f0.force_a));
  // Angular momentum about a's centre: torque_a + torque_b + (L0 n) x F_b = 0
  // with F_b = -F_a when L0 = ra + rb. A wrong lever sign would leave 2 r Fs.
  const Vec3 total = f0.torque_a + f0.torque_b + cross(law.length * kN, (-1.0) * f0.force_a);
  expectVecNear(total, {0.0, 0.0, 0.0}, 1e-12 * norm(f0.torque_a) + 1e-15);
}

TEST(ParallelBond, StressesAndOpeningsAreEq11ToRoundOff) {
  // parallelBond forms sigma = kn_b (un + Rb |ts|), tau = ks_b (|us| + Rb
  // |tn|) and the openings from them with no division (physics.md §4.5); the
  // textbook form divides the loads by A, I, J and the stresses by the
  // stiffnesses. Over random states of both signs the two agree to a few
  // rounding errors of the terms' magnitude M: each side rounds ~6 times per
  // term, so 16 eps M bounds the difference, cancellation between the terms
  // (un < 0) included. A wrong lever or stiffness (Rb, I for J, kn_b for
  // ks_b) misses it by tens of percent.
  const BondLaw law = bohaiLaw();
  const double eps = std::numeric_limits<double>::epsilon();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    BondState s = freshState();
    // Deformations on the scale of a breaking bond: openings ~1e-5 m.
    s.us = 1e-5 * Vec3{u(rng), u(rng), u(rng)};
    s.us = s.us - dot(s.us, kN) * kN;  // tangential, as the law keeps it
    s.ts = 1e-3 * Vec3{u(rng), u(rng), u(rng)};
    s.ts = s.ts - dot(s.ts, kN) * kN;
    s.tn = 1e-3 * u(rng);
    const double un = 1e-5 * u(rng);
    const BondState before = s;
    const BondLoad L = parallelBond(law, kN, law.length + un, {0, 0, 0}, {0, 0, 0}, s, 1e-5);
    // The textbook form from the same state (no motion: the state stays,
    // up to the rotation's round-off, which both sides share).
    const double dn = (law.length + un) - law.length;
    const double fn = law.knb * law.area * dn;
    const double ms = norm((-law.knb * law.inert) * s.ts);
    const double fs = norm((-law.ksb * law.area) * s.us);
    const double mn = std::fabs(-law.ksb * law.polar * s.tn);
    const double sigma = fn / law.area + ms * law.rb / law.inert;
    const double tau = fs / law.area + mn * law.rb / law.polar;
    const double m_sigma = std::fabs(fn / law.area) + ms * law.rb / law.inert;
    const double tol_sigma = 16.0 * eps * m_sigma, tol_tau = 16.0 * eps * tau;
    EXPECT_NEAR(L.sigma, sigma, tol_sigma);
    EXPECT_NEAR(L.tau, tau, tol_tau);
    EXPECT_NEAR(L.sigma_c, fn < 0.0 ? -fn / law.area : 0.0, tol_sigma);
    EXPECT_NEAR(L.open_n, (sigma > 0.0 ? sigma : 0.0) / law.knb, tol_sigma / law.knb);
    EXPECT_NEAR(L.open_s, tau / law.ksb, tol_tau / law.ksb);
    EXPECT_EQ(L.fn, fn);  // the force itself is formed as before, bit for bit
    EXPECT_NEAR(norm(s.us), norm(before.us), 4.0 * eps * norm(before.us));
  }
}

TEST(ParallelBond, RotationIntoThePlaneKeepsTheLengthToRoundOff) {
  // rotateIntoPlane scales by sqrt(|v|^2 / |t|^2) (one square root) where
  // the textbook form takes |v| / |t| (two): the same vector to ~2 eps of
  // its length, for any tilt of the stored vector out of the plane.
  const double eps = std::numeric_limits<double>::epsilon();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 v = 1e-5 * Vec3{u(rng), u(rng), u(rng)};
    const Vec3 t = v - dot(v, kN) * kN;
    const Vec3 old = (norm(v) / norm(t)) * t;
    const Vec3 now = rotateIntoPlane(v, kN);
    expectVecNear(now, old, 4.0 * eps * norm(v));
  }
  EXPECT_EQ(norm(rotateIntoPlane({0.0, 0.0, 0.0}, kN)), 0.0);
  EXPECT_EQ(norm(rotateIntoPlane(2.0 * kN, kN)), 0.0);  // nothing in the plane
}

}  // namespace
TEST(ParallelBond, StoredShearAndBendingTurnWithThePairsMeanSpin) {
  // Both elements spin about the bond axis at w (no relative motion at the
  // disc: the shear and bending increments are zero). The material the bond
  // joins turns by w t, so the stored vectors must turn with it, in the
  // sense of the spin (physics.md 4); by projection alone they would stay
  // fixed in space and the loads would point the wrong way.
  const BondLaw law = makeBondLaw(0.0224, 1.72e7, 1.72e6, 0.0, 0.0, 0.0448);
  BondState s{};
  s.us = {1e-6, 0.0, 0.0};
  s.ts = {0.0, 2e-4, 0.0};
  const double w = 50.0, dt = 1e-5;
  const int steps = 1000;  // w t = 0.5 rad
  const Vec3 z{0.0, 0.0, 1.0};
  for (int i = 0; i < steps; ++i) parallelBond(law, z, law.length, {0, 0, 0}, {0, 0, 0}, s, dt, w);
  // Cayley form: the angle per step is 2 atan(w dt / 2), i.e. w dt (1 - (w
  // dt)^2 / 12): 0.5 rad within 2e-8; the lengths are kept to round-off.
  const double phi = steps * 2.0 * std::atan(0.5 * w * dt);
  EXPECT_NEAR(phi, 0.5, 2e-8);  // 1000 x (w dt)^3 / 12 = 1.04e-8
  EXPECT_NEAR(s.us.x, 1e-6 * std::cos(phi), 1e-18);
  EXPECT_NEAR(s.us.y, 1e-6 * std::sin(phi), 1e-18);
  EXPECT_NEAR(s.ts.x, -2e-4 * std::sin(phi), 1e-16);
  EXPECT_NEAR(s.ts.y, 2e-4 * std::cos(phi), 1e-16);
  EXPECT_NEAR(norm(s.us), 1e-6, 1e-18);  // round-off of 1000 turns, ~1e-13 relative
  EXPECT_EQ(s.us.z, 0.0);
}

}  // namespace icedem
