/// \file test_pile.cpp
/// Sphere-cylinder contact with the pile (physics.md §8) and the pile's
/// 3-DOF oscillator (paper eq. 3) in free decay.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "icedem/physics/contact.hpp"
#include "icedem/physics/pile_contact.hpp"
#include "icedem/physics/pile_oscillator.hpp"
#include "test_support.hpp"

namespace icedem {
namespace {

// Ice-pile contact: Kn_p, Ks_p = 0.1 Kn_p, mu_p = 0.15 (physics.md §8).
ContactLaw pileLaw(double cn = 0.0) { return {1.0e7, cn, 1.0e6, 0.1 * cn, 0.15}; }

PileKinematics pileAt(double x, double y, double radius) {
  return PileKinematics{x, y, 0.0, 0.0, 0.0, 0.0, radius};
}

// ------------------------------------------------------------------- geometry

TEST(PileContact, GapGeometry) {
  const PileKinematics p = pileAt(1.0, 2.0, 0.5);
  const double r = 0.1;
  // West of the axis, above the waterline: the height does not matter.
  PileGap g = pileGap(p, {0.45, 2.0, 0.3}, r);
  EXPECT_NEAR(g.dist, 0.55, kRel);
  EXPECT_NEAR(g.overlap, 0.05, kRel);
  expectVecNear(g.n, {1.0, 0.0, 0.0}, kRel);
  // North-east (3-4-5 triangle), below the waterline: normal towards the axis.
  g = pileGap(p, {1.3, 2.4, -0.1}, r);
  EXPECT_NEAR(g.dist, 0.5, kRel);
  EXPECT_NEAR(g.overlap, 0.1, kRel);
  expectVecNear(g.n, {-0.6, -0.8, 0.0}, kRel);
  // Far away: negative overlap (no contact).
  g = pileGap(p, {3.0, 2.0, 0.0}, r);
  EXPECT_NEAR(g.overlap, 0.6 - 2.0, kRel);
}

// ---------------------------------------------------------------- contact law

TEST(PileContact, NormalForcePushesSphereAwayFromAxis) {
  const ContactLaw law = pileLaw();
  const PileKinematics p = pileAt(1.0, 2.0, 0.5);
  const double r = 0.1;
  const Vec3 c{1.0 + 0.58 * 0.6, 2.0 + 0.58 * 0.8, 0.0};  // 0.02 overlap, NE
  const PileGap g = pileGap(p, c, r);
  EXPECT_NEAR(g.overlap, 0.02, 1e-14);
  Vec3 shear{0.0, 0.0, 0.0};
  const PileContactLoad l = pileContact(law, p, g, c, r, {0, 0, 0}, {0, 0, 0}, shear, 1e-4);
  const double fn = law.kn * g.overlap;  // Kn_p * overlap = 2e5 N
  // Radially outward on the sphere, inward on the pile, no moment about the axis.
  expectVecNear(l.force, fn * Vec3{0.6, 0.8, 0.0}, kRel * fn);
  expectVecNear(l.on_pile, fn * Vec3{-0.6, -0.8, 0.0}, kRel * fn);
  EXPECT_NEAR(l.mz, 0.0, kRel * fn);
  expectVecNear(l.torque, {0.0, 0.0, 0.0}, kRel * fn);
}

TEST(PileContact, PileMovingIntoSphereAddsDamping) {
  // Sphere west of the pile, pile moving west (towards it) at 0.1 m/s: the
  // overlap grows, the dashpot adds Cn * 0.1 to the repulsion.
  const ContactLaw law = pileLaw(2.0e4);
  PileKinematics p = pileAt(0.0, 0.0, 0.5);
  p.vx = -0.1;
  const double r = 0.1;
  const Vec3 c{-0.59, 0.0, 0.0};
  const PileGap g = pileGap(p, c, r);
  Vec3 shear{0.0, 0.0, 0.0};
  const PileContactLoad l = pileContact(law, p, g, c, r, {0, 0, 0}, {0, 0, 0}, shear, 1e-4);
  const double fn = law.kn * g.overlap + law.cn * 0.1;
  expectVecNear(l.force, {-fn, 0.0, 0.0}, kRel * fn);
}

// Sphere on the west side of a pile at the origin (n = +x, contact point on
// the pile at (-Rp, 0)); the pile spins counter-clockwise at omega.
struct Spin {
  PileContactLoad load;
  Vec3 shear;
};
Spin spinPile(double omega, double dt) {
  const ContactLaw law = pileLaw();
  PileKinematics p = pileAt(0.0, 0.0, 0.5);
  p.omega = omega;
  const double r = 0.1;
  const Vec3 c{-0.59, 0.0, 0.0};  // overlap 0.01, Fn = 1e5 N
  const PileGap g = pileGap(p, c, r);
  Vec3 shear{0.0, 0.0, 0.0};
  const PileContactLoad l = pileContact(law, p, g, c, r, {0, 0, 0}, {0, 0, 0}, shear, dt);
  return {l, shear};
}

TEST(PileContact, RotatingPileFrictionMomentStick) {
  const double rp = 0.5, omega = 0.2, dt = 1.0e-4;
  const Spin s = spinPile(omega, dt);
  // The pile surface at (-Rp, 0) moves at omega z x (-Rp x) = -Rp omega y:
  // one step stores -Rp omega dt y = -1e-5 m, Ks |ds| = 10 N < mu Fn.
  const double fs = pileLaw().ks * rp * omega * dt;
  EXPECT_FALSE(fs > 0.15 * 1.0e5);
  expectVecNear(s.shear, {0.0, -rp * omega * dt, 0.0}, kRel * rp);
  // The pile drags the sphere along (-y); the sphere holds the pile back (+y).
  EXPECT_NEAR(s.load.force.y, -fs, kRel * fs);
  EXPECT_NEAR(s.load.on_pile.y, fs, kRel * fs);
  // Mz on the pile opposes its spin, magnitude Rp |Fs|.
  EXPECT_NEAR(s.load.mz, -rp * fs, kRel * fs);
  // The sphere is set spinning the other way: r n x Fs = -r Fs z.
  expectVecNear(s.load.torque, {0.0, 0.0, -0.1 * fs}, kRel * fs);
  // Reversed spin, reversed moment.
  EXPECT_NEAR(spinPile(-omega, dt).load.mz, rp * fs, kRel * fs);
}

TEST(PileContact, RotatingPileFrictionMomentSlip) {
  // A fast spin slips: |Fs| = mu_p Fn, |Mz| = Rp mu_p Fn.
  const double rp = 0.5;
  const Spin s = spinPile(1000.0, 1.0e-4);  // Ks Rp omega dt = 5e4 N > 1.5e4 N
  const double fn = pileLaw().kn * 0.01;
  const double cap = 0.15 * fn;
  EXPECT_NEAR(s.load.force.y, -cap, kRel * fn);
  EXPECT_NEAR(s.load.force.x, -fn, kRel * fn);
  EXPECT_NEAR(s.load.mz, -rp * cap, kRel * fn);
  EXPECT_NEAR(pileLaw().ks * norm(s.shear), cap, kRel * fn);
}

// ----------------------------------------------------------------- oscillator

// Wind turbine (Table 2): m = 7.69e5 kg, k = 2.42e6 N/m.
constexpr double kMass = 7.69e5;
constexpr double kStiffness = 2.42e6;

TEST(PileOscillator, NaturalFrequencyAndDamping) {
  const OscillatorDof d{kMass, kStiffness, 0.0};
  // sqrt(k/m) = 1.774 rad/s (the paper's "1.77 Hz") is f_n = 0.28233 Hz.
  EXPECT_NEAR(naturalFrequencyHz(d), std::sqrt(kStiffness / kMass) / (2.0 * M_PI), kRel);
  EXPECT_NEAR(naturalFrequencyHz(d), 0.28233, 1e-5);  // 5 digits of 0.2823350
  // c = 2 zeta sqrt(k m).
  EXPECT_NEAR(dampingFromRatio(0.15, kStiffness, kMass), 0.3 * std::sqrt(kStiffness * kMass),
              kRel * 1e6);
}

struct Decay {
  double fd;      // damped frequency from zero crossings [Hz]
  double logdec;  // mean logarithmic decrement of successive maxima
};

// Free decay from x0 = 0.1 m at rest, no load, dt = 1 ms (~3600 steps per
// period): zero crossings by linear interpolation, maxima by a parabola
// through the three samples around each.
Decay freeDecay(double zeta) {
  const OscillatorDof d{kMass, kStiffness, dampingFromRatio(zeta, kStiffness, kMass)};
  const double dt = 1.0e-3;
  DofState s{0.1, 0.0};
  std::vector<double> q{s.q};
  for (int i = 0; i < 30000; ++i) {  // 30 s ~ 8.5 periods
    oscillatorKickDrift(d, s, 0.0, dt);
    oscillatorKick(d, s, 0.0, dt);
    q.push_back(s.q);
  }
  std::vector<double> zeros, peaks;
  for (size_t i = 1; i + 1 < q.size(); ++i) {
    if ((q[i - 1] > 0.0) != (q[i] > 0.0)) {
      zeros.push_back(dt * (static_cast<double>(i - 1) + q[i - 1] / (q[i - 1] - q[i])));
    }
    if (q[i] > q[i - 1] && q[i] >= q[i + 1] && q[i] > 0.0) {
      const double a = 0.5 * (q[i - 1] + q[i + 1]) - q[i], b = 0.5 * (q[i + 1] - q[i - 1]);
      peaks.push_back(q[i] - b * b / (4.0 * a));
    }
  }
  Decay out{0.0, 0.0};
  if (zeros.size() < 4 || peaks.size() < 3) return out;
  // Zero crossings of x0 exp(-zeta w t) cos(wd t - phi) are half a period apart.
  const double half = (zeros.back() - zeros.front()) / static_cast<double>(zeros.size() - 1);
  out.fd = 1.0 / (2.0 * half);
  out.logdec = std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  return out;
}

class FreeDecay : public ::testing::TestWithParam<double> {};

TEST_P(FreeDecay, DampedFrequencyAndLogDecrement) {
  const double zeta = GetParam();
  const Decay dec = freeDecay(zeta);
  const double fn = naturalFrequencyHz({kMass, kStiffness, 0.0});
  const double fd = fn * std::sqrt(1.0 - zeta * zeta);
  const double logdec = 2.0 * M_PI * zeta / std::sqrt(1.0 - zeta * zeta);
  // Tolerances 0.5 % and 1 % (required): velocity Verlet shifts the frequency
  // by (w dt)^2 / 24 ~ 1.3e-7 and the trapezoidal damping is second order too;
  // the interpolations err by O(dt^2) per event. Observed errors are < 1e-5.
  // The damped frequency differs from f_n by 1.1 % at zeta = 0.15, so f_n in
  // place of f_d fails; a damping of the wrong factor or sign fails the decrement.
  EXPECT_NEAR(dec.fd, fd, 5e-3 * fd);
  EXPECT_NEAR(dec.logdec, logdec, 1e-2 * logdec);
}

INSTANTIATE_TEST_SUITE_P(PileOscillator, FreeDecay, ::testing::Values(0.05, 0.15));

TEST(PileOscillator, ConstantLoadSettlesAtStaticDeflection) {
  // x = F / k under a constant load (the load enters with the right sign).
  const OscillatorDof d{kMass, kStiffness, dampingFromRatio(0.15, kStiffness, kMass)};
  DofState s{0.0, 0.0};
  const double f = 1.0e6, dt = 1.0e-2;
  for (int i = 0; i < 20000; ++i) {  // 200 s: exp(-zeta w t) ~ 1e-23
    oscillatorKickDrift(d, s, f, dt);
    oscillatorKick(d, s, f, dt);
  }
  EXPECT_NEAR(s.q, f / kStiffness, 1e-9 * f / kStiffness);
  EXPECT_NEAR(s.v, 0.0, 1e-12);
}

}  // namespace
}  // namespace icedem
