/// \file model_parameters.cpp
/// Derivation of the model constants from the configuration (physics.md),
/// with the checks that involve several keys.
#include "icedem/model_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "icedem/damped_stability.hpp"
#include "icedem/number_text.hpp"
#include "icedem/physics/timestep.hpp"

namespace icedem {
namespace {

std::string num(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// Shortest text that reads back as v, as a user would write it (10, 0.35,
/// 3e-5).
std::string asWritten(double v) {
  if (!std::isfinite(v) || v == 0.0) return num(v);
  return shortestDecimal(v);
}

OscillatorDof dof(double mass, double stiffness, double zeta) {
  return OscillatorDof{mass, stiffness, dampingFromRatio(zeta, stiffness, mass)};
}

void derivePile(const Config& c, ModelParameters& p) {
  const PileConfig& pc = c.pile;
  p.pile_radius = 0.5 * pc.diameter;
  p.pile_fixed = pc.fixed;

  // A stated natural frequency must agree with k and m whenever both are
  // given, fixed or not (physics.md 8: the paper's 1.77 "Hz" is rad/s).
  if (pc.natural_frequency_hz > 0.0 && pc.mass > 0.0 && pc.stiffness > 0.0) {
    const double omega = std::sqrt(pc.stiffness / pc.mass);
    const double f = omega / (2.0 * M_PI);
    const double stated = pc.natural_frequency_hz;
    if (std::fabs(stated - f) > 0.02 * f) {
      std::string msg = "contradicts pile.stiffness and pile.mass: sqrt(k/m)/(2 pi) = " + num(f) +
                        " Hz (sqrt(k/m) = " + num(omega) + " rad/s)";
      if (std::fabs(stated - omega) <= 0.02 * omega)
        msg +=
            "; the stated value looks like an angular frequency in rad/s, not Hz "
            "(physics.md 8: the paper's 1.77 \"Hz\" is 1.774 rad/s = 0.282 Hz)";
      msg += ": state " + num(f) + " Hz or 0 (not stated), or correct pile.stiffness / pile.mass";
      throw ConfigError("pile.natural_frequency_hz", asWritten(stated), msg);
    }
  }

  if (pc.fixed) {
    p.pile_x = p.pile_y = p.pile_rot = OscillatorDof{0.0, 0.0, 0.0};
    p.pile_natural_frequency_hz = 0.0;
    return;
  }
  if (!(pc.mass > 0.0))
    throw ConfigError(
        "pile.mass", asWritten(pc.mass),
        "expected the pile modal mass > 0 in kg for a moving pile, or set pile.fixed = true");
  if (!(pc.stiffness > 0.0))
    throw ConfigError(
        "pile.stiffness", asWritten(pc.stiffness),
        "expected the pile stiffness > 0 in N/m for a moving pile, or set pile.fixed = true");
  if (!(pc.damping_ratio >= 0.0))
    throw ConfigError(
        "pile.damping_ratio", asWritten(pc.damping_ratio),
        "expected the pile damping ratio >= 0 for a moving pile, or set pile.fixed = true");

  p.pile_x = dof(pc.mass, pc.stiffness, pc.damping_ratio);
  p.pile_y = p.pile_x;
  // Rotation has its own stiffness and damping (physics.md 8); defaults give
  // the translational natural frequency and damping ratio.
  const double iz = pc.inertia > 0.0 ? pc.inertia : 0.5 * pc.mass * p.pile_radius * p.pile_radius;
  const double kth = pc.rot_stiffness > 0.0 ? pc.rot_stiffness : iz * (pc.stiffness / pc.mass);
  const double zth = pc.rot_damping_ratio >= 0.0 ? pc.rot_damping_ratio : pc.damping_ratio;
  p.pile_rot = dof(iz, kth, zth);
  p.pile_natural_frequency_hz = naturalFrequencyHz(p.pile_x);
}

}  // namespace

ModelParameters deriveModel(const Config& c) {
  ModelParameters p;
  const IceConfig& ice = c.ice;

  // Elements (physics.md 1-2).
  p.radius = 0.5 * ice.diameter;
  const double r = p.radius;
  p.mass = ice.density * 4.0 / 3.0 * M_PI * r * r * r;
  p.inertia = 0.4 * p.mass * r * r;

  // Modulus: exactly one of E and kn (eq. 6 relates them).
  const bool has_e = ice.youngs_modulus > 0.0;
  const bool has_kn = ice.normal_stiffness > 0.0;
  if (has_e == has_kn) {
    throw ConfigError(
        "ice.youngs_modulus", asWritten(ice.youngs_modulus),
        std::string(has_e ? "and ice.normal_stiffness are both given"
                          : "and ice.normal_stiffness are both missing") +
            ": give exactly one of ice.youngs_modulus (E > 0 in Pa) or ice.normal_stiffness "
            "(kn > 0 in N/m); the other follows from eq. 6, E = 2 kn / (pi r)");
  }
  p.youngs_modulus = has_e ? ice.youngs_modulus : modulusFromStiffness(ice.normal_stiffness, r);
  const double e_mod = p.youngs_modulus;

  // Ice-ice contact (physics.md 3).
  const double kn = normalStiffness(e_mod, r, r);
  const double ks = ice.shear_stiffness_ratio * kn;
  // ice.restitution is the restitution a two-element impact measures, with
  // the compression-only clamp (physics.md §3): zeta from its inverse.
  p.damping_ratio = dampingRatioFromRestitution(ice.restitution);
  const double cn = normalDamping(p.damping_ratio, kn, p.mass, p.mass);
  const double cs = ice.shear_damping_ratio * cn;
  p.ice_contact = ContactLaw{kn, cn, ks, cs, ice.friction};

  // Ice-pile contact: infinite radius and mass on the pile side.
  const double kn_p = normalStiffness(e_mod, r, 0.0);
  const double xi_p = dampingRatioFromRestitution(c.pile.restitution);
  const double cn_p = normalDamping(xi_p, kn_p, p.mass, 0.0);
  p.pile_contact = ContactLaw{kn_p, cn_p, ice.shear_stiffness_ratio * kn_p,
                              ice.shear_damping_ratio * cn_p, c.pile.friction};

  // The element's own time scale sqrt(m / Kn) must be a number double
  // precision can step (ice.density = 1e-300 makes it underflow): the time
  // step and its stability analysis are built on it.
  {
    const double t_elem = std::sqrt(p.mass / kn);
    if (!(t_elem > 1e-30 && t_elem < 1e30))
      throw ConfigError("ice.density", asWritten(ice.density),
                        "gives elements of " + num(p.mass) + " kg on a contact stiffness of " +
                            num(kn) + " N/m: their time scale sqrt(m / Kn) = " + num(t_elem) +
                            " s cannot be integrated in double precision; expected physical "
                            "ice properties (sea ice: about 920 kg/m^3)");
  }

  // Parallel bond (physics.md 4): Rb = lambda min(ri, rj), length D. Its
  // dashpots are its own (bond.damping_ratio of the pair's critical
  // damping), not the contact's: the contact's restitution describes
  // impacts, not the ice's material damping.
  p.bond_damping_ratio = c.bond.damping_ratio;
  const double cn_b = normalDamping(c.bond.damping_ratio, kn, p.mass, p.mass);
  p.bond = makeBondLaw(c.bond.radius_multiplier * r, kn, ks, cn_b, ice.shear_damping_ratio * cn_b,
                       ice.diameter);

  // Failure laws (physics.md 5).
  const BondConfig& b = c.bond;
  if (!(b.min_softening_ratio > 1.0))
    throw ConfigError("bond.min_softening_ratio", asWritten(b.min_softening_ratio),
                      "expected a ratio > 1 (delta_f > delta_0: a bond must soften before it "
                      "fails, physics.md 5.2); the default is 1.5");
  p.mohr_coulomb = MohrCoulombFailure{b.tensile_strength, b.cohesion, b.friction};
  p.snapback_gic = b.tensile_strength * b.tensile_strength / (2.0 * p.bond.knb);
  p.snapback_giic = b.cohesion * b.cohesion / (2.0 * p.bond.ksb);
  double gic = b.gic > 0.0 ? b.gic : 3.0 * p.snapback_gic;
  double giic = b.giic > 0.0 ? b.giic : 3.0 * p.snapback_giic;
  if (b.model == FailureModel::Hybrid) {
    if (b.gic > 0.0 && b.gic <= p.snapback_gic)
      throw ConfigError(
          "bond.gic", asWritten(b.gic),
          "expected GIc above the snap-back bound sigma_t^2 / (2 kn_b) = " + num(p.snapback_gic) +
              " J/m^2 (delta_f > delta_0, physics.md 5.2); 0 gives 3x the bound (" +
              num(3.0 * p.snapback_gic) + " J/m^2)");
    if (b.giic > 0.0 && b.giic <= p.snapback_giic)
      throw ConfigError(
          "bond.giic", asWritten(b.giic),
          "expected GIIc above the snap-back bound c^2 / (2 ks_b) = " + num(p.snapback_giic) +
              " J/m^2 (delta_f > delta_0, physics.md 5.2); 0 gives 3x the bound (" +
              num(3.0 * p.snapback_giic) + " J/m^2)");
  }
  p.hybrid = HybridFractureFailure{
      b.tensile_strength, b.cohesion, b.friction,           gic, giic, b.bk_exponent,
      p.bond.knb,         p.bond.ksb, b.min_softening_ratio};

  // Water (physics.md 6).
  p.water =
      WaterLaw{c.water.density, c.water.gravity, c.water.drag, c.water.drag_moment, c.water.level};

  // Far-field boundary springs (physics.md 7): the contact's Kn, Cn.
  p.boundary_kn = kn;
  p.boundary_cn = cn;

  // Time step (physics.md 2). Eq. 4 and the undamped Gershgorin bound are
  // reported; the step comes from the damped bound of the lattice at its
  // stiffest state (damped_stability.hpp) times time.stability_safety.
  p.dt_eq4 = rayleighTimeStep(c.time.gamma, r, ice.poisson_ratio, ice.density, e_mod);
  p.dt_gershgorin = stableTimeStep(p.mass, kn, ks, c.bond.radius_multiplier);
  p.stability =
      dampedStabilityBound(LatticeLaws{p.mass, p.inertia, r, p.ice_contact, p.bond, true});
  // An element on the pile or on a boundary spring is a grounded oscillator
  // of its own, outside the lattice analysis: a heavily damped pile contact
  // (pile.restitution 0.01: zeta 5.2) is unstable at the lattice's step.
  p.dt_pile_contact = groundedTimeStep(p.mass, p.pile_contact.kn, p.pile_contact.cn);
  p.dt_boundary = groundedTimeStep(p.mass, p.boundary_kn, p.boundary_cn);
  p.dt_critical = std::min({p.stability.dt_critical, p.dt_pile_contact, p.dt_boundary});
  p.dt_stable = c.time.stability_safety * p.dt_critical;
  if (c.time.dt > 0.0) {
    p.dt = c.time.dt;
    if (p.dt > p.dt_stable)
      throw ConfigError("time.dt", asWritten(p.dt),
                        "above the damped stability bound dt_max = " + num(p.dt_stable) +
                            " s (time.stability_safety " + asWritten(c.time.stability_safety) +
                            " x the critical " + num(p.dt_critical) +
                            " s, the smallest of the bonded lattice's with its dashpots, an "
                            "element's on the pile contact "
                            "and on a boundary spring; `icedem info` shows the parts): choose "
                            "time.dt <= " +
                            num(p.dt_stable, 3) + ", or 0 for the default");
  } else {
    p.dt = p.dt_stable;
  }
  p.steps = static_cast<int64_t>(std::ceil(c.time.end_time / p.dt - 1e-9));

  // Layers and the thickness the sheet has (physics.md 1): the lattice
  // thickness layers x D sqrt(2/3) is the continuum the HCP stack stands for
  // (one layer spacing of material per layer); the mass-equivalent solid
  // thickness and the stack height are reported beside it.
  const double dz = ice.diameter * std::sqrt(2.0 / 3.0);
  p.layers =
      ice.layers > 0 ? ice.layers : std::max(1, static_cast<int>(std::lround(ice.thickness / dz)));
  p.lattice_thickness = p.layers * dz;
  p.stack_thickness = (p.layers - 1) * dz + ice.diameter;
  p.mass_thickness = p.layers * M_PI * ice.diameter / (3.0 * std::sqrt(3.0));

  // Neighbour search.
  p.skin = c.neighbor.skin * ice.diameter;
  p.cutoff = 2.0 * r + p.skin;

  derivePile(c, p);

  // Run-time guard (physics.md 2.1). The drift speed sets the sheet's motion,
  // but not the speed of a fragment squeezed out of the crushing zone: that is
  // set by the contact force it carried, and a slow sheet fails at a higher
  // load (the wind turbine at 0.04 m/s: 42 m/s at its first failure, where
  // 1000 V is 40 m/s; docs/validation.md). So the limit has a floor: an
  // element released from a contact overlap delta leaves at most at
  // delta omega, omega = sqrt(pi E r / m) = sqrt(3) c / D (the pile contact,
  // Kn = pi E r; two elements, kn = pi E r / 2 on m / 2, the same), c =
  // sqrt(E / rho); 0.4 c is an overlap of a quarter of the diameter, which no
  // contact of the crushing zone reaches, while an instability passes it
  // within steps.
  constexpr double kFloorWaveSpeedFraction = 0.4;
  constexpr double kMinReferenceSpeed = 0.01;  // a sheet at rest (a test) may settle
  p.guard_speed_floor = c.run.max_speed_floor >= 0.0
                            ? c.run.max_speed_floor
                            : kFloorWaveSpeedFraction * std::sqrt(p.youngs_modulus / ice.density);
  p.guard_speed_limit = std::max(c.run.max_speed_factor * std::max(ice.speed, kMinReferenceSpeed),
                                 p.guard_speed_floor);
  return p;
}

StepParams runStepParams(const Config& c, const ModelParameters& m) {
  StepParams s{};
  s.dt = m.dt;
  s.radius = m.radius;
  s.mass = m.mass;
  s.inertia = m.inertia;
  s.gravity = m.water.gravity;
  s.ice_contact = m.ice_contact;
  s.pile_contact = m.pile_contact;
  s.bond = m.bond;
  s.failure = c.bond.model == FailureModel::Hybrid ? FailureLaw::Hybrid : FailureLaw::MohrCoulomb;
  s.mohr_coulomb = m.mohr_coulomb;
  s.hybrid_failure = m.hybrid;
  s.water = m.water;
  s.boundary_kn = m.boundary_kn;
  s.boundary_cn = m.boundary_cn;
  s.ice_speed = 0.0;
  s.current_speed = 0.0;
  s.pile = nullptr;
  return s;
}

}  // namespace icedem
