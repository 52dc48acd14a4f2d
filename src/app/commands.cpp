#include "icedem/app/commands.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "icedem/config.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/history_writer.hpp"
#include "icedem/io/run_folder.hpp"
#include "icedem/io/snapshot.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_store.hpp"
#include "icedem/simulation.hpp"

namespace icedem {

namespace {

Config loadCase(const CommandOptions& o) {
  std::vector<std::string> ov = o.overrides;
  if (o.end_time >= 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << "time.end_time=" << o.end_time;
    ov.push_back(os.str());
  }
  if (!o.backend.empty()) ov.push_back("run.backend=" + o.backend);
  return loadConfig(o.case_path, ov);
}

/// physics.md §7: the sheet must outlast the run, L >= V t_end + 2 Dp.
std::string lengthWarning(const Config& c) {
  const double need = c.ice.speed * c.time.end_time + 2.0 * c.pile.diameter;
  if (c.ice.length >= need) return "";
  std::ostringstream os;
  os << "warning: ice.length = " << c.ice.length << " m is shorter than V t_end + 2 Dp = " << need
     << " m: the sheet's x- boundary rows reach the pile before the end of the run";
  return os.str();
}

/// Bytes of state and work arrays per particle (owned), for the estimate.
double bytesPerParticle() {
  return kParticleRecordWords * 8.0 + kMaxBonds * 4.0 + kMaxNeighbors * 4.0 + 4 + 10 * 8.0 +
         4 * 4.0;
}

// ---------------------------------------------------------------------------
// Checkpoints, snapshots and the stop signals of a run.

/// Set by SIGTERM / SIGUSR1 (what SLURM sends before a job's time ends).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int sig) { g_stop_signal = sig; }

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGUSR1, &sa, nullptr);
}

/// The output hook of a run: snapshots when due, checkpoints every
/// output.checkpoint_steps steps and every output.checkpoint_minutes of wall
/// time, and on SIGTERM / SIGUSR1 a checkpoint and a clean stop. Decisions
/// that depend on one rank (a signal, the wall clock) are agreed by an
/// allreduce every kAgreeEvery steps, so every rank takes the same branch.
class OutputControl {
 public:
  static constexpr int64_t kAgreeEvery = 10;

  OutputControl(Simulation& sim, const std::string& out_dir, bool quiet)
      : m_comm(sim.comm()), m_quiet(quiet), m_wall_start(Communicator::wtime()) {
    const OutputConfig& oc = sim.config().output;
    m_ckpt_steps = oc.checkpoint_steps;
    m_ckpt_seconds = oc.checkpoint_minutes * 60.0;
    // Always a writer: a signal must be able to leave a checkpoint.
    m_ckpt = std::make_unique<CheckpointWriter>(out_dir + "/checkpoints", oc.checkpoint_keep,
                                                m_comm, sim.stepIndex());
    if (m_ckpt->removedLater() > 0 && m_comm.isRoot())
      std::printf(
          "removed %lld checkpoints later than step %lld from %s/checkpoints (the run they "
          "continued is replaced by this one)\n",
          static_cast<long long>(m_ckpt->removedLater()), static_cast<long long>(sim.stepIndex()),
          out_dir.c_str());
    if (oc.snapshot_interval > 0.0) m_snap = std::make_unique<SnapshotWriter>(out_dir, sim);
  }

  /// Before the first step of a fresh run: the snapshot at t = 0 (a restart
  /// has the snapshot of its step already, and no fresh per-step outputs).
  void start(Simulation& sim, bool fresh) {
    if (m_snap && fresh && sim.stepIndex() == 0) snapshot(sim);
  }

  /// The step hook: false stops the run.
  bool afterStep(Simulation& sim) {
    const int64_t step = sim.stepIndex();
    if (m_snap && m_snap->due(sim)) snapshot(sim);
    bool due = m_ckpt_steps > 0 && step % m_ckpt_steps == 0;
    bool stop = false;
    if (due || step % kAgreeEvery == 0) {
      std::vector<double> v = {g_stop_signal != 0 ? 1.0 : 0.0,
                               Communicator::wtime() - m_wall_start};
      m_comm.maxAll(v);
      stop = v[0] > 0.0;
      if (m_ckpt_seconds > 0.0 && v[1] - m_wall_last >= m_ckpt_seconds) due = true;
    }
    if (due || stop) checkpoint(sim);
    if (stop) {
      m_stopped = true;
      if (m_comm.isRoot())
        std::printf(
            "stopping on a signal at step %lld (t = %.6g s) after the checkpoint; exit code 3\n",
            static_cast<long long>(step), sim.time());
      std::fflush(stdout);
      return false;
    }
    return true;
  }

  /// After the run: a last checkpoint at the end, if the case writes any.
  void finish(Simulation& sim) {
    if (!m_stopped && (m_ckpt_steps > 0 || m_ckpt_seconds > 0.0) &&
        sim.stepIndex() >= sim.model().steps)
      checkpoint(sim);
    if (!m_quiet && m_comm.isRoot() && (m_ckpt->written() > 0 || (m_snap && m_snap->written() > 0)))
      std::printf("output: %lld checkpoints (%.2f s), %lld snapshots (%.2f s)\n",
                  static_cast<long long>(m_ckpt->written()), m_ckpt->seconds(),
                  static_cast<long long>(m_snap ? m_snap->written() : 0),
                  m_snap ? m_snap->seconds() : 0.0);
  }

  bool stoppedBySignal() const { return m_stopped; }

 private:
  void snapshot(Simulation& sim) {
    const double t0 = Communicator::wtime();
    m_snap->write(sim);
    sim.addIoTime(Communicator::wtime() - t0);
  }

  void checkpoint(Simulation& sim) {
    if (m_ckpt->lastStep() == sim.stepIndex()) return;
    const std::string path = m_ckpt->write(sim);
    sim.addIoTime(m_ckpt->lastSeconds());
    // The next interval starts after this write, on every rank alike.
    m_wall_last = m_comm.maxAll(Communicator::wtime() - m_wall_start);
    if (!m_quiet && m_comm.isRoot())
      std::printf("checkpoint %s (%.3g MB, %.3f s)\n", path.c_str(), m_ckpt->lastBytes() / 1e6,
                  m_ckpt->lastSeconds());
    std::fflush(stdout);
  }

  Communicator m_comm;
  bool m_quiet;
  double m_wall_start, m_wall_last = 0.0;  ///< [s]; m_wall_last agreed over the ranks
  int64_t m_ckpt_steps = 0;
  double m_ckpt_seconds = 0.0;
  bool m_stopped = false;
  std::unique_ptr<CheckpointWriter> m_ckpt;
  std::unique_ptr<SnapshotWriter> m_snap;
};

/// The run folder a checkpoint belongs to: OUT of OUT/checkpoints/ckpt_X.h5.
std::string runFolderOf(const std::string& ckpt) {
  const std::filesystem::path dir = std::filesystem::path(ckpt).parent_path();
  if (dir.filename() == "checkpoints")
    return dir.parent_path().empty() ? "." : dir.parent_path().string();
  return "";
}

/// Rank 0 decided about `out_dir`: every rank gets the verdict and throws
/// alike, a refusal (bad input, exit code 2) or an error.
void shareVerdict(std::string refusal, std::string err, const std::string& out_dir,
                  const Communicator& comm) {
  comm.broadcast(refusal, 0);
  comm.broadcast(err, 0);
  if (!refusal.empty()) throw ConfigError("--out", out_dir, refusal);
  if (!err.empty()) throw std::runtime_error(err);
}

/// Why continuing checkpoint `info` into `out_dir`, whose history is
/// `target`, would join two runs in one history; empty when it would not.
/// Only a folder other than the checkpoint's own run folder can hold another
/// run's history (a restart in place continues its own).
std::string foreignHistory(const std::string& out_dir, const std::filesystem::path& target,
                           const CheckpointInfo& info) {
  namespace fs = std::filesystem;
  const std::string run = runFolderOf(info.path);
  std::error_code ec;
  if (!run.empty() && fs::equivalent(run, out_dir, ec)) return std::string();
  const std::string stored = storedHistoryConfig(target.string());
  if (stored.empty()) return std::string();  // an empty history, or none we can read
  uint64_t theirs = 0;
  try {
    theirs = configHash(parseConfig(stored, {}, target.string()));
  } catch (const ConfigError&) {
    return std::string();  // a history of another icedem version: no verdict
  }
  if (theirs == info.config_hash) return std::string();
  return "holds the history of another run (configuration hash " + hashHex(theirs) +
         ", the checkpoint's " + hashHex(info.config_hash) +
         "): continuing it there would join two runs in one history; choose another --out "
         "(the checkpoint's own history is copied there)";
}

/// A restart continues OUT/history.h5. Into a folder without one, it takes a
/// copy of the checkpoint's run history (or starts an empty one). A history
/// of another run is refused (foreignHistory).
void prepareHistory(const std::string& out_dir, const CheckpointInfo& info,
                    const Communicator& comm) {
  namespace fs = std::filesystem;
  std::string err, refusal;
  if (comm.isRoot()) {
    try {
      fs::create_directories(out_dir);
      const fs::path target = fs::path(out_dir) / "history.h5";
      if (fs::exists(target)) {
        refusal = foreignHistory(out_dir, target, info);
      } else {
        const std::string run = runFolderOf(info.path);
        const fs::path source = run.empty() ? fs::path() : fs::path(run) / "history.h5";
        if (!source.empty() && fs::exists(source))
          fs::copy_file(source, target);
        else
          HistoryWriter empty(target.string(), HistoryAttributes{});
      }
    } catch (const std::exception& e) {
      err =
          std::string("cannot prepare the history of the restart in ") + out_dir + ": " + e.what();
    }
  }
  shareVerdict(refusal, err, out_dir, comm);
}

/// A fresh run takes `out_dir` only when it holds no run's results, or
/// replaces them when `overwrite` (rank 0 looks, every rank gets the verdict).
void claimRunFolder(const std::string& out_dir, bool overwrite, const Communicator& comm) {
  std::string refusal, err;
  if (comm.isRoot()) {
    try {
      const RunFolderContents c = inspectRunFolder(out_dir);
      if (!c.empty() && !overwrite)
        refusal = occupiedRunFolderMessage(out_dir, c);
      else if (!c.empty())
        clearRunFolder(out_dir);
    } catch (const std::exception& e) {
      err = std::string("cannot clear the results of the earlier run in ") + out_dir + ": " +
            e.what();
    }
  }
  shareVerdict(refusal, err, out_dir, comm);
}

/// Resolves a checkpoint argument (file or run folder) on rank 0, for all.
std::string resolveOnRoot(const std::string& arg, const Communicator& comm) {
  std::string path, err;
  if (comm.isRoot()) {
    try {
      path = resolveCheckpointPath(arg);
    } catch (const CheckpointError& e) {
      err = e.what();
    }
  }
  comm.broadcast(err, 0);
  if (!err.empty()) throw CheckpointError(err);
  comm.broadcast(path, 0);
  return path;
}

/// Runs case `c` into `out_dir`, from the start or from checkpoint `info`.
int runCase(const Config& c, const CommandOptions& o, const std::string& out_dir,
            const CheckpointInfo* info, const Communicator& comm) {
  if (!info) claimRunFolder(out_dir, o.overwrite, comm);
  const std::string warn = lengthWarning(c);
  if (!warn.empty() && comm.isRoot()) std::printf("%s\n", warn.c_str());
  RunOptions ro;
  ro.out_dir = out_dir;
  ro.progress = !o.quiet;
  Simulation sim(c, comm, ro);
  double read_seconds = 0.0;
  if (info) {
    checkCheckpointFits(*info, c, sim.lattice().count(), o.force);
    const uint64_t mine = configHash(c);
    if (mine != info->config_hash && comm.isRoot())
      std::printf(
          "warning: --force: continuing %s (configuration hash %s) with this case (hash %s)\n",
          info->path.c_str(), hashHex(info->config_hash).c_str(), hashHex(mine).c_str());
    prepareHistory(out_dir, *info, comm);
    comm.barrier();
    const double t0 = Communicator::wtime();
    restoreCheckpoint(sim, *info);
    read_seconds = comm.maxAll(Communicator::wtime() - t0);
  }
  installStopHandlers();
  sim.setup();
  if (comm.isRoot() && !o.quiet) {
    std::printf("icedem %s: %lld particles, %lld bonds, %d ranks, dt = %.4g s, %lld steps\n",
                ICEDEM_VERSION, static_cast<long long>(sim.lattice().count()),
                static_cast<long long>(sim.bondsInitial()), comm.size(), sim.model().dt,
                static_cast<long long>(sim.model().steps));
    if (info)
      std::printf(
          "restarted from %s at step %lld (t = %.6g s), written on %lld ranks, read in %.3f s\n",
          info->path.c_str(), static_cast<long long>(info->step), info->time,
          static_cast<long long>(info->rank_count), read_seconds);
  }
  OutputControl control(sim, out_dir, o.quiet);
  control.start(sim, info == nullptr);
  sim.addHook([&control](Simulation& s) { return control.afterStep(s); });
  sim.run();
  control.finish(sim);
  // Summed over ranks (every rank takes part): the MPI equality tests check
  // that the runs they compare moved particles between slabs.
  const int64_t migrated = comm.sumAll(sim.timers().migrated);
  if (comm.isRoot() && !o.quiet)
    std::printf("%lld particle migrations between ranks\n", static_cast<long long>(migrated));
  return control.stoppedBySignal() ? 3 : 0;
}

}  // namespace

int commandInfo(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  const ModelParameters m = deriveModel(c);
  const HcpLattice lat(c, m);
  int64_t bonds = 0, boundary = 0;
  lat.countAll(bonds, boundary);
  if (!comm.isRoot()) return 0;
  const double mem = bytesPerParticle() * static_cast<double>(lat.count()) +
                     4.0 * static_cast<double>(lat.count());  // + gid map
  const std::string warn = lengthWarning(c);
  if (o.json) {
    std::printf(
        "{\n  \"case\": \"%s\",\n  \"particles\": %lld,\n  \"bonds\": %lld,\n  "
        "\"boundary_particles\": "
        "%lld,\n  \"lattice\": [%d, %d, %d],\n  \"layers\": %d,\n  \"dt\": %.10g,\n  \"dt_eq4\": "
        "%.10g,\n  \"dt_stable\": %.10g,\n  \"steps\": %lld,\n  \"end_time\": %.10g,\n  "
        "\"natural_frequency_hz\": %.10g,\n  \"pile_fixed\": %s,\n  \"memory_bytes\": %.0f,\n  "
        "\"failure_model\": \"%s\",\n  \"warning\": \"%s\",\n  \"dt_critical\": %.10g,\n  "
        "\"dt_undamped\": %.10g,\n  \"dt_gershgorin\": %.10g,\n  \"stability_safety\": %.10g,\n  "
        "\"omega_max\": %.10g,\n  \"zeta_top_mode\": %.10g,\n  \"contact_damping_ratio\": "
        "%.10g,\n  \"bond_damping_ratio\": %.10g,\n  \"lattice_thickness\": %.10g,\n  "
        "\"mass_thickness\": %.10g,\n  \"stack_thickness\": %.10g\n}\n",
        c.case_.name.c_str(), static_cast<long long>(lat.count()), static_cast<long long>(bonds),
        static_cast<long long>(boundary), lat.nx(), lat.ny(), lat.nz(), lat.nz(), m.dt, m.dt_eq4,
        m.dt_stable, static_cast<long long>(m.steps), c.time.end_time, m.pile_natural_frequency_hz,
        m.pile_fixed ? "true" : "false", mem,
        c.bond.model == FailureModel::Hybrid ? "hybrid" : "mohr_coulomb", warn.c_str(),
        m.dt_critical, m.stability.dt_undamped, m.dt_gershgorin, c.time.stability_safety,
        m.stability.omega_max, m.stability.zeta_top, m.damping_ratio, m.bond_damping_ratio,
        m.lattice_thickness, m.mass_thickness, m.stack_thickness);
  } else {
    std::printf("case                 %s\n", c.case_.name.c_str());
    std::printf(
        "particles            %lld (%d x %d x %d lattice: columns x rows x layers, "
        "boundary rows included)\n",
        static_cast<long long>(lat.count()), lat.nx(), lat.ny(), lat.nz());
    std::printf("bonds                %lld\n", static_cast<long long>(bonds));
    std::printf("boundary particles   %lld (%d rows on x-, y-, y+)\n",
                static_cast<long long>(boundary), c.ice.boundary_rows);
    std::printf(
        "time step            %.4g s; largest allowed %.4g s = %g x the damped critical %.4g s "
        "(physics.md 2)\n",
        m.dt, m.dt_stable, c.time.stability_safety, m.dt_critical);
    std::printf(
        "  its parts          top lattice mode %.4g rad/s, damping ratio %.3f: undamped 2/omega "
        "%.4g s, one-mode damped %.4g s, lattice (Bloch) %.4g s; an element on the pile contact "
        "%.4g s, on a boundary spring %.4g s; Gershgorin %.4g s, eq. 4 %.4g s (reference)\n",
        m.stability.omega_max, m.stability.zeta_top, m.stability.dt_undamped,
        m.stability.dt_one_mode, m.stability.dt_critical, m.dt_pile_contact, m.dt_boundary,
        m.dt_gershgorin, m.dt_eq4);
    std::printf(
        "damping              contacts zeta_n %.3f (restitution %g as measured), bonds zeta "
        "%.3f (bond.damping_ratio)\n",
        m.damping_ratio, c.ice.restitution, m.bond_damping_ratio);
    std::printf(
        "ice thickness        %g m asked: %d layers, lattice thickness %.4g m (mass-equivalent "
        "%.4g m, stack height %.4g m)\n",
        c.ice.thickness, m.layers, m.lattice_thickness, m.mass_thickness, m.stack_thickness);
    std::printf("steps                %lld to t = %g s\n", static_cast<long long>(m.steps),
                c.time.end_time);
    if (m.pile_fixed)
      std::printf("pile                 fixed, diameter %g m\n", c.pile.diameter);
    else
      std::printf("pile                 diameter %g m, natural frequency %.4g Hz (%.4g rad/s)\n",
                  c.pile.diameter, m.pile_natural_frequency_hz,
                  2.0 * M_PI * m.pile_natural_frequency_hz);
    std::printf("failure model        %s\n",
                c.bond.model == FailureModel::Hybrid ? "hybrid fracture energy" : "Mohr-Coulomb");
    std::printf("memory estimate      %.3g GB in all ranks\n", mem / 1e9);
    if (!warn.empty()) std::printf("%s\n", warn.c_str());
  }
  return 0;
}

int commandRun(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  if (o.restart.empty()) return runCase(c, o, o.out_dir, nullptr, comm);
  const CheckpointInfo info = readCheckpointInfo(resolveOnRoot(o.restart, comm), comm);
  return runCase(c, o, o.out_dir, &info, comm);
}

int commandRestart(const CommandOptions& o, const Communicator& comm) {
  const CheckpointInfo info = readCheckpointInfo(resolveOnRoot(o.restart, comm), comm);
  std::vector<std::string> ov;
  if (o.end_time >= 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << "time.end_time=" << o.end_time;
    ov.push_back(os.str());
  }
  if (!o.backend.empty()) ov.push_back("run.backend=" + o.backend);
  const Config c = parseConfig(info.config, ov, info.path + " (stored configuration)");
  std::string out = o.out_dir;
  if (out.empty()) out = runFolderOf(info.path);
  if (out.empty()) out = "out";
  return runCase(c, o, out, &info, comm);
}

int commandBench(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  // Warm-up, then the timed steps.
  for (int k = 0; k < 10; ++k) sim.step();
  comm.barrier();
  const StepTimers before = sim.timers();
  const double t0 = Communicator::wtime();
  for (long k = 0; k < o.bench_steps; ++k) sim.step();
  comm.barrier();
  const double wall = Communicator::wtime() - t0;
  const StepTimers& after = sim.timers();
  if (comm.isRoot()) {
    const double ps =
        static_cast<double>(sim.lattice().count()) * static_cast<double>(o.bench_steps) / wall;
    std::printf("case %s: %lld particles, %d ranks, %ld steps in %.3f s\n", c.case_.name.c_str(),
                static_cast<long long>(sim.lattice().count()), comm.size(), o.bench_steps, wall);
    std::printf("rank 0 time: compute %.3f s, communication %.3f s, rebuilds %.3f s (%lld)\n",
                after.compute - before.compute, after.comm - before.comm,
                after.rebuild - before.rebuild,
                static_cast<long long>(after.rebuilds - before.rebuilds));
    std::printf("load imbalance (busiest rank / mean): %.3f\n", sim.imbalance());
    std::printf("particle-steps/s: %.4g\n", ps);
  }
  return 0;
}

}  // namespace icedem
