#pragma once
/// \file model_parameters.hpp
/// Quantities derived once from the configuration: particle size and mass,
/// the contact, bond, failure and water laws, the pile's three degrees of
/// freedom and the time step. Derivation validates what depends on several
/// keys (time step stability, snap-back bound, stated natural frequency).
#include <cstdint>

#include "icedem/config.hpp"
#include "icedem/damped_stability.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/physics/contact.hpp"
#include "icedem/physics/hybrid_fracture_failure.hpp"
#include "icedem/physics/hydro.hpp"
#include "icedem/physics/mohr_coulomb_failure.hpp"
#include "icedem/physics/parallel_bond.hpp"
#include "icedem/physics/pile_oscillator.hpp"

namespace icedem {

struct ModelParameters {
  double radius = 0;              ///< r = D / 2 [m]
  double mass = 0;                ///< sphere mass [kg]
  double inertia = 0;             ///< sphere moment of inertia 0.4 m r^2 [kg m^2]
  double youngs_modulus = 0;      ///< E [Pa] (given, or 2 kn / (pi r), eq. 6)
  double damping_ratio = 0;       ///< contact zeta_n from the measured restitution (physics.md §3)
  double bond_damping_ratio = 0;  ///< bond dashpot zeta (bond.damping_ratio, physics.md §4)
  ContactLaw ice_contact{};       ///< sphere-sphere
  ContactLaw pile_contact{};      ///< sphere-pile (Kn = pi E r, m_ij = m)
  BondLaw bond{};
  MohrCoulombFailure mohr_coulomb{};
  HybridFractureFailure hybrid{};  ///< gic/giic with defaults resolved
  double snapback_gic = 0;         ///< lower bound sigma_t^2 / (2 kn_b) on GIc [J/m^2]
  double snapback_giic = 0;        ///< lower bound c^2 / (2 ks_b) on GIIc [J/m^2]
  WaterLaw water{};
  double boundary_kn = 0;    ///< spring of the boundary rows [N/m] (the bonds' Kn)
  double boundary_cn = 0;    ///< damper of the boundary rows [N s/m] (the bonds' Cn)
  double dt = 0;             ///< time step [s]
  double dt_eq4 = 0;         ///< eq. 4 value [s]
  double dt_stable = 0;      ///< largest allowed step: safety x the damped critical step [s]
  double dt_gershgorin = 0;  ///< undamped Gershgorin bound, reported [s]
  DampedStabilityBound stability{};  ///< the lattice's damped bound and its parts (physics.md §2)
  double dt_pile_contact = 0;        ///< one element on the pile contact [s]
  double dt_boundary = 0;            ///< one element on a boundary spring [s]
  double dt_critical = 0;            ///< the smallest of the three [s]
  int layers = 0;                    ///< HCP layers of the sheet
  double lattice_thickness = 0;      ///< layers x layer spacing D sqrt(2/3) [m]
  double stack_thickness = 0;        ///< (layers - 1) D sqrt(2/3) + D, top to bottom [m]
  double mass_thickness = 0;         ///< mass per area / ice density [m]
  int64_t steps = 0;                 ///< ceil(end_time / dt)
  double skin = 0;                   ///< neighbour skin [m]
  double cutoff = 0;                 ///< neighbour cutoff 2r + skin [m]
  double pile_radius = 0;            ///< Rp [m]
  bool pile_fixed = true;
  OscillatorDof pile_x{}, pile_y{}, pile_rot{};
  double pile_natural_frequency_hz = 0;  ///< from k and m, 0 for a fixed pile
  double guard_speed_floor = 0;          ///< the guard's lowest limit [m/s] (physics.md 2.1)
  double guard_speed_limit = 0;          ///< the guard's limit at the case's ice.speed [m/s]
};

/// Derives and validates; throws ConfigError.
ModelParameters deriveModel(const Config& c);

/// The step's parameters that hold for the whole run (every law, the sizes,
/// the boundary springs); the caller sets what changes with time or lives in
/// the backend: ice_speed, current_speed and the pile pointer. The one place
/// these fields are filled (the run, the lab's rig and the force-sum tests).
StepParams runStepParams(const Config& c, const ModelParameters& m);

}  // namespace icedem
