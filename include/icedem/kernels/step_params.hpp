#pragma once
/// \file step_params.hpp
/// Everything a kernel needs besides the particle arrays, by value: laws,
/// sizes and the state of the pile and of the far field in this step. Plain
/// data only, so nvcc sees no host headers.
#include "icedem/physics/contact.hpp"
#include "icedem/physics/hybrid_fracture_failure.hpp"
#include "icedem/physics/hydro.hpp"
#include "icedem/physics/mohr_coulomb_failure.hpp"
#include "icedem/physics/parallel_bond.hpp"
#include "icedem/physics/pile_motion.hpp"

namespace icedem {

/// The bond failure law a run uses (bond.model).
enum class FailureLaw : int { MohrCoulomb, Hybrid };

struct StepParams {
  double dt;       ///< time step [s]
  double radius;   ///< sphere radius [m]
  double mass;     ///< sphere mass [kg]
  double inertia;  ///< sphere moment of inertia [kg m^2]
  double gravity;  ///< [m/s^2], acts along -z
  ContactLaw ice_contact;
  ContactLaw pile_contact;
  BondLaw bond;
  FailureLaw failure;
  MohrCoulombFailure mohr_coulomb;
  HybridFractureFailure hybrid_failure;
  WaterLaw water;
  double boundary_kn;  ///< boundary-row spring [N/m]
  double boundary_cn;  ///< boundary-row damper [N s/m]
  // Per step:
  double ice_speed;      ///< prescribed far-field speed V(t) [m/s] at the kick's time
  double current_speed;  ///< water current uw along x [m/s]
  /// The pile, in the backend's memory (device memory on the GPU): its
  /// kinematics at this step's force evaluation are pileKinematics(*pile).
  /// A pointer, so that a pile advanced on the device needs no upload.
  const PileState* pile;
};

}  // namespace icedem
