#pragma once
/// \file output_control.hpp
/// When a run writes: snapshots when due, checkpoints every
/// output.checkpoint_steps steps and every output.checkpoint_minutes of wall
/// time, and on SIGTERM / SIGUSR1 / SIGINT a checkpoint and a clean stop
/// (exit code 3). The writers themselves are checkpoint.hpp and
/// snapshot.hpp; this is the schedule and the signals.
#include <cstdint>
#include <memory>
#include <string>

#include "icedem/comm/communicator.hpp"

namespace icedem {

class CheckpointWriter;
class Simulation;
class SnapshotWriter;

/// SIGTERM and SIGUSR1 (what SLURM sends before a job's time ends) and
/// SIGINT (Ctrl-C) set a flag that OutputControl honours: all three
/// checkpoint and stop. A second Ctrl-C ends the process at once.
void installStopHandlers();

/// The output hook of a run. Decisions that depend on one rank (a signal,
/// the wall clock, a failed history write) are agreed by an allreduce every
/// kAgreeEvery steps, so every rank takes the same branch. Collective: every
/// method is called on every rank.
class OutputControl {
 public:
  static constexpr int64_t kAgreeEvery = 10;

  /// Opens the checkpoint writer of `out_dir` (always one: a signal must be
  /// able to leave a checkpoint) and the snapshot writer when the case
  /// writes snapshots.
  OutputControl(Simulation& sim, const std::string& out_dir, bool quiet);
  ~OutputControl();
  OutputControl(const OutputControl&) = delete;
  OutputControl& operator=(const OutputControl&) = delete;

  /// Before the first step of a fresh run: the snapshot at t = 0 (a restart
  /// has the snapshot of its step already, and no fresh per-step outputs).
  void start(Simulation& sim, bool fresh);
  /// The step hook: false stops the run.
  bool afterStep(Simulation& sim);
  /// After the run: a last checkpoint at the end, if the case writes any and
  /// output.checkpoint_at_end asks for it.
  void finish(Simulation& sim);

  bool stoppedBySignal() const { return m_stopped; }
  /// The checkpoint this run wrote last ("" if none).
  const std::string& lastCheckpoint() const { return m_last_path; }

 private:
  [[noreturn]] void historyError(Simulation& sim);
  void snapshot(Simulation& sim);
  void checkpoint(Simulation& sim);

  Communicator m_comm;
  std::string m_out;
  bool m_quiet;
  double m_wall_start, m_wall_last = 0.0;  ///< [s]; m_wall_last agreed over the ranks
  std::string m_last_path;
  int64_t m_ckpt_steps = 0;
  double m_ckpt_seconds = 0.0;
  bool m_ckpt_at_end = true;
  bool m_stopped = false;
  std::unique_ptr<CheckpointWriter> m_ckpt;
  std::unique_ptr<SnapshotWriter> m_snap;
};

}  // namespace icedem
