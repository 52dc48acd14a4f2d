#pragma once
/// \file lab_rig.hpp
/// A virtual testing machine: a specimen cut from a case's lattice (the same
/// element size, bonds, laws and time step), run by the CPU backend's own
/// kernels (ParticleSystem: KickDrift, ComputeForces, Kick, the neighbour
/// lists), with grips whose motion is prescribed (docs/calibration.md §2).
/// The specimen is dry and weightless (no water, no gravity, no pile): the
/// laboratory tests of the paper's ref. 51 measure the ice, not the sea.
#include <cstdint>
#include <memory>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_system.hpp"

namespace icedem {

/// Components a grip prescribes (bits).
enum GripMask : unsigned {
  kGripX = 1u,
  kGripY = 2u,
  kGripZ = 4u,
  kGripSpin = 8u,  ///< angular velocity held at zero (a clamp)
};

class LabRig {
 public:
  /// A block of nx columns x ny rows x nz layers of the case's lattice.
  LabRig(const Config& case_config, int nx, int ny, int nz);

  const Config& config() const { return m_config; }
  const ModelParameters& model() const { return m_model; }
  const HcpLattice& lattice() const { return *m_lattice; }
  int count() const { return m_n; }
  int nx() const { return m_nx; }
  int ny() const { return m_ny; }
  int nz() const { return m_nz; }
  /// Reference (as built) and current positions, velocities, forces.
  const ParticleStore& state() { return m_system->host(); }
  double dt() const { return m_model.dt; }
  double time() const { return static_cast<double>(m_step) * m_model.dt; }
  int64_t stepIndex() const { return m_step; }
  int64_t bondsInitial() const { return m_bonds_initial; }
  int64_t failures() const { return m_failures; }
  /// Lattice indices of local particle i (from its gid).
  void siteOf(int i, int& ix, int& iy, int& iz) const;

  /// A grip: particles whose components in `mask` follow the grip's
  /// displacement from their reference positions. Returns its index.
  int addGrip(const std::vector<int>& particles, unsigned mask);
  /// Velocity of a grip for the next steps [m/s].
  void setGripVelocity(int grip, Vec3 v) { m_grips[static_cast<size_t>(grip)].velocity = v; }
  Vec3 gripDisplacement(int grip) const { return m_grips[static_cast<size_t>(grip)].displacement; }
  /// Force the specimen exerts on the grip at the last step [N] (minus the
  /// load the machine applies).
  Vec3 gripForce(int grip) const { return m_grips[static_cast<size_t>(grip)].force; }
  /// An external force on each of `particles` (a dead load) [N each].
  void setLoad(const std::vector<int>& particles, Vec3 per_particle);
  void setLoadValue(Vec3 per_particle) { m_load = per_particle; }

  /// One step of the solver's velocity Verlet with the grips applied.
  void step();

  /// Mean of a position component over particles, current or reference [m].
  double meanPosition(const std::vector<int>& particles, int axis, bool reference = false);
  /// Particles whose lattice index along `axis` lies in [lo, hi].
  std::vector<int> slice(int axis, int lo, int hi) const;

 private:
  struct Grip {
    std::vector<int> particles;
    unsigned mask;
    Vec3 velocity{0.0, 0.0, 0.0};
    Vec3 displacement{0.0, 0.0, 0.0};
    Vec3 force{0.0, 0.0, 0.0};
  };
  void applyGrips(bool positions);
  void rebuild();

  Config m_config;
  ModelParameters m_model;
  std::unique_ptr<HcpLattice> m_lattice;
  std::unique_ptr<ParticleSystem> m_system;
  StepParams m_params{};
  PileState m_far_pile{};  ///< m_params.pile: fixed, far from the specimen
  NeighborBuild m_build{};
  int m_n = 0, m_nx = 0, m_ny = 0, m_nz = 0;
  int64_t m_step = 0, m_failures = 0, m_bonds_initial = 0;
  std::vector<Grip> m_grips;
  std::vector<int> m_loaded;
  Vec3 m_load{0.0, 0.0, 0.0};
};

/// The case's configuration with a specimen's geometry: nx x ny x nz sites,
/// no boundary rows (the rest, laws and time step included, unchanged).
Config specimenConfig(const Config& case_config, int nx, int ny, int nz);

}  // namespace icedem
