#pragma once
/// \file integrate.hpp
/// Velocity Verlet (physics.md §2), one particle per call: a half kick and a
/// drift, then after the forces a second half kick. Boundary elements have
/// their x velocity prescribed (physics.md §7).
#include <cmath>

#include "icedem/core/hd.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {

/// v += dt/2 F/m, w += dt/2 M/I: the half kick both halves of the step share.
ICEDEM_HD ICEDEM_INLINE void halfKick(const ParticleView& p, const StepParams& s, int i) {
  const double h = 0.5 * s.dt;
  const double im = 1.0 / s.mass;
  const double ii = 1.0 / s.inertia;
  p.vx[i] += h * p.fx[i] * im;
  p.vy[i] += h * p.fy[i] * im;
  p.vz[i] += h * p.fz[i] * im;
  p.wx[i] += h * p.tx[i] * ii;
  p.wy[i] += h * p.ty[i] * ii;
  p.wz[i] += h * p.tz[i] * ii;
}

/// v += dt/2 F/m, w += dt/2 M/I, then x += dt v. `speed_mid` is V at the
/// middle of the step: the drift velocity of boundary elements along x.
struct KickDrift {
  ParticleView p;
  StepParams s;
  double speed_mid;
  ICEDEM_HD void operator()(int i) const {
    halfKick(p, s, i);
    if (p.flags[i] & kFlagBoundary) p.vx[i] = speed_mid;
    p.x[i] += s.dt * p.vx[i];
    p.y[i] += s.dt * p.vy[i];
    p.z[i] += s.dt * p.vz[i];
  }
};

/// Second half kick with the new forces; boundary elements take V(t + dt).
struct Kick {
  ParticleView p;
  StepParams s;
  ICEDEM_HD void operator()(int i) const {
    halfKick(p, s, i);
    if (p.flags[i] & kFlagBoundary) p.vx[i] = s.ice_speed;
  }
};

/// Squared displacement since the last neighbour-list build, less the
/// particle's extra allowance (RebuildAllowance; 0 for most particles, which
/// leaves the value exact): a rebuild is due when the largest exceeds
/// (skin / 2)^2.
struct DisplacementSq {
  ParticleView p;
  double* out;
  ICEDEM_HD void operator()(int i) const {
    const double dx = p.x[i] - p.xr[i], dy = p.y[i] - p.yr[i], dz = p.z[i] - p.zr[i];
    out[i] = dx * dx + dy * dy + dz * dz - p.slack2[i];
  }
};

/// How far a particle is past its rebuild allowance: |x - x_build| -
/// sqrt(h^2 + slack2), h the half skin (negative: the distance it may still
/// move before a rebuild is due). The largest over the particles is the
/// room of the rebuild check bound (Simulation::checkInterval).
struct AllowanceOverrun {
  ParticleView p;
  double half_skin2;
  double* out;
  ICEDEM_HD void operator()(int i) const {
    const double dx = p.x[i] - p.xr[i], dy = p.y[i] - p.yr[i], dz = p.z[i] - p.zr[i];
    out[i] = sqrt(dx * dx + dy * dy + dz * dz) - sqrt(half_skin2 + p.slack2[i]);
  }
};

/// Squared speed of a particle for the run-time guard (physics.md §2): a
/// non-finite velocity reads as +infinity, so a maximum finds it.
struct SpeedSq {
  ParticleView p;
  double* out;
  ICEDEM_HD void operator()(int i) const {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    out[i] = (v2 == v2) ? v2 : HUGE_VAL;  // NaN != NaN
  }
};

/// Squared force of the last evaluation on a particle, for the rebuild check
/// bound (its largest acceleration); a non-finite force reads as +infinity.
struct ForceSq {
  ParticleView p;
  double* out;
  ICEDEM_HD void operator()(int i) const {
    const double f2 = p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i] + p.fz[i] * p.fz[i];
    out[i] = (f2 == f2) ? f2 : HUGE_VAL;  // NaN != NaN
  }
};

}  // namespace icedem
