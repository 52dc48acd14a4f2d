/// \file test_failure_models.cpp
/// Bond failure: Mohr-Coulomb tensile-shear (eq. 13, physics.md §5.1) and the
/// hybrid fracture-energy model with linear softening (eqs. 14-18, §5.2),
/// driven through parallelBond as the solver drives them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "icedem/config.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/physics/bond_state.hpp"
#include "icedem/physics/hybrid_fracture_failure.hpp"
#include "icedem/physics/mohr_coulomb_failure.hpp"
#include "icedem/physics/parallel_bond.hpp"
#include "test_support.hpp"

namespace icedem {
namespace {

// Bohai bond (Table 1): D = 4.48 cm, Kn = 1.72e7 N/m, Ks = 1.72e6 N/m,
// sigma_t = c = 0.5 MPa, mu_b = 0.2.
constexpr double kR = 0.0224;
constexpr double kSigmaT = 0.5e6;
constexpr double kCohesion = 0.5e6;
constexpr double kMuB = 0.2;
// Fracture energies: the bounds of physics.md §5.2 are sigma_t^2 / (2 kn_b) =
// 11.5 J/m^2 and c^2 / (2 ks_b) = 115 J/m^2; these give df ~ 3 d0.
constexpr double kGIc = 35.0;
constexpr double kGIIc = 350.0;

BondLaw bohaiLaw() { return makeBondLaw(kR, 1.72e7, 1.72e6, 0.0, 0.0, 2.0 * kR); }
MohrCoulombFailure mohrCoulomb() { return {kSigmaT, kCohesion, kMuB}; }
HybridFractureFailure hybrid() {
  const BondLaw law = bohaiLaw();
  return {kSigmaT, kCohesion, kMuB, kGIc, kGIIc, 1.75, law.knb, law.ksb, 1.5};
}

const Vec3 kN{0.0, 0.0, 1.0};
const Vec3 kT{1.0, 0.0, 0.0};

// ---------------------------------------------------------------- Mohr-Coulomb

TEST(MohrCoulomb, EitherCriterionBreaks) {
  const MohrCoulombFailure mc = mohrCoulomb();
  // OR, not the paper's AND: tension alone or shear alone breaks.
  EXPECT_TRUE(mc.breaks(1.001 * kSigmaT, 0.0, 0.0));
  EXPECT_TRUE(mc.breaks(0.0, 1.001 * kCohesion, 0.0));
  EXPECT_FALSE(mc.breaks(0.999 * kSigmaT, 0.999 * kCohesion, 0.0));
  // Strictly greater: at the strength the bond holds.
  EXPECT_FALSE(mc.breaks(kSigmaT, 0.0, 0.0));
  // tau_s = c + mu_b sigma_c.
  EXPECT_NEAR(mc.shearStrength(1.0e6), kCohesion + kMuB * 1.0e6, kRel * kCohesion);
}

// Steps chosen so that no step lands on the strength: the first step over it
// is number 1001 (1001 / 1000.5 > 1 > 1000 / 1000.5).
constexpr double kSteps = 1000.5;
constexpr int kBreakStep = 1001;

TEST(MohrCoulomb, QuasiStaticTensionBreaksAtSigmaTTimesArea) {
  const BondLaw law = bohaiLaw();
  const MohrCoulombFailure mc = mohrCoulomb();
  const double du = kSigmaT / law.knb / kSteps;
  int broke = -1;
  double fn_break = 0.0;
  for (int i = 1; i <= 2 * kBreakStep && broke < 0; ++i) {
    BondState s{};
    const BondLoad L = parallelBond(law, kN, law.length + i * du, {0, 0, 0}, {0, 0, 0}, s, 1e-5);
    if (mc.breaks(L.sigma, L.tau, L.sigma_c)) {
      broke = i;
      fn_break = L.fn;
    }
  }
  EXPECT_EQ(broke, kBreakStep);
  // At Fn = sigma_t A within one step's increment Kn du (= 8.6e-3 N of 788 N).
  const double f_t = kSigmaT * law.area;
  EXPECT_GT(fn_break, f_t);
  EXPECT_LE(fn_break - f_t, law.knb * law.area * du * (1.0 + 1e-6));
}

TEST(MohrCoulomb, PureBendingBreaksAtSigmaTIOverRb) {
  // sigma = |Ms| Rb / I: the bending moment at break is sigma_t I / Rb.
  const BondLaw law = bohaiLaw();
  const MohrCoulombFailure mc = mohrCoulomb();
  const double dt = 1.0e-5;
  const double w = kSigmaT / (law.knb * law.rb) / kSteps / dt;  // bending rate
  BondState s{};
  int broke = -1;
  double ms_break = 0.0;
  for (int i = 1; i <= 2 * kBreakStep && broke < 0; ++i) {
    const BondLoad L = parallelBond(law, kN, law.length, {0, 0, 0}, w * kT, s, dt);
    if (mc.breaks(L.sigma, L.tau, L.sigma_c)) {
      broke = i;
      ms_break = norm(L.m_b);
    }
  }
  EXPECT_EQ(broke, kBreakStep);
  const double ms_t = kSigmaT * law.inert / law.rb;
  EXPECT_GT(ms_break, ms_t);
  EXPECT_LE(ms_break - ms_t, ms_t / kSteps * (1.0 + 1e-6));
}

TEST(MohrCoulomb, ShearBreaksAtCohesionPlusFrictionTimesCompression) {
  const BondLaw law = bohaiLaw();
  const MohrCoulombFailure mc = mohrCoulomb();
  const double sigma_c = 1.0e6;                     // compressive preload on the disc
  const double tau_s = kCohesion + kMuB * sigma_c;  // 0.7 MPa
  const double dist = law.length - sigma_c / law.knb;
  const double dt = 1.0e-5;
  const double v = tau_s / law.ksb / kSteps / dt;
  BondState s{};
  int broke = -1, over_c = -1;
  double tau_break = 0.0;
  for (int i = 1; i <= 2 * kBreakStep && broke < 0; ++i) {
    const BondLoad L = parallelBond(law, kN, dist, v * kT, {0, 0, 0}, s, dt);
    EXPECT_NEAR(L.sigma_c, sigma_c, 1e-9 * sigma_c);  // preload held (dist rounding)
    if (over_c < 0 && L.tau > kCohesion) over_c = i;
    if (mc.breaks(L.sigma, L.tau, L.sigma_c)) {
      broke = i;
      tau_break = L.tau;
    }
  }
  // Past the cohesion alone long before it breaks: compression strengthens it.
  ASSERT_GT(over_c, 0);
  EXPECT_LT(over_c, broke);
  // Breaks at tau_s within one step (sigma_c rounding ~1e-9 cannot move it:
  // the margin at step 1001 is 5e-4 tau_s).
  EXPECT_EQ(broke, kBreakStep);
  EXPECT_GT(tau_break, tau_s);
  EXPECT_LE(tau_break - tau_s, tau_s / kSteps * (1.0 + 1e-6));
}

// ---------------------------------------------------------------- hybrid model

TEST(HybridFracture, InitiationEllipseEq14) {
  const HybridFractureFailure h = hybrid();
  const double up = 1.0 + 1e-9, down = 1.0 - 1e-9;  // either side of the curve
  // Pure tension at sigma_t, pure shear at tau_s.
  EXPECT_TRUE(h.initiates(up * kSigmaT, 0.0, 0.0));
  EXPECT_FALSE(h.initiates(down * kSigmaT, 0.0, 0.0));
  EXPECT_TRUE(h.initiates(0.0, up * kCohesion, 0.0));
  EXPECT_FALSE(h.initiates(0.0, down * kCohesion, 0.0));
  // Mixed: on the ellipse at 40 degrees.
  const double a = 40.0 * M_PI / 180.0;
  EXPECT_TRUE(h.initiates(up * kSigmaT * std::cos(a), up * kCohesion * std::sin(a), 0.0));
  EXPECT_FALSE(h.initiates(down * kSigmaT * std::cos(a), down * kCohesion * std::sin(a), 0.0));
  // Quadratic, not linear: 0.6 + 0.6 > 1 but 0.36 + 0.36 < 1.
  EXPECT_FALSE(h.initiates(0.6 * kSigmaT, 0.6 * kCohesion, 0.0));
  // Compression does not count as opening, and raises tau_s = c + mu_b sigma_c.
  const double sc = 2.0e6, ts = kCohesion + kMuB * sc;
  EXPECT_FALSE(h.initiates(-sc, down * ts, sc));
  EXPECT_TRUE(h.initiates(-sc, up * ts, sc));
}

TEST(HybridFracture, InitiationWithUnbreakableStrengthsDoesNotOverflow) {
  // initiates() tests a^2 >= 1 or tau^2 >= tau_s^2 (1 - a^2) instead of
  // dividing by tau_s: with strengths of 1e200 Pa ("unbreakable") tau_s^2 is
  // inf, and the bond must still hold, not break on inf >= inf.
  HybridFractureFailure h = hybrid();
  h.tensile_strength = 1e200;
  h.cohesion = 1e200;
  EXPECT_FALSE(h.initiates(1e8, 1e8, 0.0));
  EXPECT_FALSE(h.initiates(-1e8, 1e8, 1e8));
  EXPECT_TRUE(h.initiates(1e200, 0.0, 0.0));  // a = 1 exactly: on the curve
}

TEST(HybridFracture, MixedModeEnergyBenzeggaghKenaneEq18) {
  const HybridFractureFailure h = hybrid();
  EXPECT_NEAR(h.mixedModeEnergy(0.0, 0.0), kGIc, kRel * kGIc);
  EXPECT_NEAR(h.mixedModeEnergy(1.0, 0.0), kGIIc, kRel * kGIIc);
  // 0.5^1.75 = 0.29730: 128.65 J/m^2 (linear mixing would give 192.5).
  EXPECT_NEAR(h.mixedModeEnergy(0.5, 0.0), kGIc + (kGIIc - kGIc) * std::pow(0.5, 1.75),
              kRel * kGIIc);
  EXPECT_NEAR(h.mixedModeEnergy(0.5, 0.0), 128.650, 1e-3);
}

TEST(HybridFracture, DamageCurveEq16StandardForm) {
  // D = df (dmax - d0) / (dmax (df - d0)); d0 = 1, df = 3.
  const double d0 = 1.0, df = 3.0;
  EXPECT_EQ(HybridFractureFailure::damage(0.5, d0, df), 0.0);  // elastic
  EXPECT_EQ(HybridFractureFailure::damage(d0, d0, df), 0.0);
  EXPECT_NEAR(HybridFractureFailure::damage(1.5, d0, df), 0.5, kRel);  // 3*0.5/(1.5*2)
  EXPECT_NEAR(HybridFractureFailure::damage(2.0, d0, df), 0.75, kRel);
  EXPECT_NEAR(HybridFractureFailure::damage(2.5, d0, df), 0.9, kRel);
  EXPECT_NEAR(HybridFractureFailure::damage(df, d0, df), 1.0, kRel);
  EXPECT_EQ(HybridFractureFailure::damage(4.0, d0, df), 1.0);  // clamped
  // The point of the form: the secant traction (1 - D) dmax falls linearly
  // from d0 at d0 to 0 at df (linear softening). The paper's inverted form
  // gives D = 2 at dmax = 1.5 and no such line.
  for (double dm : {1.2, 1.7, 2.3, 2.9}) {
    EXPECT_NEAR((1.0 - HybridFractureFailure::damage(dm, d0, df)) * dm, d0 * (df - dm) / (df - d0),
                kRel);
  }
}

TEST(HybridFracture, ConfinementRaisesModeTwoEnergyWithTheSquareOfTheStrength) {
  // GIIc' = GIIc (tau_s / c)^2: at 2 MPa of compression tau_s = 0.9 MPa.
  const HybridFractureFailure h = hybrid();
  const double s = (kCohesion + kMuB * 2.0e6) / kCohesion;
  EXPECT_NEAR(h.confinedGiic(2.0e6), kGIIc * s * s, kRel * kGIIc * s * s);
  EXPECT_NEAR(h.mixedModeEnergy(1.0, 2.0e6), kGIIc * s * s, kRel * kGIIc * s * s);
  EXPECT_NEAR(h.mixedModeEnergy(0.0, 2.0e6), kGIc, kRel * kGIc);  // mode I unchanged
}

TEST(HybridFracture, InitiationRecordsWorkConjugateTractionOpeningAndEnergyModeMix) {
  const HybridFractureFailure h = hybrid();
  const BondLaw law = bohaiLaw();
  const double sigma = 0.8 * kSigmaT, tau = 0.7 * kCohesion;  // 0.64 + 0.49 > 1
  const double on = sigma / law.knb, os = tau / law.ksb;
  BondState s{};
  EXPECT_EQ(h.update(s, sigma, tau, 0.0, on, os), kFailNone);
  const double d0 = std::hypot(on, os);
  EXPECT_NEAR(s.d0, d0, kRel * os);  // eq. 15
  // t0 is the work conjugate of the equivalent opening (physics.md 5.2), not
  // hypot(sigma, tau): t0 d0 = sigma dn + tau ds.
  EXPECT_NEAR(s.t0 * s.d0, sigma * on + tau * os, kRel * tau * os);
  // beta = GII / (GI + GII) with the energies of the two springs.
  const double beta = tau * os / (sigma * on + tau * os);
  EXPECT_NEAR(s.gc, h.mixedModeEnergy(beta, 0.0), kRel * kGIIc);
  EXPECT_EQ(s.damage, 0.0);  // at initiation: dmax = d0
}

TEST(HybridFracture, TheFloorKeepsASofteningBranchBelowTheSnapBackBound) {
  // Gc = 5 J/m^2 < sigma_t^2 / (2 kn_b) = 11.5 J/m^2 would give df < d0 (a
  // bond failing at once); the floor df >= min_softening d0 applies instead.
  HybridFractureFailure h = hybrid();
  h.gic = 5.0;
  const BondLaw law = bohaiLaw();
  BondState s{};
  const double sig = 1.001 * kSigmaT;
  EXPECT_EQ(h.update(s, sig, 0.0, 0.0, sig / law.knb, 0.0), kFailNone);
  EXPECT_NEAR(2.0 * s.gc / s.t0, h.min_softening * s.d0, 1e-12 * s.d0);
  EXPECT_GT(s.gc, h.gic);
}

// A bond pulled (mode I: a stretch) or sheared (mode II: a tangential
// velocity for one step) by a fixed increment per step, quasi-statically. The
// hybrid model is updated every step and the force on the pulling side, the
// damaged (1 - D) times the undamaged load, is integrated over the imposed
// displacement by the trapezoidal rule.
struct Pull {
  double work = 0.0;  // [J]
  double peak = 0.0;  // largest force [N]
  BondState state{};  // at failure
  int steps = 0;
  bool failed = false;
};

Pull pullApart(bool shear, double du, int max_steps) {
  const BondLaw law = bohaiLaw();
  const HybridFractureFailure h = hybrid();
  const double dt = 1.0e-5;
  Pull p;
  double f_prev = 0.0;
  for (int i = 1; i <= max_steps; ++i) {
    const double dist = shear ? law.length : law.length + i * du;
    const Vec3 v = shear ? (du / dt) * kT : Vec3{0.0, 0.0, 0.0};
    const BondLoad L = parallelBond(law, kN, dist, v, {0, 0, 0}, p.state, dt);
    p.failed = h.update(p.state, L.sigma, L.tau, L.sigma_c, L.open_n, L.open_s) != kFailNone;
    const double f_undamaged = shear ? norm(L.fs_a) : L.fn;
    const double f = p.failed ? 0.0 : (1.0 - p.state.damage) * f_undamaged;
    p.work += 0.5 * (f_prev + f) * du;
    p.peak = std::fmax(p.peak, f);
    f_prev = f;
    p.steps = i;
    if (p.failed) break;
  }
  return p;
}

// Work of separation = G A. Error bound from the step size du: the force is
// linear in the displacement on the elastic and the softening branch and the
// peak lies on a sample (initiation is detected at a step and d0, t0 recorded
// there; the triangle 1/2 t0 df = Gc does not depend on where), so the
// trapezoidal rule is exact except in the last step, where the force reaches
// zero inside the step: error <= 1/2 F(last) du, relative du^2 / (df (df - d0))
// = (1/200)^2 * 1.5 ~ 4e-5 for 200 steps up to df, well inside the 1 %.
// Wrong factors (df = Gc / t0, eq. 16 inverted, I for J) are O(1) off.
TEST(HybridFracture, WorkOfSeparationPureTensionIsGIcA) {
  const BondLaw law = bohaiLaw();
  const double df = 2.0 * kGIc / kSigmaT;  // 1.4e-4 m ~ 3 d0
  const Pull p = pullApart(false, df / 200.0, 1000);
  ASSERT_TRUE(p.failed);
  EXPECT_EQ(p.state.gc, kGIc);  // beta = 0
  EXPECT_NEAR(p.work, kGIc * law.area, 1e-2 * kGIc * law.area);
  // Peak at sigma_t A within one step.
  EXPECT_NEAR(p.peak, kSigmaT * law.area, law.knb * law.area * df / 200.0);
  // Fails at the recorded final opening 2 Gc / t0 within a step. (t0 is
  // recorded at the first step past sigma_t, up to Kn du / A = 1.5 % high,
  // which moves df by as much but leaves 1/2 t0 df = Gc, the work, exact.)
  EXPECT_NEAR(p.state.t0, kSigmaT, law.knb * df / 200.0);
  EXPECT_NEAR(p.steps * df / 200.0, 2.0 * p.state.gc / p.state.t0, df / 200.0);
}

TEST(HybridFracture, WorkOfSeparationPureShearIsGIIcA) {
  const BondLaw law = bohaiLaw();
  const double df = 2.0 * kGIIc / kCohesion;  // 1.4e-3 m
  const Pull p = pullApart(true, df / 200.0, 1000);
  ASSERT_TRUE(p.failed);
  EXPECT_EQ(p.state.gc, kGIIc);  // beta = 1
  EXPECT_NEAR(p.work, kGIIc * law.area, 1e-2 * kGIIc * law.area);
  EXPECT_NEAR(p.peak, kCohesion * law.area, law.ksb * law.area * df / 200.0);
}

// Proportional mixed-mode paths: the normal and the shear opening grow in a
// fixed ratio, tan(theta) = us / un. The work of the damaged forces over the
// imposed displacement must be Gc(beta) A with beta the energy ratio
// ks_b us^2 / (kn_b un^2 + ks_b us^2) (physics.md 5.2). Step error as for the
// pure modes: 400 steps to the final opening, ~1e-5 relative. The paper's
// hypot(sigma, tau) traction dissipated 0.99 Gc at 10 deg, 0.77 Gc at 45 deg
// and 0.64 Gc at 80 deg for ks_b = 0.1 kn_b (issue 14).
TEST(HybridFracture, MixedModeWorkOfSeparationIsGcAAtEveryModeAngle) {
  const BondLaw law = bohaiLaw();
  const HybridFractureFailure h = hybrid();
  const double dt = 1.0e-5;
  for (double deg : {0.0, 10.0, 45.0, 80.0, 90.0}) {
    const double th = deg * M_PI / 180.0, c = std::cos(th), sn = std::sin(th);
    // Initiation on the ellipse (eq. 14), then df = 2 Gc / t0 with t0 = k_eq d0.
    const double d0 = 1.0 / std::hypot(law.knb * c / kSigmaT, law.ksb * sn / kCohesion);
    const double keq = law.knb * c * c + law.ksb * sn * sn;
    const double beta = law.ksb * sn * sn / keq;
    const double gc = h.mixedModeEnergy(beta, 0.0);
    const double df = 2.0 * gc / (keq * d0);
    ASSERT_GT(df, 1.5 * d0) << deg;
    const double du = df / 400.0;
    BondState st{};
    double work = 0.0, fn_prev = 0.0, fs_prev = 0.0;
    int code = kFailNone, steps = 0;
    for (int i = 1; i <= 2000 && code == kFailNone; ++i) {
      const BondLoad L =
          parallelBond(law, kN, law.length + i * du * c, (du * sn / dt) * kT, {0, 0, 0}, st, dt);
      code = h.update(st, L.sigma, L.tau, L.sigma_c, L.open_n, L.open_s);
      const double keep = code != kFailNone ? 0.0 : 1.0 - st.damage;
      const double fn = keep * L.fn, fs = keep * norm(L.fs_a);
      work += 0.5 * (fn_prev + fn) * du * c + 0.5 * (fs_prev + fs) * du * sn;
      fn_prev = fn;
      fs_prev = fs;
      steps = i;
    }
    ASSERT_NE(code, kFailNone) << deg << " deg: no failure in " << steps << " steps";
    EXPECT_NEAR(work, gc * law.area, 1e-2 * gc * law.area) << deg << " deg";
    EXPECT_NEAR(st.gc, gc, 2e-2 * gc) << deg << " deg";  // initiation one step past the ellipse
    EXPECT_EQ(code & (kFailTension | kFailShear), beta < 0.5 ? kFailTension : kFailShear) << deg;
    EXPECT_EQ(code & kFailInstant, 0) << deg << " deg: it softened for many steps";
  }
}

// The hybrid law must soften at every initiation state the crushing zone can
// produce (physics.md 5.2): before, delta_f = 2 Gc / t0 fell to delta_0
// above ~1.83 MPa (Bohai) / 3.70 MPa (wind turbine) of compression, and a
// bond failed at once. Checked on the shipped inputs' laws, for 0-5 MPa of
// confinement and every mode angle on the initiation ellipse, with the floor
// switched off: the confinement-aware energy alone keeps delta_f >= 1.5
// delta_0 (the defaults choose 3 delta_0 in the pure modes).
TEST(HybridFracture, NoSnapBackUnderConfinementAtTheShippedStrengths) {
  for (const char* name : {"bohai_hybrid", "wind_turbine"}) {
    const Config cfg = loadConfig(std::string(ICEDEM_SOURCE_DIR) + "/inputs/" + name + ".toml");
    HybridFractureFailure h = deriveModel(cfg).hybrid;
    h.min_softening = 1.0 + 1e-12;  // the floor off: the energy itself must do it
    double worst = 1e300;
    for (double sc = 0.0; sc <= 5.0e6; sc += 0.25e6) {
      const double ts = h.shearStrength(sc);
      for (int k = 0; k <= 90; ++k) {
        const double psi = k * M_PI / 180.0, up = 1.0 + 1e-9;
        const double sigma = up * h.tensile_strength * std::cos(psi), tau = up * ts * std::sin(psi);
        BondState st{};
        ASSERT_EQ(h.update(st, sigma, tau, sc, sigma / h.knb, tau / h.ksb), kFailNone)
            << name << " sigma_c " << sc << " psi " << k;
        ASSERT_GT(st.d0, 0.0);
        worst = std::min(worst, 2.0 * st.gc / st.t0 / st.d0);
      }
    }
    EXPECT_GE(worst, 1.5) << name;
    std::printf("[ hybrid   ] %s: smallest delta_f / delta_0 over 0-5 MPa, all modes: %.3f\n", name,
                worst);
  }
}

TEST(HybridFracture, SecantUnloadingDamageNeverHeals) {
  const BondLaw law = bohaiLaw();
  const HybridFractureFailure h = hybrid();
  const double d0 = kSigmaT / law.knb;
  BondState s{};
  auto at = [&](double u) {  // stretch u, quasi-static
    const BondLoad L = parallelBond(law, kN, law.length + u, {0, 0, 0}, {0, 0, 0}, s, 1e-5);
    EXPECT_EQ(h.update(s, L.sigma, L.tau, L.sigma_c, L.open_n, L.open_s), kFailNone);
    return (1.0 - s.damage) * L.fn;
  };
  // Load in small steps past initiation to 2 d0.
  for (int i = 1; i <= 400; ++i) at(2.0 * d0 * i / 400.0);
  const double dmax = s.dmax, d1 = s.damage;
  const double df = 2.0 * s.gc / s.t0;
  EXPECT_NEAR(dmax, 2.0 * d0, 1e-9 * d0);
  EXPECT_GT(d1, 0.0);
  EXPECT_NEAR(d1, HybridFractureFailure::damage(dmax, s.d0, df), kRel);
  const double k_secant = (1.0 - d1) * law.knb * law.area;
  // Unload to 0.5 d0 and reload to 1.5 d0: D and dmax stay, the force follows
  // the secant line through the origin.
  for (double u : {1.5 * d0, 0.5 * d0, 1.0 * d0, 1.5 * d0, 1.99 * d0}) {
    const double f = at(u);
    EXPECT_EQ(s.damage, d1) << "u/d0 = " << u / d0;
    EXPECT_EQ(s.dmax, dmax);
    EXPECT_NEAR(f, k_secant * u, 1e-9 * k_secant * u);
  }
  // Past dmax, damage grows again.
  at(2.2 * d0);
  EXPECT_GT(s.damage, d1);
  EXPECT_NEAR(s.damage, HybridFractureFailure::damage(s.dmax, s.d0, df), kRel);
}

}  // namespace
}  // namespace icedem
