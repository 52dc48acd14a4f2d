#include "icedem/io/output_control.hpp"

#include <csignal>
#include <cstdio>
#include <vector>

#include "icedem/io/checkpoint.hpp"
#include "icedem/io/history_writer.hpp"
#include "icedem/io/output_error.hpp"
#include "icedem/io/snapshot.hpp"
#include "icedem/simulation.hpp"

namespace icedem {

namespace {

/// Set by SIGTERM / SIGUSR1 / SIGINT; read by OutputControl::afterStep.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int sig) {
  // A second Ctrl-C while the first is being honoured ends the run at once.
  if (sig == SIGINT && g_stop_signal != 0) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  g_stop_signal = sig;
}

bool historyFailed(const Simulation& sim) {
  return sim.history() && !sim.history()->error().empty();
}

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGUSR1, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

OutputControl::OutputControl(Simulation& sim, const std::string& out_dir, bool quiet)
    : m_comm(sim.comm()), m_out(out_dir), m_quiet(quiet), m_wall_start(Communicator::wtime()) {
  const OutputConfig& oc = sim.config().output;
  m_ckpt_steps = oc.checkpoint_steps;
  m_ckpt_seconds = oc.checkpoint_minutes * 60.0;
  m_ckpt_at_end = oc.checkpoint_at_end;
  m_ckpt = std::make_unique<CheckpointWriter>(out_dir + "/checkpoints", oc.checkpoint_keep, m_comm,
                                              sim.stepIndex());
  if (m_ckpt->removedLater() > 0 && m_comm.isRoot())
    std::printf(
        "removed %lld checkpoints later than step %lld from %s/checkpoints (the run they "
        "continued is replaced by this one)\n",
        static_cast<long long>(m_ckpt->removedLater()), static_cast<long long>(sim.stepIndex()),
        out_dir.c_str());
  if (oc.snapshot_interval > 0.0) m_snap = std::make_unique<SnapshotWriter>(out_dir, sim);
}

OutputControl::~OutputControl() = default;

void OutputControl::start(Simulation& sim, bool fresh) {
  if (m_snap && fresh && sim.stepIndex() == 0) snapshot(sim);
}

bool OutputControl::afterStep(Simulation& sim) {
  const int64_t step = sim.stepIndex();
  if (m_snap && m_snap->due(sim)) snapshot(sim);
  bool due = m_ckpt_steps > 0 && step % m_ckpt_steps == 0;
  bool stop = false;
  if (due || step % kAgreeEvery == 0) {
    std::vector<double> v = {g_stop_signal != 0 ? 1.0 : 0.0, Communicator::wtime() - m_wall_start,
                             historyFailed(sim) ? 1.0 : 0.0};
    m_comm.maxAll(v);
    stop = v[0] > 0.0;
    if (v[2] > 0.0) historyError(sim);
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

void OutputControl::finish(Simulation& sim) {
  if (m_comm.anyAll(historyFailed(sim))) historyError(sim);
  if (!m_stopped && m_ckpt_at_end && (m_ckpt_steps > 0 || m_ckpt_seconds > 0.0) &&
      sim.stepIndex() >= sim.model().steps)
    checkpoint(sim);
  if (!m_quiet && m_comm.isRoot() && (m_ckpt->written() > 0 || (m_snap && m_snap->written() > 0)))
    std::printf("output: %lld checkpoints (%.2f s), %lld snapshots (%.2f s)\n",
                static_cast<long long>(m_ckpt->written()), m_ckpt->seconds(),
                static_cast<long long>(m_snap ? m_snap->written() : 0),
                m_snap ? m_snap->seconds() : 0.0);
}

/// Collective, once every rank knows the history failed: stops the run
/// (OutputError, exit code 1). No checkpoint now: it would be later than
/// the history's last row, and a restart from it would leave a gap; the
/// latest checkpoint continues the history exactly.
void OutputControl::historyError(Simulation& sim) {
  std::string msg;
  if (m_comm.isRoot() && sim.history()) {
    const HistoryWriter& h = *sim.history();
    char buf[200];
    if (h.rowsWritten() > 0)
      std::snprintf(buf, sizeof buf,
                    "; stopped at t = %.6g s; history.h5 keeps its %lld rows to t = %.6g s",
                    sim.time(), static_cast<long long>(h.rowsWritten()), h.lastTimeWritten());
    else
      std::snprintf(buf, sizeof buf, "; stopped at t = %.6g s; history.h5 holds no row yet",
                    sim.time());
    msg = h.error() + buf;
    const std::vector<std::string> ck = listCheckpoints(m_out + "/checkpoints");
    msg += ck.empty()
               ? "; no checkpoint to continue from"
               : "; after freeing space, icedem restart " + m_out + " continues from " + ck.back();
  }
  m_comm.broadcast(msg, 0);
  throw OutputError(msg);
}

void OutputControl::snapshot(Simulation& sim) {
  const double t0 = Communicator::wtime();
  m_snap->write(sim);
  sim.addIoTime(Communicator::wtime() - t0);
}

void OutputControl::checkpoint(Simulation& sim) {
  if (m_ckpt->lastStep() == sim.stepIndex()) return;
  // Never a checkpoint later than the history on disk: its restart would
  // leave a gap.
  sim.flushHistory();
  if (m_comm.anyAll(historyFailed(sim))) historyError(sim);
  const std::string path = m_ckpt->write(sim);
  m_last_path = path;
  sim.addIoTime(m_ckpt->lastSeconds());
  // The next interval starts after this write, on every rank alike.
  m_wall_last = m_comm.maxAll(Communicator::wtime() - m_wall_start);
  if (!m_quiet && m_comm.isRoot())
    std::printf("checkpoint %s (%.3g MB, %.3f s)\n", path.c_str(), m_ckpt->lastBytes() / 1e6,
                m_ckpt->lastSeconds());
  std::fflush(stdout);
}

}  // namespace icedem
