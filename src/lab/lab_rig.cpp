/// \file lab_rig.cpp
/// The virtual testing machine of lab_rig.hpp. The step is the solver's
/// (ParticleSystem's KickDrift, ComputeForces, Kick, the same rebuild rule
/// as Simulation::step), with the grips written over the particles they
/// hold after each kick: the only addition.
#include "icedem/lab/lab_rig.hpp"

#include <cmath>
#include <limits>

namespace icedem {

Config specimenConfig(const Config& case_config, int nx, int ny, int nz) {
  Config c = case_config;
  const double d = c.ice.diameter;
  // HcpLattice takes floor(L / D) + 1 columns and floor(W / dy) + 1 rows.
  c.ice.length = (nx - 1) * d + 0.5 * d;
  c.ice.width = (ny - 1) * d * std::sqrt(3.0) / 2.0 + 0.25 * d;
  c.ice.layers = nz;
  c.ice.boundary_rows = 0;
  return c;
}

LabRig::LabRig(const Config& case_config, int nx, int ny, int nz)
    : m_config(specimenConfig(case_config, nx, ny, nz)), m_nx(nx), m_ny(ny), m_nz(nz) {
  m_model = deriveModel(m_config);
  m_lattice = std::make_unique<HcpLattice>(m_config, m_model);
  m_system = std::make_unique<ParticleSystem>(m_lattice->count());
  ParticleStore& h = m_system->host();
  h.resize(0, 0);
  m_lattice->generate(-std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity(), h);
  m_n = h.nOwned();
  int64_t slots = 0;
  for (size_t k = 0; k < h.bond_status.size(); ++k) slots += h.bond_status[k] == kBondIntact;
  m_bonds_initial = slots / 2;

  // Simulation::stepParams with the sea taken away: no gravity, buoyancy,
  // drag or pile; no boundary rows (none are built).
  StepParams& s = m_params;
  s = runStepParams(m_config, m_model);
  s.gravity = 0.0;
  s.water.gravity = 0.0;
  s.water.drag = 0.0;
  s.water.drag_moment = 0.0;
  // A fixed pile 1 km away: no specimen element ever reaches it.
  m_far_pile = PileState{};
  m_far_pile.fixed = 1;
  m_far_pile.x0 = m_far_pile.y0 = 1.0e3;
  m_far_pile.radius = m_model.pile_radius;
  s.pile = &m_far_pile;

  constexpr double inf = std::numeric_limits<double>::infinity();
  m_build.cutoff = m_model.cutoff;
  m_build.contact_range = 2.0 * m_model.radius;
  m_build.half_skin = 0.5 * m_model.skin;
  m_build.fast_speed2 = inf;
  m_build.cut_lo = -inf;
  m_build.cut_hi = inf;
  m_build.ghost_width = m_model.cutoff;
  rebuild();
  m_system->computeForces(m_params);
}

void LabRig::rebuild() {
  m_system->resizeGhosts(0);
  m_system->buildNeighbors(m_build);
}

void LabRig::siteOf(int i, int& ix, int& iy, int& iz) const {
  const int64_t g = m_system->host().gid[static_cast<size_t>(i)];
  iz = static_cast<int>(g % m_nz);
  iy = static_cast<int>((g / m_nz) % m_lattice->ny());
  ix = static_cast<int>(g / (static_cast<int64_t>(m_nz) * m_lattice->ny()));
}

std::vector<int> LabRig::slice(int axis, int lo, int hi) const {
  std::vector<int> out;
  for (int i = 0; i < m_n; ++i) {
    int s[3];
    siteOf(i, s[0], s[1], s[2]);
    if (s[axis] >= lo && s[axis] <= hi) out.push_back(i);
  }
  return out;
}

int LabRig::addGrip(const std::vector<int>& particles, unsigned mask) {
  Grip g;
  g.particles = particles;
  g.mask = mask;
  m_grips.push_back(g);
  return static_cast<int>(m_grips.size()) - 1;
}

void LabRig::setLoad(const std::vector<int>& particles, Vec3 per_particle) {
  m_loaded = particles;
  m_load = per_particle;
}

void LabRig::applyGrips(bool positions) {
  ParticleStore& h = m_system->host();
  for (const Grip& g : m_grips)
    for (int i : g.particles) {
      const size_t k = static_cast<size_t>(i);
      if (g.mask & kGripX) {
        if (positions) h.x[k] = h.x0[k] + g.displacement.x;
        h.vx[k] = g.velocity.x;
      }
      if (g.mask & kGripY) {
        if (positions) h.y[k] = h.y0[k] + g.displacement.y;
        h.vy[k] = g.velocity.y;
      }
      if (g.mask & kGripZ) {
        if (positions) h.z[k] = h.z0[k] + g.displacement.z;
        h.vz[k] = g.velocity.z;
      }
      if (g.mask & kGripSpin) h.wx[k] = h.wy[k] = h.wz[k] = 0.0;
    }
}

void LabRig::step() {
  m_system->kickDrift(m_params, 0.0);
  ++m_step;
  for (Grip& g : m_grips) g.displacement += m_params.dt * g.velocity;
  applyGrips(true);
  const double half_skin = 0.5 * m_model.skin;
  if (!(m_system->maxDisplacementSq() <= half_skin * half_skin)) rebuild();
  m_system->computeForces(m_params);
  ParticleStore& h = m_system->host();
  for (Grip& g : m_grips) {
    g.force = Vec3{0.0, 0.0, 0.0};
    for (int i : g.particles) {
      const size_t k = static_cast<size_t>(i);
      g.force += Vec3{h.fx[k], h.fy[k], h.fz[k]};
    }
  }
  for (int i : m_loaded) {
    const size_t k = static_cast<size_t>(i);
    h.fx[k] += m_load.x;
    h.fy[k] += m_load.y;
    h.fz[k] += m_load.z;
  }
  const StepCounts c = m_system->counts();
  m_failures += c.failures;
  m_system->kick(m_params);
  applyGrips(false);
}

double LabRig::meanPosition(const std::vector<int>& particles, int axis, bool reference) {
  const ParticleStore& h = m_system->host();
  const std::vector<double>* v[2][3] = {{&h.x, &h.y, &h.z}, {&h.x0, &h.y0, &h.z0}};
  const std::vector<double>& a = *v[reference ? 1 : 0][axis];
  double s = 0.0;
  for (int i : particles) s += a[static_cast<size_t>(i)];
  return particles.empty() ? 0.0 : s / static_cast<double>(particles.size());
}

}  // namespace icedem
