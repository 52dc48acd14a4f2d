#pragma once
/// \file simulation.hpp
/// One run: the ice sheet of one rank's slab, the pile, the communication
/// objects and the step loop of design.md:
///   kick (half) -> drift -> [rebuild due? migrate; ghosts; cells] or update
///   ghosts -> forces -> pile load to its owner -> advance pile -> broadcast
///   -> kick (half) -> history / snapshot / checkpoint when due.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/comm/halo_exchange.hpp"
#include "icedem/comm/slab_decomposition.hpp"
#include "icedem/config.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/ice_feed.hpp"
#include "icedem/io/history_writer.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_system.hpp"
#include "icedem/pile.hpp"

namespace icedem {

struct RunOptions {
  std::string out_dir = "out";
  bool write_history = true;
  bool progress = true;
};

/// An error every rank detected the same way at the same step (the run-time
/// guard, a lost bond partner): each rank throws it, so `main` prints one
/// line on rank 0 and returns exit code 1 without aborting MPI, and the
/// history keeps every row written up to it.
class CollectiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Wall-clock split of the step loop [s], for benchmarks.
struct StepTimers {
  double compute = 0, comm = 0, rebuild = 0, io = 0;
  int64_t rebuilds = 0, migrated = 0;
};

class Simulation {
 public:
  Simulation(const Config& c, const Communicator& comm, RunOptions opt = {});
  ~Simulation();

  /// Builds the sheet (or takes state already loaded), the first ghosts and
  /// neighbour lists, and the forces at t = 0.
  void setup();
  /// Steps to the end time, with history, progress and the hooks.
  void run();
  void step();

  const Config& config() const { return m_config; }
  const ModelParameters& model() const { return m_model; }
  const HcpLattice& lattice() const { return m_lattice; }
  ParticleSystem& particles() { return *m_system; }
  Pile& pile() { return m_pile; }
  const Communicator& comm() const { return m_comm; }
  SlabDecomposition& decomposition() { return *m_decomp; }
  double time() const { return static_cast<double>(m_step) * m_model.dt; }
  int64_t stepIndex() const { return m_step; }
  int64_t failuresTotal() const { return m_failures_total; }
  int64_t bondsInitial() const { return m_bonds_initial; }
  const StepTimers& timers() const { return m_timers; }
  /// Busiest rank's cost over the mean, measured at the last rebuild.
  double imbalance() const { return m_imbalance; }
  HistorySample sample() const;
  /// Endless ice (ice.feed; null without it).
  IceFeed* feed() { return m_feed.get(); }
  /// Elements in the domain now (the lattice's count without feed).
  int64_t particleCount() const { return m_feed ? m_feed->state().particles : m_lattice.count(); }

  /// Far-field ice speed V(t) with its linear ramp [m/s] (physics.md §7).
  double iceSpeed(double t) const;

  /// For restart: replace the state before setup() (owned particles of this
  /// rank in any layout; setup migrates them to their slabs).
  void restoreState(int64_t step, int64_t failures_total, int64_t failures_since_sample,
                    const std::vector<double>& pile_state, const std::vector<double>& cuts);
  int64_t failuresSinceSample() const { return m_failures_since_sample; }
  /// Failures by cause since the start (physics.md §5): shear-dominated and
  /// instant (no softening step); tension-dominated = total - shear.
  int64_t failuresShearTotal() const { return m_failures_shear_total; }
  int64_t failuresInstantTotal() const { return m_failures_instant_total; }
  /// For restart, after restoreState: the failure totals by cause.
  void restoreFailureCauses(int64_t shear_total, int64_t instant_total) {
    m_failures_shear_total = shear_total;
    m_failures_instant_total = instant_total;
  }

  /// For restart, after restoreState: the feed's state (ice.feed). Throws
  /// std::runtime_error when the case has no feed.
  void restoreFeed(const FeedState& f);

  /// Called after every step (checkpoints, snapshots, signals); return false to stop.
  using StepHook = std::function<bool(Simulation&)>;
  void addHook(StepHook h) { m_hooks.push_back(std::move(h)); }
  /// Forces a neighbour rebuild (with migration) at the next step.
  void requestRebuild() { m_force_rebuild = true; }
  /// Writes the buffered history rows to disk (rank 0; before a checkpoint,
  /// so a restart finds every sample up to the checkpoint's time).
  void flushHistory() {
    if (m_history) m_history->flush();
  }
  /// The history writer (rank 0; null elsewhere and without a history).
  const HistoryWriter* history() const { return m_history.get(); }
  /// Adds wall time spent in output hooks (checkpoints, snapshots) to timers().io [s].
  void addIoTime(double seconds) { m_timers.io += seconds; }

 private:
  void rebuild(bool rebalance);
  void migrate();
  /// The neighbour build's parameters at the current cuts.
  NeighborBuild neighborBuild() const;
  /// Ghosts sent to a neighbour rank: particles within this of the cut, what
  /// any pair evaluation before the next rebuild can read [m].
  double ghostWidth() const { return m_model.cutoff; }
  void exchangeGhosts();
  /// The per-step ghost refresh between rebuilds, in two halves: start packs
  /// the records of m_ghost_left/right and posts the exchange, finish waits
  /// for it and unpacks. Between them the Interior forces are computed.
  void startGhostRefresh();
  void finishGhostRefresh();
  StepParams stepParams() const;
  /// Gathers the pile load and this step's counts to the pile's owner, which
  /// advances the pile and broadcasts its state with the summed counts.
  StepCounts reducePileLoad(const StepCounts& local);
  /// The run-time guard (physics.md §2): throws CollectiveError on every
  /// rank when an owned element is faster than run.max_speed_factor x
  /// ice.speed or its velocity is not finite.
  void checkGuard();
  void recordSample();
  void progressLine(double wall_start, int64_t step_start);

  Config m_config;
  ModelParameters m_model;
  Communicator m_comm;
  RunOptions m_opt;
  HcpLattice m_lattice;
  std::unique_ptr<SlabDecomposition> m_decomp;
  std::unique_ptr<ParticleSystem> m_system;
  Pile m_pile;
  std::unique_ptr<HistoryWriter> m_history;
  std::unique_ptr<IceFeed> m_feed;
  std::vector<StepHook> m_hooks;

  int64_t m_step = 0;
  int64_t m_failures_total = 0;
  int64_t m_failures_since_sample = 0;
  int64_t m_failures_shear_total = 0;
  int64_t m_failures_instant_total = 0;
  int64_t m_touching = 0;
  int64_t m_overflow_total = 0;
  int64_t m_bonds_initial = 0;
  int64_t m_last_rebalance = 0;
  int64_t m_sample_every = 1;
  bool m_force_rebuild = false;
  bool m_restored = false;
  double m_imbalance = 1.0;
  std::vector<int32_t> m_ghost_left, m_ghost_right;  ///< owned indices sent as ghosts
  int m_ghosts_from_left = 0;
  /// A rebuild's ghost records to and from the left and right neighbours,
  /// kept between rebuilds so they allocate only when the counts grow.
  std::vector<double> m_ghost_to_l, m_ghost_to_r, m_ghost_from_l, m_ghost_from_r;
  std::unique_ptr<HaloExchange> m_halo;  ///< the per-step refresh in flight
  /// Interior forces while the refresh travels; off where ranks share a
  /// GPU. ICEDEM_GHOST_OVERLAP=0 or 1 decides (measurements; the results
  /// are the same bit for bit either way).
  bool m_overlap_ghosts = true;
  StepTimers m_timers;
};

/// Chooses the backend of the configuration (CPU, or CUDA where built).
std::unique_ptr<ParticleSystem> makeParticleSystem(const Config& c, int64_t global_count,
                                                   const Communicator& comm);

}  // namespace icedem
