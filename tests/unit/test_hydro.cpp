/// \file test_hydro.cpp
/// Buoyancy, drag and drag moment of a sphere at the water surface (paper
/// eq. 2, physics.md §6).
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/physics/hydro.hpp"
#include "test_support.hpp"

namespace icedem {
namespace {

constexpr double kR = 0.0224;
constexpr double kRhoIce = 920.0;
constexpr double kRhoWater = 1035.0;
constexpr double kG = 9.81;

WaterLaw water(double level = 0.0) { return {kRhoWater, kG, 0.05, 0.05, level}; }

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

TEST(Hydro, SubmergedVolumeLimits) {
  const double v = sphereVolume(kR);
  EXPECT_EQ(submergedVolume(kR, 2.0 * kR, 0.0), 0.0);              // in the air
  EXPECT_EQ(submergedVolume(kR, kR, 0.0), 0.0);                    // touching from above
  EXPECT_NEAR(submergedVolume(kR, -kR, 0.0), v, kRel * v);         // just under
  EXPECT_NEAR(submergedVolume(kR, -10.0 * kR, 0.0), v, kRel * v);  // deep: clamped
  EXPECT_NEAR(submergedVolume(kR, 0.0, 0.0), 0.5 * v, kRel * v);   // centre at the level
  // The level is a parameter, not 0.
  EXPECT_NEAR(submergedVolume(kR, 1.5, 1.5), 0.5 * v, kRel * v);
}

TEST(Hydro, CapVolumeAtKnownDepth) {
  // Immersion depth h = r / 2 (centre r / 2 above the level): the cap
  // pi h^2 (3r - h) / 3 = 5 pi r^3 / 24, i.e. 5/32 of the sphere.
  const double v = sphereVolume(kR);
  EXPECT_NEAR(submergedVolume(kR, 0.5 * kR, 0.0), 5.0 * M_PI * kR * kR * kR / 24.0, kRel * v);
  EXPECT_NEAR(submergedVolume(kR, 0.5 * kR, 0.0) / v, 5.0 / 32.0, kRel);
  // Complementary caps add up to the sphere: V(h) + V(2r - h) = V.
  for (double z : {0.1 * kR, 0.37 * kR, 0.8 * kR}) {
    EXPECT_NEAR(submergedVolume(kR, z, 0.0) + submergedVolume(kR, -z, 0.0), v, kRel * v);
  }
}

// Draft h of a floating sphere: pi h^2 (3r - h) / 3 = (rho_i / rho_w) V,
// solved by bisection (the cap volume grows monotonically on [0, 2r]).
double draft(double r) {
  const double target = kRhoIce / kRhoWater * sphereVolume(r);
  double lo = 0.0, hi = 2.0 * r;
  for (int i = 0; i < 200 && hi - lo > 1e-16 * r; ++i) {
    const double h = 0.5 * (lo + hi);
    (M_PI * h * h * (3.0 * r - h) / 3.0 < target ? lo : hi) = h;
  }
  return 0.5 * (lo + hi);
}

TEST(Hydro, FloatingSphereSettlesAtAnalyticDraft) {
  const WaterLaw w = water();
  const double m = kRhoIce * sphereVolume(kR);
  const double h = draft(kR);
  const double z_eq = kR - h;  // centre height at equilibrium
  // Heave stiffness rho_w g pi a^2 (waterplane radius a^2 = 2rh - h^2) and a
  // linear damper of the test's own at 0.7 of critical; the quadratic drag
  // alone would settle only algebraically.
  const double k = kRhoWater * kG * M_PI * (2.0 * kR * h - h * h);
  const double c = 2.0 * 0.7 * std::sqrt(k * m);
  const double dt = 1.0e-4;  // omega dt ~ 1.6e-3
  Vec3 pos{0.0, 0.0, 0.0}, vel{0.0, 0.0, 0.0};
  auto accel = [&](Vec3 p, Vec3 v) {
    const HydroLoad l = hydroLoad(w, kR, p, v, {0, 0, 0}, {0, 0, 0});
    return (1.0 / m) * (l.force + Vec3{0.0, 0.0, -m * kG} + (-c) * v);
  };
  Vec3 a = accel(pos, vel);
  for (int i = 0; i < 50000; ++i) {  // 5 s = 80 damping times 1 / (0.7 omega)
    vel += (0.5 * dt) * a;
    pos += dt * vel;
    a = accel(pos, vel);
    vel += (0.5 * dt) * a;
  }
  // At rest the integrator's error is gone: the position is where buoyancy
  // equals weight, to the residual of the decay exp(-0.7 omega t) ~ 1e-20
  // and the bisection (1e-16 r). 1e-6 r is the required accuracy.
  EXPECT_NEAR(pos.z, z_eq, 1e-6 * kR);
  EXPECT_GT(h, kR);  // ice floats with its centre below the level (h ~ 1.6 r)
  EXPECT_NEAR(kRhoWater * kG * submergedVolume(kR, pos.z, 0.0), m * kG, 1e-5 * m * kG);
}

TEST(Hydro, DragOfFullySubmergedSphere) {
  const WaterLaw w = water();
  const Vec3 pos{0.0, 0.0, -2.0 * kR};
  const Vec3 vel{0.3, -0.1, 0.2}, current{0.2, 0.0, 0.0};
  const HydroLoad l = hydroLoad(w, kR, pos, vel, {0, 0, 0}, current);
  // Fd = -1/2 Cd rho_w (pi r^2) (u - uw)|u - uw|, A_sub = pi r^2 when submerged.
  const Vec3 du = vel - current;  // (0.1, -0.1, 0.2), |du| = sqrt(0.06)
  const double q = 0.5 * 0.05 * kRhoWater * M_PI * kR * kR * std::sqrt(0.06);
  const double buoy = kRhoWater * kG * sphereVolume(kR);
  EXPECT_NEAR(l.force.x, -q * du.x, kRel * q);
  EXPECT_NEAR(l.force.y, -q * du.y, kRel * q);
  EXPECT_NEAR(l.force.z, buoy - q * du.z, kRel * buoy);
  // Moving with the current: buoyancy only.
  const HydroLoad still = hydroLoad(w, kR, pos, current, {0, 0, 0}, current);
  EXPECT_EQ(still.force.x, 0.0);
  EXPECT_NEAR(still.force.z, buoy, kRel * buoy);
  // Half submerged: A_sub = pi r^2 / 2, half the drag.
  const HydroLoad half = hydroLoad(w, kR, {0.0, 0.0, 0.0}, vel, {0, 0, 0}, current);
  EXPECT_NEAR(half.force.x, -0.5 * q * du.x, kRel * q);
}

TEST(Hydro, NothingInTheAir) {
  const HydroLoad l = hydroLoad(water(), kR, {0.0, 0.0, 1.5 * kR}, {1.0, 2.0, 3.0}, {4.0, 5.0, 6.0},
                                {0.2, 0.0, 0.0});
  EXPECT_EQ(norm(l.force), 0.0);
  EXPECT_EQ(norm(l.torque), 0.0);
}

TEST(Hydro, DragMomentOpposesSpinAndScalesWithR3) {
  const WaterLaw w = water();
  const Vec3 deep{0.0, 0.0, -1.0};
  const Vec3 omega{0.0, 0.0, 2.0};
  const HydroLoad l = hydroLoad(w, kR, deep, {0, 0, 0}, omega, {0, 0, 0});
  // Md = -1/2 Cd_M rho_w A_sub r^3 w|w| with A_sub = pi r^2.
  const double md = 0.5 * 0.05 * kRhoWater * M_PI * kR * kR * kR * kR * kR * 4.0;
  EXPECT_NEAR(l.torque.z, -md, kRel * md);
  EXPECT_EQ(l.torque.x, 0.0);
  EXPECT_EQ(l.torque.y, 0.0);
  // Opposite spin, opposite moment.
  const HydroLoad back = hydroLoad(w, kR, deep, {0, 0, 0}, (-1.0) * omega, {0, 0, 0});
  EXPECT_NEAR(back.torque.z, md, kRel * md);
  // r^3 times A_sub ~ r^2: twice the radius, 32 times the moment (the paper's
  // r^2 would give 16); twice the spin, 4 times (quadratic).
  const HydroLoad big = hydroLoad(w, 2.0 * kR, deep, {0, 0, 0}, omega, {0, 0, 0});
  EXPECT_NEAR(big.torque.z / l.torque.z, 32.0, 32.0 * kRel);
  const HydroLoad fast = hydroLoad(w, kR, deep, {0, 0, 0}, 2.0 * omega, {0, 0, 0});
  EXPECT_NEAR(fast.torque.z / l.torque.z, 4.0, 4.0 * kRel);
  // A half-submerged sphere feels half of it (A_sub = pi r^2 / 2).
  const HydroLoad half = hydroLoad(w, kR, {0.0, 0.0, 0.0}, {0, 0, 0}, omega, {0, 0, 0});
  EXPECT_NEAR(half.torque.z, -0.5 * md, kRel * md);
}

}  // namespace
}  // namespace icedem
