#pragma once
/// \file pile_motion.hpp
/// The pile's whole state and one step of its three degrees of freedom (x,
/// y, rotation z; paper eq. 3, physics.md §8), as plain data and host+device
/// functions: the host's Pile (several ranks) and the backend's one-thread
/// pile update (one rank, state on the device) run this one implementation.
#include "icedem/core/hd.hpp"
#include "icedem/physics/pile_contact.hpp"
#include "icedem/physics/pile_oscillator.hpp"

namespace icedem {

/// Ice force [N] and moment [N m] on the pile.
struct PileLoad {
  double fx = 0, fy = 0, mz = 0;
};

struct PileState {
  OscillatorDof dof[3];  ///< x, y, rotation z
  DofState state[3];     ///< after pileBeginStep: q(t+dt), v(t+dt/2)
  DofState full[3];      ///< after pileFinishStep: q(t), v(t) (what the history records)
  PileLoad load;         ///< the load of the last pileFinishStep
  double x0, y0;         ///< axis at rest [m]
  double radius;         ///< Rp [m]
  int fixed;             ///< 1: the pile never moves
};

/// Second half kick of the step that produced `load`; afterwards `full` is
/// the full-step state. The oscillator uses the particles' split velocity
/// Verlet, damping implicit in this half (pile_oscillator.hpp).
ICEDEM_HD ICEDEM_INLINE void pileFinishStep(PileState& p, const PileLoad& load, double dt) {
  p.load = load;
  if (!p.fixed) {
    const double f[3] = {load.fx, load.fy, load.mz};
    for (int d = 0; d < 3; ++d) oscillatorKick(p.dof[d], p.state[d], f[d], dt);
  }
  for (int d = 0; d < 3; ++d) p.full[d] = p.state[d];
}

/// First half kick and drift of the next step with the same load.
ICEDEM_HD ICEDEM_INLINE void pileBeginStep(PileState& p, double dt) {
  if (p.fixed) return;
  const double f[3] = {p.load.fx, p.load.fy, p.load.mz};
  for (int d = 0; d < 3; ++d) oscillatorKickDrift(p.dof[d], p.state[d], f[d], dt);
}

/// Position and velocity at the next force evaluation.
ICEDEM_HD ICEDEM_INLINE PileKinematics pileKinematics(const PileState& p) {
  PileKinematics k{};
  k.x = p.x0 + p.state[0].q;
  k.y = p.y0 + p.state[1].q;
  k.theta = p.state[2].q;
  k.vx = p.state[0].v;
  k.vy = p.state[1].v;
  k.omega = p.state[2].v;
  k.radius = p.radius;
  return k;
}

}  // namespace icedem
