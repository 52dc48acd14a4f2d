/// \file test_contact.cpp
/// Linear spring-dashpot contact with Coulomb friction (paper eqs. 5-10,
/// physics.md §3) against analytic values.
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/physics/contact.hpp"
#include "test_support.hpp"

namespace icedem {
namespace {

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

// A law with distinct, round magnitudes so that a mixed-up term shows.
ContactLaw testLaw() { return ContactLaw{1.0e6, 50.0, 1.0e5, 5.0, 0.2}; }

// An oblique normal, so that a component mix-up cannot hide behind an axis.
const Vec3 kN = unit(Vec3{1.0, 2.0, 2.0});

TEST(Contact, NormalStiffnessEq6) {
  // Kn = pi E Ri Rj / (Ri + Rj); unequal radii separate this from the paper's
  // misprinted denominator and from pi E R.
  const double e = 4.0e8;
  EXPECT_NEAR(normalStiffness(e, 1.0, 3.0), M_PI * e * 3.0 / 4.0, kRel * M_PI * e);
  EXPECT_NEAR(normalStiffness(e, 0.0224, 0.0224), M_PI * e * 0.0112, kRel * M_PI * e);
  // A body of infinite radius (the pile): Kn = pi E Ri.
  EXPECT_NEAR(normalStiffness(e, 0.05, 0.0), M_PI * e * 0.05, kRel * M_PI * e);
}

TEST(Contact, DampingRatioInvertsTheClampedRestitution) {
  // physics.md 3: zeta(e) inverts the restitution of the compression-only
  // linear dashpot (Schwager & Poeschel 2008), over its three branches
  // (zeta < 1/sqrt 2, up to 1, overdamped).
  for (double e : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.9, 0.999}) {
    const double zeta = dampingRatioFromRestitution(e);
    EXPECT_GT(zeta, 0.0);
    EXPECT_NEAR(clampedRestitution(zeta), e, 1e-10) << "e " << e;
  }
  EXPECT_EQ(dampingRatioFromRestitution(1.0), 0.0);  // elastic: no damping
  // Known values (the closed form against a direct RK4 integration of the
  // clamped impact, 2e4 steps, agreeing to 1e-8): zeta 0.253 -> 0.5027,
  // 0.5 -> 0.2984, 0.9 -> 0.1553, 1.2 -> 0.1052 (the overdamped branch).
  EXPECT_NEAR(clampedRestitution(0.253), 0.50269, 1e-5);
  EXPECT_NEAR(clampedRestitution(0.5), 0.29844, 1e-5);
  EXPECT_NEAR(clampedRestitution(0.9), 0.15528, 1e-5);
  EXPECT_NEAR(clampedRestitution(1.2), 0.10521, 1e-5);
  // Continuous where the branches meet.
  EXPECT_NEAR(clampedRestitution(1.0 - 1e-9), clampedRestitution(1.0), 1e-6);
  EXPECT_NEAR(clampedRestitution(1.0 + 1e-9), clampedRestitution(1.0), 1e-6);
  EXPECT_NEAR(clampedRestitution(std::sqrt(0.5) - 1e-12),
              clampedRestitution(std::sqrt(0.5) + 1e-12), 1e-9);
}

TEST(Contact, NormalDampingIsAFractionOfCritical) {
  // Cn = 2 zeta sqrt(m_ij Kn) (physics.md 3; eq. 7 as printed, xi sqrt(2 m_ij
  // Kn), is sqrt(2) short of it), with m_ij = mi mj / (mi + mj); unequal
  // masses separate m_ij from mi or the mean.
  const double zeta = 0.3, kn = 1.0e6;
  EXPECT_NEAR(normalDamping(zeta, kn, 2.0, 6.0), 2.0 * zeta * std::sqrt(1.5 * kn), kRel * 1e3);
  // Infinite mass partner (the pile): m_ij = mi.
  EXPECT_NEAR(normalDamping(zeta, kn, 2.0, 0.0), 2.0 * zeta * std::sqrt(2.0 * kn), kRel * 1e3);
}

TEST(Contact, NormalForceIsKnTimesOverlapPushingApart) {
  const ContactLaw law = testLaw();
  Vec3 shear{0.0, 0.0, 0.0};
  const double overlap = 1.0e-4;
  const ContactResult r = linearContact(law, overlap, kN, 0.01, 0.01, {0, 0, 0}, shear, 1e-5);
  EXPECT_NEAR(r.fn, law.kn * overlap, kRel * law.kn * overlap);
  // The force on a points from b to a (-n): contact repels.
  expectVecNear(r.force_a, (-law.kn * overlap) * kN, kRel * law.kn * overlap);
  EXPECT_FALSE(r.slipping);
}

TEST(Contact, NormalDampingResistsApproachAndSeparation) {
  const ContactLaw law = testLaw();
  const double overlap = 1.0e-4, v = 0.5;  // Kn d = 100 N, Cn v = 25 N
  Vec3 shear{0.0, 0.0, 0.0};
  // b approaching a (v_rel . n < 0): the dashpot adds to the repulsion.
  ContactResult r = linearContact(law, overlap, kN, 0.01, 0.01, (-v) * kN, shear, 1e-5);
  EXPECT_NEAR(r.fn, law.kn * overlap + law.cn * v, kRel * 125.0);
  expectVecNear(r.force_a, (-(law.kn * overlap + law.cn * v)) * kN, kRel * 125.0);
  // b separating slowly: the dashpot holds back, the force drops below Kn d.
  shear = {0.0, 0.0, 0.0};
  r = linearContact(law, overlap, kN, 0.01, 0.01, v * kN, shear, 1e-5);
  EXPECT_NEAR(r.fn, law.kn * overlap - law.cn * v, kRel * 125.0);
}

TEST(Contact, CompressionOnlyNoTensionWhenSeparatingFast) {
  const ContactLaw law = testLaw();
  const double overlap = 1.0e-4, v = 10.0;  // Kn d - Cn v = 100 - 500 < 0
  Vec3 shear{0.0, 0.0, 0.0};
  const ContactResult r = linearContact(law, overlap, kN, 0.01, 0.01, v * kN, shear, 1e-5);
  // Clamped to zero, not -400 N of attraction; no normal force means no
  // friction either (Coulomb cap mu * 0).
  EXPECT_EQ(r.fn, 0.0);
  expectVecNear(r.force_a, {0.0, 0.0, 0.0}, 0.0);
}

TEST(Contact, TangentialStickForceIsKsTimesStoredDisplacement) {
  const ContactLaw law = testLaw();
  const Vec3 n{0.0, 0.0, 1.0};
  const double overlap = 1.0e-3;  // Fn = 1000 N, cap 200 N
  // b displaced by ds in +x relative to a, at rest: spring only.
  const Vec3 ds{2.0e-4, 0.0, 0.0};  // Ks |ds| = 20 N < cap
  Vec3 shear = ds;
  ContactResult r = linearContact(law, overlap, n, 0.01, 0.01, {0, 0, 0}, shear, 1e-5);
  // The spring drags a along b's displacement: +Ks ds on a.
  expectVecNear(r.force_a, Vec3{law.ks * ds.x, 0.0, -law.kn * overlap}, kRel * 1e3);
  expectVecNear(shear, ds, 0.0);  // no motion: history unchanged
  EXPECT_FALSE(r.slipping);
  // With a tangential relative velocity the history grows by dt vt and the
  // dashpot adds Cs vt.
  const Vec3 vt{0.0, 0.3, 0.0};
  const double dt = 1.0e-4;
  shear = ds;
  r = linearContact(law, overlap, n, 0.01, 0.01, vt, shear, dt);
  expectVecNear(shear, ds + dt * vt, kRel * 1e-4);
  expectVecNear(r.force_a,
                Vec3{law.ks * ds.x, law.ks * dt * vt.y + law.cs * vt.y, -law.kn * overlap},
                kRel * 1e3);
}

TEST(Contact, SlipCapsAtMuFnAndRescalesStoredDisplacement) {
  const ContactLaw law = testLaw();
  const Vec3 n{0.0, 0.0, 1.0};
  const double overlap = 1.0e-4;       // Fn = 100 N, cap mu Fn = 20 N
  const Vec3 ds{3.0e-3, 4.0e-3, 0.0};  // Ks |ds| = 500 N >> cap
  Vec3 shear = ds;
  const ContactResult r = linearContact(law, overlap, n, 0.01, 0.01, {0, 0, 0}, shear, 1e-5);
  const double cap = law.mu * law.kn * overlap;
  EXPECT_TRUE(r.slipping);
  const Vec3 fs{r.force_a.x, r.force_a.y, 0.0};
  EXPECT_NEAR(norm(fs), cap, kRel * cap);
  // Direction kept: along ds (unit (0.6, 0.8, 0)).
  expectVecNear(fs, Vec3{0.6 * cap, 0.8 * cap, 0.0}, kRel * cap);
  // Stored displacement rescaled so that Ks |ds| = mu Fn, same direction.
  EXPECT_NEAR(law.ks * norm(shear), cap, kRel * cap);
  expectVecNear(shear, (cap / law.ks) * Vec3{0.6, 0.8, 0.0}, kRel * 1e-3);
}

TEST(Contact, ShearHistoryRotatedIntoNewTangentPlaneKeepsMagnitude) {
  const ContactLaw law = testLaw();
  // History stored in the plane normal to z; the normal has turned by 30 deg
  // about x since the last step.
  const double a = M_PI / 6.0;
  const Vec3 n{0.0, std::sin(a), std::cos(a)};
  const double d = 1.0e-4;
  Vec3 shear{0.0, d, 0.0};
  const ContactResult r = linearContact(law, 1.0e-3, n, 0.01, 0.01, {0, 0, 0}, shear, 1e-5);
  // Now tangent to n, same length (a projection alone would give d cos a).
  EXPECT_NEAR(dot(shear, n), 0.0, kRel * d);
  EXPECT_NEAR(norm(shear), d, kRel * d);
  // It lies in the plane of the old history and n: (0, cos a, -sin a) d.
  expectVecNear(shear, d * Vec3{0.0, std::cos(a), -std::sin(a)}, kRel * d);
  // The tangential force follows: Ks d, tangent.
  const Vec3 fs = r.force_a - dot(r.force_a, n) * n;
  EXPECT_NEAR(norm(fs), law.ks * d, kRel * law.ks * d);
  // A history along the rotation axis x is already tangent: unchanged.
  shear = {d, 0.0, 0.0};
  linearContact(law, 1.0e-3, n, 0.01, 0.01, {0, 0, 0}, shear, 1e-5);
  expectVecNear(shear, Vec3{d, 0.0, 0.0}, kRel * d);
}

TEST(Contact, MomentsAreRNCrossFsOnBothSpheres) {
  const ContactLaw law = testLaw();
  const Vec3 n{1.0, 0.0, 0.0};
  const double ra = 0.01, rb = 0.03, d = 1.0e-4;  // unequal arms
  Vec3 shear{0.0, d, 0.0};                        // b moved +y relative to a
  const ContactResult r = linearContact(law, 1.0e-3, n, ra, rb, {0, 0, 0}, shear, 1e-5);
  const double fs = law.ks * d;
  // Friction +y on a at its contact point +ra x: spins a about +z; -y on b at
  // -rb x: also +z. Both surfaces are turned so as to undo the slip (eq. 10).
  expectVecNear(r.torque_a, Vec3{0.0, 0.0, ra * fs}, kRel * fs);
  expectVecNear(r.torque_b, Vec3{0.0, 0.0, rb * fs}, kRel * fs);
  // Same as the moment of the contact force about each centre (the normal
  // part has no arm): (ra n) x F_a and (-rb n) x (-F_a).
  expectVecNear(r.torque_a, cross(ra * n, r.force_a), kRel * fs);
  expectVecNear(r.torque_b, cross((-rb) * n, (-1.0) * r.force_a), kRel * fs);
}

// --- Restitution of a head-on collision -------------------------------------

struct Collision {
  double e_measured;
  double zeta;  // actual damping ratio Cn / (2 sqrt(m_ij Kn))
};

// Two equal spheres meet head-on at t = 0 (touching, closing speed 2 v0) and
// are integrated with velocity Verlet; the contact force is evaluated with the
// end-of-step velocity (fixed-point iteration on the dashpot), which keeps the
// scheme second order for a velocity-dependent force. Starting exactly at
// first touch avoids an O(dt) error from the dashpot's jump to Cn v at impact.
Collision collide(double e, double steps_per_contact) {
  const double r = 0.0224, rho = 920.0;
  const double youngs = 2.0 * 1.72e7 / (M_PI * r);  // Bohai, Kn = 1.72e7 N/m
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double mij = 0.5 * m;
  const double kn = normalStiffness(youngs, r, r);
  const double cn = normalDamping(dampingRatioFromRestitution(e), kn, m, m);
  const ContactLaw law{kn, cn, 0.1 * kn, 0.1 * cn, 0.2};
  const double zeta = cn / (2.0 * std::sqrt(mij * kn));
  const double tc = M_PI / std::sqrt(kn / mij);  // the undamped half period
  const double dt = tc / steps_per_contact;
  const Vec3 n{1.0, 0.0, 0.0};
  const double v0 = 0.5;
  double xa = 0.0, va = v0, xb = 2.0 * r, vb = -v0;
  Vec3 shear{0.0, 0.0, 0.0};
  auto force = [&](double x_a, double x_b, double v_a, double v_b) {
    const double overlap = 2.0 * r - (x_b - x_a);
    if (overlap < 0.0) return 0.0;
    return linearContact(law, overlap, n, r, r, {v_b - v_a, 0.0, 0.0}, shear, dt).force_a.x;
  };
  double f = force(xa, xb, va, vb);
  for (int i = 0; i < 100 * static_cast<int>(steps_per_contact); ++i) {
    const double vah = va + 0.5 * dt * f / m, vbh = vb - 0.5 * dt * f / m;
    xa += dt * vah;
    xb += dt * vbh;
    va = vah;
    vb = vbh;
    for (int it = 0; it < 8; ++it) {  // 0.5 dt Cn / m <= 0.03 (e = 0.05): 8 passes reach 1e-12
      f = force(xa, xb, va, vb);
      va = vah + 0.5 * dt * f / m;
      vb = vbh - 0.5 * dt * f / m;
    }
    if (2.0 * r - (xb - xa) < 0.0) break;  // apart again
  }
  return {(vb - va) / (2.0 * v0), zeta};
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, HeadOnCollisionMeasuresTheInputRestitution) {
  const double e = GetParam();
  const Collision c = collide(e, 200.0);
  // ice.restitution is what an impact measures (physics.md 3). Tolerance
  // 1e-3: the scheme is second order, (omega dt)^2 ~ (pi/200)^2 = 2.5e-4,
  // times an O(0.1) constant; the last step, where the force crosses zero
  // and is clamped mid-step, misses an impulse <= 1/2 Kn v dt^2, i.e. 1/2
  // (omega dt)^2 relative. A dashpot of the wrong sign gives e > 1; the
  // unclamped inverse (the paper's xi(e)) gives 0.50 for e = 0.3, the
  // printed eq. 7 without the factor 2 gives 0.64.
  EXPECT_NEAR(c.e_measured, e, 1e-3) << "e input " << e;
  EXPECT_NEAR(c.e_measured, clampedRestitution(c.zeta), 1e-3);
  EXPECT_LT(c.e_measured, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Contact, Restitution, ::testing::Values(0.05, 0.3, 0.5, 0.9));

}  // namespace
}  // namespace icedem
