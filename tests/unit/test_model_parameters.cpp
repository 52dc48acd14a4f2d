// Derived model parameters against hand computation (src/model_parameters.cpp,
// physics.md 2-8).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "icedem/model_parameters.hpp"
#include "icedem/physics/contact.hpp"

#ifndef ICEDEM_SOURCE_DIR
#error "tests/CMakeLists.txt must define ICEDEM_SOURCE_DIR"
#endif

using namespace icedem;

namespace {

Config input(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return loadConfig(std::string(ICEDEM_SOURCE_DIR "/inputs/") + name + ".toml", overrides);
}

ConfigError deriveError(const Config& c) {
  try {
    deriveModel(c);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace

TEST(ModelParameters, EveryShippedInputDerives) {
  for (const char* name : {"demo", "bohai_hybrid", "bohai_mohr_coulomb", "wind_turbine"}) {
    ModelParameters p;
    EXPECT_NO_THROW(p = deriveModel(input(name))) << name;
    EXPECT_LE(p.dt, p.dt_stable) << name;
    EXPECT_GT(p.steps, 0) << name;
  }
}

TEST(ModelParameters, BohaiElementsAndModulus) {
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  const double r = 0.0224;
  EXPECT_DOUBLE_EQ(p.radius, r);
  EXPECT_NEAR(p.mass, 920.0 * 4.0 / 3.0 * M_PI * r * r * r, 1e-15);
  EXPECT_DOUBLE_EQ(p.inertia, 0.4 * p.mass * r * r);
  // E = 2 kn / (pi r) = 4.888e8 Pa (eq. 6 for equal spheres).
  EXPECT_LT(rel(p.youngs_modulus, 4.888e8), 1e-3);
  EXPECT_DOUBLE_EQ(p.youngs_modulus, 2.0 * 1.72e7 / (M_PI * r));
}

TEST(ModelParameters, SpeedGuardHasAFloorTiedToTheWaveSpeed) {
  // physics.md 2.1: limit = max(factor x max(V, 0.01 m/s), floor), floor = 0.4 sqrt(E / rho)
  // unless run.max_speed_floor >= 0 is given. Bohai ice: E = 4.888e8 Pa, rho = 920 kg/m^3.
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  const double c = std::sqrt(p.youngs_modulus / 920.0);
  EXPECT_DOUBLE_EQ(p.guard_speed_floor, 0.4 * c);
  EXPECT_NEAR(p.guard_speed_floor, 291.6, 0.1);
  EXPECT_DOUBLE_EQ(p.guard_speed_limit, p.guard_speed_floor);  // 1000 x 0.2 m/s = 200 m/s below it
  // The floor is the speed of an element leaving the pile contact from an overlap of a
  // quarter of its diameter: delta = v / omega, omega = sqrt(Kn / m) of the law itself.
  const double omega = std::sqrt(p.pile_contact.kn / p.mass);
  EXPECT_NEAR(p.guard_speed_floor / omega / (2.0 * p.radius), 0.4 / std::sqrt(3.0), 1e-12);
  // A fast sheet keeps the drift-relative limit; an explicit floor replaces the derived one.
  EXPECT_DOUBLE_EQ(deriveModel(input("bohai_hybrid", {"ice.speed=1.0"})).guard_speed_limit, 1000.0);
  const ModelParameters off =
      deriveModel(input("bohai_hybrid", {"ice.speed=0.04", "run.max_speed_floor=0"}));
  EXPECT_DOUBLE_EQ(off.guard_speed_floor, 0.0);
  EXPECT_DOUBLE_EQ(off.guard_speed_limit, 40.0);
  EXPECT_DOUBLE_EQ(deriveModel(input("bohai_hybrid", {"ice.speed=0.04", "run.max_speed_floor=150"}))
                       .guard_speed_limit,
                   150.0);
}

TEST(ModelParameters, BohaiContactLaws) {
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  // Kn recovers the given kn; Ks = 0.1 Kn = Table 1's ks.
  EXPECT_NEAR(p.ice_contact.kn, 1.72e7, 1e-6);
  EXPECT_NEAR(p.ice_contact.ks, 1.72e6, 1e-7);
  // zeta gives the measured restitution 0.3 of the clamped contact (physics.md 3).
  const double xi = p.damping_ratio;
  EXPECT_NEAR(clampedRestitution(xi), 0.3, 1e-10);
  EXPECT_NEAR(xi, 0.4972, 1e-4);
  EXPECT_NEAR(p.ice_contact.cn, 2.0 * xi * std::sqrt((p.mass / 2.0) * 1.72e7), 1e-9);
  EXPECT_DOUBLE_EQ(p.ice_contact.cs, 0.1 * p.ice_contact.cn);
  EXPECT_DOUBLE_EQ(p.ice_contact.mu, 0.2);
  // The pile is a body of infinite radius and mass: Kn = pi E r, m_ij = m.
  EXPECT_DOUBLE_EQ(p.pile_contact.kn, M_PI * p.youngs_modulus * p.radius);
  EXPECT_NEAR(p.pile_contact.kn, 2.0 * 1.72e7, 1e-6);
  EXPECT_NEAR(p.pile_contact.cn, 2.0 * xi * std::sqrt(p.mass * p.pile_contact.kn), 1e-9);
  EXPECT_DOUBLE_EQ(p.pile_contact.ks, 0.1 * p.pile_contact.kn);
  EXPECT_DOUBLE_EQ(p.pile_contact.mu, 0.15);
  EXPECT_DOUBLE_EQ(p.boundary_kn, p.ice_contact.kn);
  EXPECT_DOUBLE_EQ(p.boundary_cn, p.ice_contact.cn);
}

TEST(ModelParameters, BohaiBondAndSnapBackBounds) {
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  const double r = 0.0224, area = M_PI * r * r;
  EXPECT_DOUBLE_EQ(p.bond.rb, r);
  EXPECT_DOUBLE_EQ(p.bond.length, 0.0448);
  EXPECT_NEAR(p.bond.knb, 1.72e7 / area, 1.0);
  // sigma_t^2 / (2 kn_b) = 11.5 J/m^2 (physics.md 5.2).
  EXPECT_LT(rel(p.snapback_gic, 11.5), 0.01) << p.snapback_gic;
  EXPECT_NEAR(p.snapback_giic, 0.5e6 * 0.5e6 / (2.0 * p.bond.ksb), 1e-9);
  // Not given: 3x the bounds (delta_f = 3 delta_0).
  EXPECT_DOUBLE_EQ(p.hybrid.gic, 3.0 * p.snapback_gic);
  EXPECT_DOUBLE_EQ(p.hybrid.giic, 3.0 * p.snapback_giic);
  EXPECT_DOUBLE_EQ(p.hybrid.eta, 1.75);
  EXPECT_DOUBLE_EQ(p.mohr_coulomb.tensile_strength, 0.5e6);
  EXPECT_DOUBLE_EQ(p.mohr_coulomb.friction, 0.2);
  // In pure tension the default gives delta_f = 2 GIc / sigma_t = 3 delta_0.
  const double d0 = 0.5e6 / p.bond.knb;
  EXPECT_NEAR(2.0 * p.hybrid.gic / 0.5e6, 3.0 * d0, 1e-12 * d0);
}

TEST(ModelParameters, BohaiTimeStepAndNeighbours) {
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  EXPECT_LT(rel(p.dt_eq4, 1.69e-5), 0.01) << p.dt_eq4;  // reported only
  // The Gershgorin bound (timestep.hpp), reported: the translational row
  // 12 (2 * 2 Kn + (2 + 2/sqrt(0.4)) * 2 Ks) / m dominates.
  const double row = 12.0 * (4.0 * 1.72e7 + (2.0 + 2.0 / std::sqrt(0.4)) * 2.0 * 1.72e6) / p.mass;
  EXPECT_LT(rel(p.dt_gershgorin, 2.0 / std::sqrt(row)), 1e-9);
  // The step: 0.8 x the damped critical step of the lattice (physics.md 2).
  // 1.169e-5 s with the contact at zeta 0.497 (e = 0.3 measured) and the
  // bonds at 0.05; the top mode (8.23e4 rad/s) has damping ratio 0.80, and
  // its one-mode bound (2/w)(sqrt(1 + z^2) - z) agrees with the Bloch
  // analysis within 0.1 % (docs/validation.md).
  EXPECT_LT(rel(p.stability.dt_critical, 1.169e-5), 2e-3) << p.stability.dt_critical;
  EXPECT_LT(rel(p.stability.dt_one_mode, p.stability.dt_critical), 2e-3);
  EXPECT_DOUBLE_EQ(p.dt_stable, 0.8 * p.stability.dt_critical);
  EXPECT_DOUBLE_EQ(p.dt, p.dt_stable);
  EXPECT_EQ(p.steps, static_cast<int64_t>(std::ceil(20.0 / p.dt)));
  EXPECT_DOUBLE_EQ(p.skin, 0.2 * 0.0448);
  EXPECT_DOUBLE_EQ(p.cutoff, 0.0448 + 0.2 * 0.0448);
  EXPECT_DOUBLE_EQ(p.water.density, 1035.0);
  EXPECT_DOUBLE_EQ(p.water.drag, 0.05);
}

TEST(ModelParameters, TheDampedBoundReproducesTheIndependentBlochAnalysis) {
  // The review that found the old default unstable (issue 14) computed the
  // damped limit ~1.23e-5 s for the Bohai elements with the old damping
  // (contact and bond dashpots both at 0.253 of critical); the old default
  // 1.29e-5 s was above it. Same inputs here: zeta 0.253 is restitution
  // 0.50269 of the clamped contact.
  const ModelParameters p =
      deriveModel(input("bohai_hybrid", {"ice.restitution=0.50269", "bond.damping_ratio=0.253"}));
  EXPECT_NEAR(p.damping_ratio, 0.253, 1e-4);
  EXPECT_LT(rel(p.stability.dt_critical, 1.23e-5), 5e-3) << p.stability.dt_critical;
  EXPECT_LT(p.stability.dt_critical, 1.29e-5);
}

TEST(ModelParameters, TheBoundFallsWithDampingAndScalesWithTheElement) {
  // Heavier damping, smaller step: the bound must see the dashpots.
  const double base = deriveModel(input("bohai_hybrid")).stability.dt_critical;
  const double heavy =
      deriveModel(input("bohai_hybrid", {"ice.restitution=0.05"})).stability.dt_critical;
  const double light =
      deriveModel(input("bohai_hybrid", {"ice.restitution=0.9", "bond.damping_ratio=0"}))
          .stability.dt_critical;
  EXPECT_LT(heavy, 0.5 * base);
  EXPECT_GT(light, 1.5 * base);
  // Undamped, the bound is 2 / omega_max and the one-mode formula is exact.
  const ModelParameters u =
      deriveModel(input("bohai_hybrid", {"ice.restitution=1", "bond.damping_ratio=0"}));
  EXPECT_LT(rel(u.stability.dt_critical, 2.0 / u.stability.omega_max), 1e-4);
  // Same laws at another scale: omega ~ sqrt(Kn / m) ~ 1 / D for fixed E and
  // rho, so dt scales with D (wind turbine 0.11 m vs Bohai 0.0448 m elements,
  // both E = 4.89e8 Pa? The wind turbine case sets its own kn: compare the
  // ratio to sqrt(m / Kn)).
  const ModelParameters b = deriveModel(input("bohai_hybrid"));
  const ModelParameters w = deriveModel(input("wind_turbine"));
  const double tb = std::sqrt(b.mass / b.ice_contact.kn), tw = std::sqrt(w.mass / w.ice_contact.kn);
  EXPECT_LT(rel(w.stability.dt_critical / b.stability.dt_critical, tw / tb), 1e-3);
}

TEST(ModelParameters, BohaiLegIsFixed) {
  const ModelParameters p = deriveModel(input("bohai_hybrid"));
  EXPECT_TRUE(p.pile_fixed);
  EXPECT_DOUBLE_EQ(p.pile_radius, 0.5);
  EXPECT_EQ(p.pile_x.mass, 0.0);
  EXPECT_EQ(p.pile_rot.stiffness, 0.0);
  EXPECT_EQ(p.pile_natural_frequency_hz, 0.0);
}

TEST(ModelParameters, StepsCountDoesNotOvershootAnExactMultiple) {
  const ModelParameters p =
      deriveModel(input("bohai_hybrid", {"time.dt=5e-6", "time.end_time=1.0"}));
  EXPECT_DOUBLE_EQ(p.dt, 5e-6);
  EXPECT_EQ(p.steps, 200000);
}

TEST(ModelParameters, WindTurbineSnapBackBound) {
  const ModelParameters p = deriveModel(input("wind_turbine"));
  // E = 4.89e8 Pa, r = 0.055 m, sigma_t = 1.01 MPa: 115 J/m^2 (physics.md 5.2).
  EXPECT_LT(rel(p.snapback_gic, 115.0), 0.02) << p.snapback_gic;
  EXPECT_NEAR(p.snapback_gic, 1.01e6 * 1.01e6 * 0.055 / 4.89e8, 1e-9);
}

TEST(ModelParameters, WindTurbinePile) {
  const ModelParameters p = deriveModel(input("wind_turbine"));
  const double m = 7.69e5, k = 2.42e6, zeta = 0.15, rp = 2.75;
  EXPECT_FALSE(p.pile_fixed);
  EXPECT_LT(rel(p.pile_natural_frequency_hz, 0.2822), 1e-3) << p.pile_natural_frequency_hz;
  EXPECT_DOUBLE_EQ(p.pile_natural_frequency_hz, std::sqrt(k / m) / (2.0 * M_PI));
  EXPECT_DOUBLE_EQ(p.pile_x.mass, m);
  EXPECT_DOUBLE_EQ(p.pile_x.stiffness, k);
  EXPECT_DOUBLE_EQ(p.pile_x.damping, 2.0 * zeta * std::sqrt(k * m));
  EXPECT_DOUBLE_EQ(p.pile_y.damping, p.pile_x.damping);
  // Rotation: Iz = mp Rp^2 / 2, same natural frequency and damping ratio.
  EXPECT_DOUBLE_EQ(p.pile_rot.mass, 0.5 * m * rp * rp);
  EXPECT_LT(rel(naturalFrequencyHz(p.pile_rot), p.pile_natural_frequency_hz), 1e-12);
  EXPECT_LT(
      rel(p.pile_rot.damping / (2.0 * std::sqrt(p.pile_rot.stiffness * p.pile_rot.mass)), zeta),
      1e-12);
}

TEST(ModelParameters, RotationalKeysOverrideTheDefaults) {
  const ModelParameters p =
      deriveModel(input("wind_turbine", {"pile.inertia=1e6", "pile.rotational_stiffness=4e6",
                                         "pile.rotational_damping_ratio=0.05"}));
  EXPECT_DOUBLE_EQ(p.pile_rot.mass, 1e6);
  EXPECT_DOUBLE_EQ(p.pile_rot.stiffness, 4e6);
  EXPECT_DOUBLE_EQ(p.pile_rot.damping, 2.0 * 0.05 * std::sqrt(4e6 * 1e6));
}

TEST(ModelParameters, DemoPileRingsAtTenHertz) {
  const ModelParameters p = deriveModel(input("demo"));
  EXPECT_LT(rel(p.pile_natural_frequency_hz, 10.07), 1e-3);
  // Small: 1,620 elements x < 110,000 steps ~ 1.8e8 particle-steps, about
  // two minutes on 2 cores at ~7e5 particle-steps/s per core (docs/benchmarks.md).
  EXPECT_LT(p.steps, 110000);
}

TEST(ModelParameters, ModulusOrStiffnessExactlyOne) {
  Config c = input("bohai_hybrid");
  c.ice.normal_stiffness = 0.0;
  ConfigError e = deriveError(c);
  EXPECT_EQ(e.key(), "ice.youngs_modulus");
  EXPECT_TRUE(contains(e.what(), "ice.normal_stiffness")) << e.what();
  c.ice.normal_stiffness = 1.72e7;
  c.ice.youngs_modulus = 4.888e8;
  e = deriveError(c);
  EXPECT_EQ(e.key(), "ice.youngs_modulus");
  EXPECT_TRUE(contains(e.what(), "both given")) << e.what();
  // E given instead of kn gives the same Kn.
  c.ice.normal_stiffness = 0.0;
  c.ice.youngs_modulus = 2.0 * 1.72e7 / (M_PI * 0.0224);
  EXPECT_NEAR(deriveModel(c).ice_contact.kn, 1.72e7, 1e-6);
}

TEST(ModelParameters, TimeStepAboveTheBoundIsAnErrorNamingBoth) {
  Config c = input("bohai_hybrid", {"time.dt=1e-5"});
  const ConfigError e = deriveError(c);
  EXPECT_EQ(e.key(), "time.dt");
  EXPECT_EQ(e.value(), "1e-5");
  EXPECT_TRUE(contains(e.what(), "dt_max = 9.352e-06")) << e.what();
  EXPECT_TRUE(contains(e.what(), "1.169e-05")) << e.what();
  // At the bound: accepted. eq. 4 no longer sets the step (reference only).
  c.time.dt = 9.3e-6;
  EXPECT_DOUBLE_EQ(deriveModel(c).dt, 9.3e-6);
  c.time.dt = 0.0;
  c.time.gamma = 0.05;
  EXPECT_DOUBLE_EQ(deriveModel(c).dt, deriveModel(c).dt_stable);
  // A lower safety factor lowers the step.
  c.time.stability_safety = 0.5;
  EXPECT_DOUBLE_EQ(deriveModel(c).dt, 0.5 * deriveModel(c).stability.dt_critical);
}

TEST(ModelParameters, FractureEnergyAtOrBelowTheSnapBackBoundIsAnError) {
  Config c = input("bohai_hybrid", {"bond.gic=10"});
  ConfigError e = deriveError(c);
  EXPECT_EQ(e.key(), "bond.gic");
  EXPECT_TRUE(contains(e.what(), "11.46 J/m^2")) << e.what();
  c.bond.gic = deriveModel(input("bohai_hybrid")).snapback_gic;  // exactly at the bound
  EXPECT_EQ(deriveError(c).key(), "bond.gic");
  c.bond.gic = 20.0;  // above: accepted and used
  EXPECT_DOUBLE_EQ(deriveModel(c).hybrid.gic, 20.0);
  c.bond.giic = 100.0;  // below c^2 / (2 ks_b) = 114.6
  e = deriveError(c);
  EXPECT_EQ(e.key(), "bond.giic");
  EXPECT_TRUE(contains(e.what(), "114.6 J/m^2")) << e.what();
  // The Mohr-Coulomb model does not use the energies.
  c.bond.model = FailureModel::MohrCoulomb;
  EXPECT_NO_THROW(deriveModel(c));
}

TEST(ModelParameters, StatedNaturalFrequencyMustMatch) {
  EXPECT_NO_THROW(deriveModel(input("wind_turbine", {"pile.natural_frequency_hz=0.285"})));
  const ConfigError e = deriveError(input("wind_turbine", {"pile.natural_frequency_hz=0.35"}));
  EXPECT_EQ(e.key(), "pile.natural_frequency_hz");
  EXPECT_EQ(e.value(), "0.35");
  EXPECT_TRUE(contains(e.what(), "0.2823 Hz")) << e.what();
  EXPECT_FALSE(contains(e.what(), "angular frequency")) << e.what();
}

TEST(ModelParameters, NaturalFrequencyInRadPerSecondGetsTheHint) {
  // The paper's "1.77 Hz" is sqrt(k/m) in rad/s (physics.md 8).
  const ConfigError e = deriveError(input("wind_turbine", {"pile.natural_frequency_hz=1.77"}));
  EXPECT_EQ(e.key(), "pile.natural_frequency_hz");
  EXPECT_TRUE(contains(e.what(), "angular frequency in rad/s")) << e.what();
  EXPECT_TRUE(contains(e.what(), "0.2823 Hz")) << e.what();
  EXPECT_TRUE(contains(e.what(), "1.774 rad/s")) << e.what();
}

TEST(ModelParameters, MovingPileNeedsMassAndStiffness) {
  ConfigError e = deriveError(input("bohai_hybrid", {"pile.fixed=false"}));
  EXPECT_EQ(e.key(), "pile.mass");
  EXPECT_TRUE(contains(e.what(), "or set pile.fixed = true")) << e.what();
  e = deriveError(input("bohai_hybrid", {"pile.fixed=false", "pile.mass=1e5"}));
  EXPECT_EQ(e.key(), "pile.stiffness");
  EXPECT_TRUE(contains(e.what(), "or set pile.fixed = true")) << e.what();
  // A fixed wind turbine pile: no degrees of freedom.
  const ModelParameters p = deriveModel(input("wind_turbine", {"pile.fixed=true"}));
  EXPECT_EQ(p.pile_x.stiffness, 0.0);
  EXPECT_EQ(p.pile_natural_frequency_hz, 0.0);
}
