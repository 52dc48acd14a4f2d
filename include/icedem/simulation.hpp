#pragma once
/// \file simulation.hpp
/// One run: the ice sheet of one rank's slab, the pile, the communication
/// object and the step loop of design.md, as named phases (step()):
///   kick (half) + drift -> rebuild check (when due) -> rebuild (migrate,
///   ghosts, cells) or ghost update -> forces -> counts -> pile -> kick (half)
///   -> samples (counts, guard, history) -> hooks (snapshot, checkpoint).
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/comm/slab_communicator.hpp"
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
  /// Tests: the rebuild check at every step (the reference the batched
  /// checks are compared with); results are the same either way.
  bool check_rebuild_every_step = false;
};

/// An error every rank detected the same way at the same step (the run-time
/// guard, a lost bond partner): each rank throws it, so `main` prints one
/// line on rank 0 and returns exit code 1 without aborting MPI, and the
/// history keeps every row written up to it.
class CollectiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Wall-clock split of the step loop [s], for benchmarks: each phase of the
/// step adds to one (ScopedTimer). `comm` is time in messages between ranks
/// only; on a GPU the waits for the device fall in the phase that reads a
/// result back (compute), so one rank shows no communication.
struct StepTimers {
  double compute = 0, comm = 0, rebuild = 0, io = 0;
  int64_t rebuilds = 0, migrated = 0;
  int64_t checks = 0;  ///< rebuild checks that found no rebuild due (the others are rebuilds)
  /// Batched rebuild checks whose bound a later check found exceeded
  /// (Simulation::verifyCheckBound), and those of them that were late.
  int64_t check_bound_misses = 0, late_rebuilds = 0;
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
  /// The pile (a copy brought up to date from the backend where a rank
  /// advances it there; changes to it do not reach the backend).
  const Pile& pile() const {
    syncPile();
    return m_pile;
  }
  const Communicator& comm() const { return m_comm; }
  SlabDecomposition& decomposition() { return *m_decomp; }
  double time() const { return static_cast<double>(m_step) * m_model.dt; }
  int64_t stepIndex() const { return m_step; }
  int64_t failuresTotal() const { return m_failures_total; }
  int64_t bondsInitial() const { return m_bonds_initial; }
  const StepTimers& timers() const { return m_timers; }
  /// The step at which the next rebuild check looks (the batched checks).
  int64_t nextCheckStep() const { return m_next_check; }
  /// Busiest rank's cost over the mean, measured at the last rebuild.
  double imbalance() const { return m_imbalance; }
  /// The history row of now; the counts in it are those of the last
  /// history sample (or collectCounts).
  HistorySample sample() const;
  /// Reads the backend's count tallies and sums them over the ranks
  /// (collective): the failure totals, the pile contacts and the overflow
  /// total are current afterwards. Done at every history sample, at the end
  /// of run() and before a checkpoint. Throws CollectiveError on every rank
  /// when an intact bond lost its partner since the last collection.
  void collectCounts();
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
  // The phases of step(), in order.
  void phaseKickDrift();
  /// True when the lists must be rebuilt; before the step of the next check
  /// (m_next_check) false without looking.
  bool phaseRebuildCheck();
  void phaseGhostUpdateBegin();
  /// The forces; with a ghost update in flight, the Interior part first,
  /// then its finish, then the Halo part.
  void phaseForces(bool update_in_flight);
  void phaseCounts();
  /// The pile's load and its step (dt_finish: its second half kick, 0 at
  /// t = 0): on the backend for one rank whose particles are in gid order,
  /// else from the pile message.
  void phasePile(double dt_finish);
  void phaseKick();
  void phaseSample();

  void rebuild(bool rebalance);
  /// The neighbour build's parameters at the current cuts.
  NeighborBuild neighborBuild() const;
  /// Ghosts sent to a neighbour rank: particles within this of the cut, what
  /// any pair evaluation before the next rebuild can read [m].
  double ghostWidth() const { return m_model.cutoff; }
  /// Steps from a rebuild check to the next one (rebuild check bound in
  /// simulation.cpp): 1 (every step) up to kMaxCheckInterval; *bound gets
  /// the largest motion it allows meanwhile (0 for 1 step).
  int64_t checkInterval(const RebuildCheck& c, double* bound) const;
  /// Verifies the last batched check's bound against this check's overrun;
  /// on a miss counts it, doubles m_check_growth and says so.
  void verifyCheckBound(const RebuildCheck& all);
  StepParams stepParams() const;
  /// The run-time guard (physics.md §2.1): throws CollectiveError on every
  /// rank when an owned element is faster than the model's guard_speed_limit
  /// or its velocity is not finite; keeps the fastest speed for the history.
  /// `timed`: adds to the timers.
  void checkGuard(bool timed);
  /// Brings m_pile up to date from the backend where the backend advances it.
  void syncPile() const;
  void recordSample();
  void progressLine(double wall_start, int64_t step_start);

  Config m_config;
  ModelParameters m_model;
  Communicator m_comm;
  RunOptions m_opt;
  HcpLattice m_lattice;
  std::unique_ptr<SlabDecomposition> m_decomp;
  std::unique_ptr<ParticleSystem> m_system;
  mutable Pile m_pile;  ///< current unless m_pile_on_backend (then after syncPile)
  std::unique_ptr<SlabCommunicator> m_exchange;
  std::unique_ptr<HistoryWriter> m_history;
  std::unique_ptr<IceFeed> m_feed;
  std::vector<StepHook> m_hooks;

  int64_t m_step = 0;
  int64_t m_failures_total = 0;
  int64_t m_failures_since_sample = 0;
  int64_t m_failures_shear_total = 0;
  int64_t m_failures_instant_total = 0;
  int64_t m_touching = 0;
  double m_max_speed = 0.0;  ///< the fastest element at the last guard check [m/s]
  int64_t m_overflow_total = 0;
  int64_t m_bonds_initial = 0;
  int64_t m_last_rebalance = 0;
  int64_t m_sample_every = 1;
  bool m_force_rebuild = false;
  bool m_restored = false;
  double m_imbalance = 1.0;
  /// The backend advances the pile (one rank, owned particles in gid order).
  bool m_pile_on_backend = false;
  int64_t m_next_check = 0;      ///< step of the next rebuild check
  double m_check_growth = 2.0;   ///< G of the rebuild check bound
  double m_check_overrun = 0.0;  ///< the agreed overrun at the last check
  double m_check_bound = 0.0;    ///< the motion the last check allowed (0: not batched)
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
