#include "icedem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "icedem/core/scoped_timer.hpp"
#include "icedem/launch_tuning.hpp"
#ifdef ICEDEM_HAVE_CUDA
#include "gpu_backend.hpp"  // cuda/: the CUDA backend's factory, plain C++
#endif

namespace icedem {

namespace {

std::string formatDuration(double s) {
  if (!(s >= 0) || s > 1e8) return "--:--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

Simulation::Simulation(const Config& c, const Communicator& comm, RunOptions opt)
    : m_config(c),
      m_model(deriveModel(c)),
      m_comm(comm),
      m_opt(std::move(opt)),
      m_lattice(m_config, m_model) {
  m_decomp = std::make_unique<SlabDecomposition>(m_comm.size(), m_lattice.xMin(), m_lattice.xMax(),
                                                 m_model.cutoff);
  m_system = makeParticleSystem(m_config, m_lattice.count(), m_comm);
  m_system->setGhostRefreshOnDevice(c.run.cuda_aware_mpi);
  m_exchange = std::make_unique<SlabCommunicator>(m_comm, *m_decomp, *m_system);
#ifdef ICEDEM_HAVE_CUDA
  // Ranks sharing a GPU: measured on one H100 shared by 2 ranks (Bohai),
  // the two force launches of the overlap cost 15 % (the ranks' kernels are
  // time-sliced, so there is nothing to overlap with); one rank per GPU is
  // what it is for (docs/benchmarks.md).
  if (m_system->hasDeviceState() && !m_system->deviceMemoryIsHostMemory() &&
      m_comm.localSize() > gpuDeviceCount())
    m_overlap_ghosts = false;
#endif
  m_overlap_ghosts =
      launch_tuning::environmentFlag("ICEDEM_GHOST_OVERLAP", m_overlap_ghosts,
                                     "1: Interior forces while the ghost refresh travels");
  if (c.run.cuda_aware_mpi) {
    if (!m_system->hasDeviceState())
      throw std::runtime_error(
          "run.cuda_aware_mpi = true needs run.backend = \"cuda\" (the CPU backend's buffers are "
          "host memory already); set run.cuda_aware_mpi = false");
    if (!Communicator::cudaAware() && !m_system->deviceMemoryIsHostMemory())
      throw std::runtime_error(
          "run.cuda_aware_mpi = true: this MPI library does not accept CUDA device buffers "
          "(MPIX_Query_cuda_support() is not 1); set run.cuda_aware_mpi = false (ghosts are "
          "then staged through pinned host memory) or run with a CUDA-aware MPI");
  }
  const double gap = c.pile.gap >= 0.0 ? c.pile.gap : c.ice.diameter;
  const double axis_x = m_lattice.xMax() + m_model.radius + gap + m_model.pile_radius;
  const double axis_y = c.pile.y >= 0.0 ? c.pile.y : m_lattice.yCentre();
  m_pile = Pile(m_model, axis_x, axis_y);
  if (c.ice.feed) m_feed = std::make_unique<IceFeed>(m_config, m_model, m_lattice, axis_x, axis_y);
  m_sample_every = std::max<int64_t>(1, std::llround(c.output.history_interval / m_model.dt));
}

Simulation::~Simulation() = default;

double Simulation::iceSpeed(double t) const {
  const double ramp = m_config.ice.ramp_time;
  if (ramp <= 0.0 || t >= ramp) return m_config.ice.speed;
  return m_config.ice.speed * (t > 0.0 ? t / ramp : 0.0);
}

StepParams Simulation::stepParams() const {
  StepParams s = runStepParams(m_config, m_model);
  const double t = time();
  s.ice_speed = iceSpeed(t);
  s.current_speed = m_config.ice.current_speed >= 0.0 ? m_config.ice.current_speed : s.ice_speed;
  s.pile = m_system->pileState();
  return s;
}

void Simulation::restoreState(int64_t step, int64_t failures_total, int64_t failures_since_sample,
                              const std::vector<double>& pile_state,
                              const std::vector<double>& cuts) {
  m_step = step;
  m_failures_total = failures_total;
  m_failures_since_sample = failures_since_sample;
  m_pile.unpack(pile_state);
  m_system->setPileState(m_pile.state());
  if (static_cast<int>(cuts.size()) == m_comm.size() + 1) m_decomp->setCuts(cuts);
  m_restored = true;
}

void Simulation::restoreFeed(const FeedState& f) {
  if (!m_feed)
    throw std::runtime_error(
        "the checkpoint was written by a run with ice.feed = true; this case has ice.feed = "
        "false: set ice.feed = true to continue it");
  m_feed->restore(f);
  m_system->growGidSpace(m_feed->gidCount());
}

void Simulation::setup() {
  if (!m_restored) {
    // Equal-width slabs: each rank generates its own particles (no rank
    // ever holds the whole sheet).
    m_system->host().resize(0, 0);
    m_lattice.generate(m_decomp->lo(m_comm.rank()), m_decomp->hi(m_comm.rank()), m_system->host());
  }
  {
    const ParticleStore& h = m_system->host();
    int64_t slots = 0;
    for (size_t k = 0; k < h.bond_status.size(); ++k) slots += h.bond_status[k] != kBondEmpty;
    m_bonds_initial = m_comm.sumAll(slots) / 2;
  }
  m_system->setPileState(m_pile.state());
  rebuild(true);
  if (!m_restored) {
    // Forces at t = 0 (velocities zero: no history changes), then the pile:
    // its load only, and the first half of its next step.
    m_system->computeForces(stepParams());
    m_touching = m_exchange->sum(m_system->counts()).touching;
    phasePile(0.0);
  }
  if (m_opt.write_history && m_comm.isRoot()) {
    std::filesystem::create_directories(m_opt.out_dir);
    HistoryAttributes a;
    a.version = ICEDEM_VERSION;
    a.config = toTomlString(m_config);
    a.case_name = m_config.case_.name;
    a.failure_model = modelName(m_config.bond.model);
    a.rank_count = m_comm.size();
    a.pile_fixed = m_model.pile_fixed ? 1 : 0;
    a.particles = m_lattice.count();
    a.bonds = m_bonds_initial;
    a.time_step = m_model.dt;
    a.sample_interval = static_cast<double>(m_sample_every) * m_model.dt;
    a.ice_speed = m_config.ice.speed;
    a.ice_thickness = m_config.ice.thickness;
    a.ice_lattice_thickness = m_model.lattice_thickness;
    a.ice_mass_thickness = m_model.mass_thickness;
    a.ice_compressive_strength = m_config.ice.compressive_strength;
    a.pile_diameter = m_config.pile.diameter;
    a.pile_mass = m_model.pile_fixed ? 0.0 : m_config.pile.mass;
    a.pile_stiffness = m_model.pile_fixed ? 0.0 : m_config.pile.stiffness;
    a.pile_damping_ratio = m_model.pile_fixed ? 0.0 : m_config.pile.damping_ratio;
    a.pile_natural_frequency_hz = m_model.pile_natural_frequency_hz;
    const std::string path = m_opt.out_dir + "/history.h5";
    m_history = std::make_unique<HistoryWriter>(path, a, m_restored ? time() : -1.0);
    if (!m_restored) recordSample();
  }
}

void Simulation::rebuild(bool rebalance) {
  // Everything here goes through the ParticleSystem's rebuild methods, so a
  // GPU rank moves only migrants and ghost records across PCIe, never its
  // whole state.
  ScopedTimer timer(m_timers.rebuild);
  // Positions decide slabs, ghosts and cells: a runaway or non-finite one
  // must stop the run here, not index memory.
  checkGuard(false);
  if (rebalance && m_comm.size() > 1) {
    // Cost of a particle: a constant for its own work plus one per neighbour
    // (pairs dominate the step).
    const int n = m_system->nOwned();
    const int32_t* nc = m_system->neighborCounts();
    std::vector<int32_t> cost(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) cost[static_cast<size_t>(i)] = 8 + nc[i];
    m_decomp->rebalance(m_comm, m_system->ownedX(), cost.data(), n);
    m_last_rebalance = m_step;
  }
  // Endless ice (physics.md §10): the due column and the clearing, then the
  // migration places the new elements like any other.
  if (m_feed && m_feed->due()) m_feed->feed(*m_system, *m_decomp, m_comm, iceSpeed(time()));
  m_timers.migrated += m_exchange->migrate();
  // A neighbour needs every particle within the ghost width of the cut:
  // what any pair evaluation before the next rebuild can read (cutoff 2r +
  // skin covers contacts and bonds, physics.md §4).
  m_exchange->exchangeGhosts(ghostWidth());
  const int64_t over = m_system->buildNeighbors(neighborBuild());
  m_overflow_total += m_comm.sumAll(over);
  // One rank whose particles are in gid order sums the pile load on the
  // backend in that order; otherwise the pile message does (the backend's
  // pile is current either way).
  const bool on_backend = m_comm.size() == 1 && m_system->ownedInGidOrder();
  if (m_pile_on_backend && !on_backend) m_pile.setState(m_system->readPileState());
  m_pile_on_backend = on_backend;
  // Measured balance: neighbours + a constant, per rank.
  int64_t my_cost = 0;
  {
    const int n = m_system->nOwned();
    const int32_t* nc = m_system->neighborCounts();
    for (int i = 0; i < n; ++i) my_cost += 8 + nc[i];
  }
  m_imbalance = SlabDecomposition::imbalance(m_comm, static_cast<double>(my_cost));
  m_force_rebuild = false;
  ++m_timers.rebuilds;
}

NeighborBuild Simulation::neighborBuild() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Particles that would cross half the skin within this many steps get the
  // wider search of RebuildAllowance: slower ones cost a rebuild at most
  // this often, and the drifting sheet (hundreds of steps per half skin at
  // crushing speeds) never pays for the search.
  constexpr double kFastSteps = 200.0;
  NeighborBuild b{};
  b.cutoff = m_model.cutoff;
  b.contact_range = 2.0 * m_model.radius;
  b.half_skin = 0.5 * m_model.skin;
  const double fast = b.half_skin / (kFastSteps * m_model.dt);
  b.fast_speed2 = m_config.neighbor.adaptive_skin ? fast * fast : inf;
  const int me = m_comm.rank();
  b.cut_lo = me > 0 ? m_decomp->lo(me) : -inf;
  b.cut_hi = me + 1 < m_comm.size() ? m_decomp->hi(me) : inf;
  b.ghost_width = ghostWidth();
  return b;
}

// The rebuild check bound. A rebuild is due when a particle has moved more
// than its allowance a_i = sqrt(h^2 + slack2_i) (h the half skin) since the
// last build: |x - x_build|^2 - slack2 > h^2, the test every check makes.
// A check also reads the room R = min over every particle of every rank of
// a_i - |x_i - x_build| (AllowanceOverrun), the largest speed v (at least
// the driven rows' V at the interval's end) and the largest acceleration
// a = |F|max / m of the last force evaluation. With
// velocity Verlet a particle's j-th drift after the check is at most
// dt (v + j dt a') long, a' its largest acceleration meanwhile, so in k steps
// it moves at most
//   d(k) = k dt v + k (k + 1) / 2 dt^2 a'.
// Taking v and a' at most G times the values read (G = m_check_growth), the
// next check comes after the largest k with G d(k) < R (k dt v, k dt a read),
// at least 1 and at most kMaxCheckInterval. No step between checks would
// have rebuilt, so the rebuilds fall on the same steps as with a check every
// step (and results do not depend on them anyway, provided no pair comes
// within 2r unlisted: the allowances keep that).
//
// G is an assumption, not a theorem (a snapping bond can accelerate an
// element far beyond the largest acceleration before it snapped), so each
// batched check verifies the last one's bound afterwards: if every particle
// moved at most G d(k), the largest overrun grew by at most G d(k). A check
// that finds it grew more (verifyCheckBound) counts a miss, doubles G for
// the rest of the run (every rank agrees: the values are the agreed maxima)
// and says so on rank 0; a miss whose particle is already past its
// allowance was a late rebuild, said too. Near the limit (k = 1) every step
// is checked and nothing is assumed.
constexpr int64_t kMaxCheckInterval = 8;

int64_t Simulation::checkInterval(const RebuildCheck& c, double* bound) const {
  const double room = -c.overrun;
  // The driven rows move at the prescribed V(t), not by their forces: their
  // speed over the interval is at most V at its end (the ramp rises).
  const double t_end = time() + static_cast<double>(kMaxCheckInterval) * m_model.dt;
  const double vdt = std::max(std::sqrt(c.speed2), std::fabs(iceSpeed(t_end))) * m_model.dt;
  const double adt2 = std::sqrt(c.force2) / m_model.mass * m_model.dt * m_model.dt;
  *bound = 0.0;
  // Also NaN and infinite speeds or forces: every step.
  if (!(room > 0.0) || !(m_check_growth * (vdt + adt2) < room)) return 1;
  int64_t k = 1;
  for (int64_t next = 2; next <= kMaxCheckInterval; ++next) {
    const double kk = static_cast<double>(next);
    const double d = m_check_growth * (kk * vdt + 0.5 * kk * (kk + 1.0) * adt2);
    if (!(d < room)) break;
    k = next;
    *bound = d;
  }
  return k;
}

void Simulation::verifyCheckBound(const RebuildCheck& all) {
  if (!(m_check_bound > 0.0)) return;  // the last check was not batched
  const double grew = all.overrun - m_check_overrun;
  const double bound = m_check_bound;
  m_check_bound = 0.0;
  if (!(grew > bound)) return;
  ++m_timers.check_bound_misses;
  const bool late = all.overrun > 0.0;
  m_timers.late_rebuilds += late;
  if (m_comm.isRoot())
    std::fprintf(stderr,
                 "icedem: rebuild check bound missed at step %lld: the largest overrun grew "
                 "%.3g m in a batched interval, more than the bound %.3g m%s; checks now "
                 "assume speeds and accelerations grow at most %gx (was %gx)\n",
                 static_cast<long long>(m_step), grew, bound,
                 late ? " (a particle was past its allowance: this rebuild came late)" : "",
                 2.0 * m_check_growth, m_check_growth);
  m_check_growth *= 2.0;
}

void Simulation::phaseKickDrift() {
  ScopedTimer timer(m_timers.compute);
  m_system->kickDrift(stepParams(), iceSpeed(time() + 0.5 * m_model.dt));
}

bool Simulation::phaseRebuildCheck() {
  if (m_force_rebuild) return true;
  if (m_step < m_next_check) return false;
  RebuildCheck local;
  {
    ScopedTimer timer(m_timers.compute);
    local = m_system->rebuildCheck(0.5 * m_model.skin);
  }
  RebuildCheck all;
  {
    ScopedTimer timer(m_timers.comm);
    all = m_exchange->agree(local);
  }
  verifyCheckBound(all);
  const double half_skin = 0.5 * m_model.skin;
  // Written so that a NaN displacement rebuilds too, where the guard stops it.
  if (!(all.excess2 <= half_skin * half_skin)) return true;
  ++m_timers.checks;
  double bound = 0.0;
  const int64_t k = m_opt.check_rebuild_every_step ? 1 : checkInterval(all, &bound);
  m_next_check = m_step + k;
  m_check_overrun = all.overrun;
  m_check_bound = bound;  // 0 for k = 1: nothing to verify
  return false;
}

void Simulation::phaseGhostUpdateBegin() {
  ScopedTimer timer(m_timers.comm);
  m_exchange->beginGhostUpdate();
}

void Simulation::phaseForces(bool update_in_flight) {
  const StepParams sp = stepParams();
  if (!update_in_flight) {
    ScopedTimer timer(m_timers.compute);
    m_system->computeForces(sp);
    return;
  }
  {
    ScopedTimer timer(m_timers.compute);
    m_system->computeForces(sp, ForcePart::Interior);
  }
  {
    ScopedTimer timer(m_timers.comm);  // what the Interior forces did not hide
    m_exchange->finishGhostUpdate();
  }
  ScopedTimer timer(m_timers.compute);
  m_system->computeForces(sp, ForcePart::Halo);
}

void Simulation::phaseCounts() {
  ScopedTimer timer(m_timers.compute);
  m_system->tallyCounts();
}

void Simulation::phasePile(double dt_finish) {
  if (m_pile_on_backend) {
    ScopedTimer timer(m_timers.compute);
    m_system->advancePile(dt_finish, m_model.dt);
    return;
  }
  std::vector<PileContribution> mine, all;
  {
    ScopedTimer timer(m_timers.compute);
    mine = m_system->pileContributions();
  }
  {
    ScopedTimer timer(m_timers.comm);
    all = m_exchange->allgatherPile(mine);
  }
  // Summed in gid order: the same sum on any number of ranks, and every
  // rank advances its own copy of the pile to the same bits.
  ScopedTimer timer(m_timers.compute);
  PileLoad load;
  for (const PileContribution& p : all) {
    load.fx += p.fx;
    load.fy += p.fy;
    load.mz += p.mz;
  }
  m_pile.finishStep(load, dt_finish);
  m_pile.beginStep(m_model.dt);
  m_system->setPileState(m_pile.state());
}

void Simulation::phaseKick() {
  ScopedTimer timer(m_timers.compute);
  m_system->kick(stepParams());
}

void Simulation::phaseSample() {
  collectCounts();
  checkGuard(true);
  if (m_history) {
    ScopedTimer timer(m_timers.io);
    recordSample();
  } else {
    m_failures_since_sample = 0;
  }
}

void Simulation::step() {
  phaseKickDrift();
  ++m_step;
  if (m_feed) {
    // Endless ice: the feed drifts with the boundary rows (V at mid-step);
    // a due column rebuilds.
    ScopedTimer timer(m_timers.compute);
    const double t_old = static_cast<double>(m_step - 1) * m_model.dt;
    m_feed->advance(m_model.dt * iceSpeed(t_old + 0.5 * m_model.dt));
    if (m_feed->due()) m_force_rebuild = true;
  }
  const bool rebuilding = phaseRebuildCheck();
  // Between rebuilds the ghosts are refreshed; with several ranks the
  // Interior forces (particles that read no ghost) are computed while the
  // records travel, the Halo forces once they are in.
  const bool refresh = !rebuilding && m_comm.size() > 1;
  if (rebuilding) {
    const bool rebalance = m_config.neighbor.rebalance_interval > 0 &&
                           m_step - m_last_rebalance >= m_config.neighbor.rebalance_interval;
    rebuild(rebalance);
    m_next_check = m_step + 1;
    m_check_bound = 0.0;  // a new build: overruns start again
  } else if (refresh) {
    phaseGhostUpdateBegin();
    if (!m_overlap_ghosts) {
      ScopedTimer timer(m_timers.comm);
      m_exchange->finishGhostUpdate();
    }
  }
  phaseForces(refresh && m_overlap_ghosts);
  phaseCounts();
  phasePile(m_model.dt);
  phaseKick();
  if (m_step % m_sample_every == 0) phaseSample();
}

void Simulation::collectCounts() {
  StepCounts local;
  {
    ScopedTimer timer(m_timers.compute);
    local = m_system->takeCounts();
  }
  StepCounts sums;
  {
    ScopedTimer timer(m_timers.comm);
    sums = m_exchange->sum(local);
  }
  if (sums.missing > 0) {
    std::ostringstream os;
    os << "by step " << m_step << ": intact bonds found no partner on their rank " << sums.missing
       << " times since the last history sample (a particle moved further than the ghost width "
          "between rebuilds); increase neighbor.skin";
    throw CollectiveError(os.str());
  }
  m_failures_total += sums.failures;
  m_failures_since_sample += sums.failures;
  m_failures_shear_total += sums.failures_shear;
  m_failures_instant_total += sums.failures_instant;
  m_overflow_total += sums.overflow;
  m_touching = sums.touching;
}

void Simulation::syncPile() const {
  if (m_pile_on_backend) m_pile.setState(m_system->readPileState());
}

void Simulation::checkGuard(bool timed) {
  // max(factor x drift speed, floor): model_parameters.cpp says why.
  const double limit = m_model.guard_speed_limit;
  double mine = 0.0, worst2 = 0.0;
  {
    ScopedTimer timer(timed ? &m_timers.compute : nullptr);
    mine = m_system->maxSpeedSq();
  }
  {
    ScopedTimer timer(timed ? &m_timers.comm : nullptr);
    worst2 = m_comm.maxAll(mine);
  }
  m_max_speed = std::sqrt(worst2);  // every rank the same: a max reduction is exact
  if (worst2 <= limit * limit) return;
  // Rare: find the element on the rank that holds it, for the message.
  m_system->syncToHost();
  const ParticleStore& h = m_system->host();
  int64_t gid = -1;
  for (int i = 0; i < h.nOwned(); ++i) {
    const size_t k = static_cast<size_t>(i);
    const double v2 = h.vx[k] * h.vx[k] + h.vy[k] * h.vy[k] + h.vz[k] * h.vz[k];
    if (!(v2 < worst2)) {  // the maximum, or a NaN
      gid = h.gid[k];
      break;
    }
  }
  gid = m_comm.maxAll(gid);
  std::ostringstream os;
  os << "step " << m_step << " (t = " << time() << " s): element " << gid;
  if (std::isfinite(worst2))
    os << " moves at " << std::sqrt(worst2)
       << " m/s, above max(run.max_speed_factor x ice.speed (at least 0.01 m/s), "
          "run.max_speed_floor "
       << m_model.guard_speed_floor << " m/s) = " << limit << " m/s";
  else
    os << " has a non-finite velocity";
  os << ": the integration is unstable. Reduce time.dt or time.stability_safety (icedem info "
        "prints the bound), or check the stiffness and damping inputs; the history holds every "
        "sample up to here";
  throw CollectiveError(os.str());
}

HistorySample Simulation::sample() const {
  syncPile();
  HistorySample s;
  s.time = time();
  const PileLoad& l = m_pile.load();
  s.force_x = l.fx;
  s.force_y = l.fy;
  s.moment_z = l.mz;
  s.pile_x = m_pile.x().q;
  s.pile_vx = m_pile.x().v;
  s.pile_y = m_pile.y().q;
  s.pile_vy = m_pile.y().v;
  s.pile_rotation = m_pile.rotation().q;
  s.pile_omega = m_pile.rotation().v;
  s.ice_speed = iceSpeed(s.time);
  s.relative_velocity = s.ice_speed - s.pile_vx;
  s.bond_failures = m_failures_since_sample;
  s.bond_failures_total = m_failures_total;
  s.bond_failures_shear_total = m_failures_shear_total;
  s.bond_failures_instant_total = m_failures_instant_total;
  s.pile_contacts = m_touching;
  s.particles = particleCount();
  s.max_element_speed = m_max_speed;  // phaseSample checked the guard just before
  if (m_feed) {
    s.particles_fed_total = m_feed->state().fed;
    s.particles_removed_total = m_feed->state().removed;
    s.removed_mass_total = static_cast<double>(m_feed->state().removed) * m_model.mass;
  }
  return s;
}

void Simulation::recordSample() {
  if (m_history) m_history->append(sample());
  m_failures_since_sample = 0;
}

void Simulation::progressLine(double wall_start, int64_t step_start) {
  if (!m_comm.isRoot()) return;
  syncPile();
  const double wall = Communicator::wtime() - wall_start;
  const int64_t done = m_step - step_start;
  const double sps = wall > 0 ? static_cast<double>(done) / wall : 0.0;
  const double t_end = static_cast<double>(m_model.steps) * m_model.dt;
  const double eta = sps > 0 ? static_cast<double>(m_model.steps - m_step) / sps : -1.0;
  std::printf(
      "t = %.4f / %.4f s (%5.1f%%) | %.0f steps/s | %.3g particle-steps/s | ETA %s | bonds "
      "broken %lld | Fx %.4g kN | contacts %lld | imbalance %.3f\n",
      time(), t_end, 100.0 * time() / t_end, sps, sps * static_cast<double>(particleCount()),
      formatDuration(eta).c_str(), static_cast<long long>(m_failures_total),
      m_pile.load().fx / 1000.0, static_cast<long long>(m_touching), m_imbalance);
  std::fflush(stdout);
}

void Simulation::run() {
  const double wall_start = Communicator::wtime();
  const int64_t step_start = m_step;
  double next_progress = wall_start + m_config.output.progress_seconds;
  bool stop = false;
  while (m_step < m_model.steps && !stop) {
    step();
    for (auto& h : m_hooks)
      if (!h(*this)) stop = true;
    if (m_opt.progress && m_comm.isRoot() && Communicator::wtime() >= next_progress) {
      progressLine(wall_start, step_start);
      next_progress = Communicator::wtime() + m_config.output.progress_seconds;
    }
  }
  // The tallies since the last sample (the summary and the overflow
  // warning below read them).
  collectCounts();
  if (m_history) m_history->flush();
  if (m_opt.progress) {
    progressLine(wall_start, step_start);
    if (m_comm.isRoot())
      std::printf(
          "rank 0 wall time: compute %.2f s, communication %.2f s, %lld neighbour rebuilds %.2f s, "
          "output %.2f s\n",
          m_timers.compute, m_timers.comm, static_cast<long long>(m_timers.rebuilds),
          m_timers.rebuild, m_timers.io);
    if (m_comm.isRoot())
      std::printf("rebuild checks: %lld without a rebuild, %lld bound misses (%lld late)\n",
                  static_cast<long long>(m_timers.checks),
                  static_cast<long long>(m_timers.check_bound_misses),
                  static_cast<long long>(m_timers.late_rebuilds));
  }
  if (m_comm.isRoot() && m_overflow_total > 0)
    std::printf("warning: %lld contact or neighbour entries exceeded their slots during the run\n",
                static_cast<long long>(m_overflow_total));
}

std::unique_ptr<ParticleSystem> makeParticleSystem(const Config& c, int64_t global_count,
                                                   const Communicator& comm) {
  if (c.run.backend == BackendKind::Cuda) {
#ifdef ICEDEM_HAVE_CUDA
    // One GPU per node-local rank (ranks beyond the GPU count share them).
    return makeParticleSystemGPU(global_count, comm.localRank());
#else
    (void)comm;
    throw std::runtime_error(
        "run.backend = cuda: this build has no CUDA backend; rebuild with -DICEDEM_CUDA=ON or set "
        "run.backend = \"cpu\"");
#endif
  }
  return std::make_unique<ParticleSystem>(global_count);
}

}  // namespace icedem
