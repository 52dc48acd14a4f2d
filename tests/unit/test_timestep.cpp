/// \file test_timestep.cpp
/// Time step of the explicit integration: paper eq. 4 (physics.md §2) and the
/// stability bound of velocity Verlet on the bonded lattice.
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/physics/contact.hpp"
#include "icedem/physics/timestep.hpp"

namespace icedem {
namespace {

// Bohai (Table 1): D = 4.48 cm, kn = 1.72e7 N/m, ks = 1.72e6 N/m, rho = 920,
// nu = 0.33 (physics.md default), gamma = 0.1.
constexpr double kR = 0.0224;
constexpr double kKn = 1.72e7;
constexpr double kKs = 1.72e6;
constexpr double kRho = 920.0;
constexpr double kNu = 0.33;

TEST(TimeStep, ModulusFromStiffnessInvertsEq6) {
  // E = 2 kn / (pi r) = 4.888e8 Pa, and eq. 6 for equal spheres gives kn back.
  const double e = modulusFromStiffness(kKn, kR);
  EXPECT_NEAR(e, 2.0 * kKn / (M_PI * kR), 1e-12 * e);
  EXPECT_NEAR(e, 4.888e8, 1e-4 * 4.888e8);  // 4 digits quoted
  EXPECT_NEAR(normalStiffness(e, kR, kR), kKn, 1e-12 * kKn);
}

TEST(TimeStep, RayleighEq4Bohai) {
  const double e = modulusFromStiffness(kKn, kR);
  const double dt = rayleighTimeStep(0.1, kR, kNu, kRho, e);
  // By hand: G = E / 2.66 = 1.838e8 Pa, sqrt(rho / G) = 2.237e-3 s/m,
  // pi r / (0.163 nu + 0.877) = 0.07560 m: dt = 1.6917e-5 s. The required
  // 1 % against the quoted 1.69e-5 s holds the 3-digit rounding (0.1 %) and
  // rejects E in place of G (x 0.61) or a missing pi (x 3.1).
  EXPECT_NEAR(dt, 1.69e-5, 1e-2 * 1.69e-5);
  // Exact closed form, and the scaling dt ~ gamma r / sqrt(E).
  const double g = e / (2.0 * (1.0 + kNu));
  EXPECT_NEAR(dt, 0.1 * M_PI * kR / (0.163 * kNu + 0.877) * std::sqrt(kRho / g), 1e-12 * dt);
  EXPECT_NEAR(rayleighTimeStep(0.2, kR, kNu, kRho, e), 2.0 * dt, 1e-12 * dt);
  EXPECT_NEAR(rayleighTimeStep(0.1, kR, kNu, kRho, 4.0 * e), 0.5 * dt, 1e-12 * dt);
}

TEST(TimeStep, StabilityBoundWithRotationIsBelowEq4ForBohai) {
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;  // 0.0433 kg
  const double stable = stableTimeStep(m, kKn, kKs);
  // Gershgorin row of a translational DOF, 12 neighbours, bond + contact in
  // parallel: (2 * 2 Kn + (2 + 2/sqrt(0.4)) * 2 Ks) / m; the rotational row
  // ((2/sqrt(0.4) + 5) 2 Ks + 5 (Kn/4 + Ks/2)) / m is smaller.
  const double trans = 4.0 * kKn + (2.0 + 2.0 / std::sqrt(0.4)) * 2.0 * kKs;
  EXPECT_NEAR(stable, 2.0 / std::sqrt(12.0 * trans / m), 1e-12 * stable);
  // eq. 4 with gamma = 0.1 lies above it (ratio 0.764); both are reported
  // beside the damped bound that sets the step. A bending stiffness of the
  // wrong power of Rb, or a missing rotational coupling, moves this ratio.
  const double dt = rayleighTimeStep(0.1, kR, kNu, kRho, modulusFromStiffness(kKn, kR));
  EXPECT_LT(stable, dt);
  EXPECT_NEAR(stable / dt, 0.764, 0.005);
  // A thinner bond (lambda < 1) has less bending stiffness: never a smaller bound.
  EXPECT_GE(stableTimeStep(m, kKn, kKs, 0.5), stable);
}

}  // namespace
}  // namespace icedem
