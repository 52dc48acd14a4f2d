# Sourced by the jobs/*.slurm templates: the run step, where it starts from,
# and the resubmission when icedem stops on a signal. Not a job itself.
#
# Inputs (environment, set by the template or by the user at sbatch time;
# sbatch passes the submitting shell's environment to the job):
#   ICEDEM            the icedem binary
#   OUT               the run folder
#   END_TIME          optional: --end-time (shorten or extend the run) [s]
#   OVERWRITE=1       start anew in an OUT that holds results but no checkpoint
#   FINAL_CHECKPOINT=1  keep the checkpoint written when the run ends (off:
#                     it is ~1 GB for the Bohai sheet and only needed to extend
#                     the run later with a larger END_TIME)
#   ICEDEM_ARGS       more arguments for `icedem run`, split at spaces, e.g.
#                     "--set output.snapshot_interval=0.5" (pictures)
#   SLURM_MPI_TYPE    srun's MPI plugin, default pmix (below)

# srun --mpi: Open MPI (Debian's 4.1 and most site builds) starts under srun
# only through PMIx. SLURM's default plugin (MpiDefault=none on most sites)
# and pmi2 fail in MPI_Init ("Local abort before MPI_INIT completed").
# `srun --mpi=list` shows the site's plugins; an MPI built against SLURM's
# PMI2 instead (some MPICH / Intel MPI installs): SLURM_MPI_TYPE=pmi2.
ICEDEM_SRUN_MPI=${SLURM_MPI_TYPE:-pmix}

# icedem_results OUT: true when OUT holds a run's results (a fresh run would
# refuse it).
icedem_results() {
  compgen -G "$1/history.h5" > /dev/null || compgen -G "$1/snapshots.xdmf" > /dev/null ||
    compgen -G "$1/snapshots/snap_*.h5" > /dev/null
}

# icedem_start_args: sets START_ARGS for `icedem run` from what OUT holds.
#  - a complete checkpoint (a signal's, a periodic one): continue from the
#    newest (bit for bit; the history rows after it are dropped);
#  - results but no checkpoint (a job hard-killed, by a node failure or
#    scancel -s KILL, before its first checkpoint): nothing can be continued.
#    When SLURM reruns this job (requeue: SLURM_RESTART_COUNT > 0) the results
#    are this job's own and it starts anew over them; otherwise, they may be
#    another run's, and the job refuses (exit 2) with the command that helps;
#  - nothing: a fresh run.
icedem_start_args() {
  START_ARGS=()
  if compgen -G "$OUT/checkpoints/ckpt_*.h5" > /dev/null; then
    echo "job: continuing from the newest checkpoint in $OUT/checkpoints"
    START_ARGS=(--restart "$OUT")
  elif icedem_results "$OUT"; then
    if [ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] || [ "${OVERWRITE:-0}" = 1 ]; then
      echo "job: $OUT holds results but no checkpoint (killed before the first one): starting anew"
      START_ARGS=(--overwrite)
    else
      echo "job: $OUT holds results but no checkpoint to continue from; to start anew over them: OVERWRITE=1 sbatch [options] $(icedem_script); or give another OUT=..." >&2
      exit 2
    fi
  fi
  [ -n "${END_TIME:-}" ] && START_ARGS+=(--end-time "$END_TIME")
  [ "${FINAL_CHECKPOINT:-0}" = 1 ] || START_ARGS+=(--set output.checkpoint_at_end=false)
  local extra=()
  read -r -a extra <<< "${ICEDEM_ARGS:-}"
  START_ARGS+=("${extra[@]}")
  return 0
}

# The path the job was submitted with (the job runs a spooled copy, $0).
icedem_script() {
  scontrol show job "${SLURM_JOB_ID:-0}" 2>/dev/null | sed -n 's/^ *Command=//p' | head -n 1
}

# icedem_step CMD...: runs `srun --mpi=... CMD` and sets STEP_CODE to its exit
# code. `code=0; wait $! || code=$?`: under `set -e` a bare `wait` that
# returns 3 would end the script before the resubmission. A SIGTERM to this
# shell (SLURM's at the time limit, to every process of the job) only
# interrupts `wait`: the step goes on to its checkpoint and is waited for.
icedem_step() {
  trap 'echo "job: SIGTERM: waiting for icedem to write its checkpoint"' TERM
  rm -f "$OUT/exit_status"   # only this step's end may speak
  srun --mpi="$ICEDEM_SRUN_MPI" "$@" &
  local pid=$!
  STEP_CODE=0
  while :; do
    wait "$pid" && { STEP_CODE=0; break; } || STEP_CODE=$?
    kill -0 "$pid" 2> /dev/null || break  # reaped: STEP_CODE is the step's own
  done
  trap - TERM
  # The ranks' own code (OUT/exit_status, written by rank 0) over the
  # launcher's: a launcher that was signalled itself returns 1 (docs/output-format.md).
  if [ -s "$OUT/exit_status" ]; then STEP_CODE=$(cut -d' ' -f1 "$OUT/exit_status"); fi
}

# icedem_end: exit code 3 (icedem stopped on USR1/TERM after a checkpoint):
# requeue this job. `scontrol requeue` keeps everything the job was given,
# the sbatch options (--time, -p, -A, --array index...) and the environment,
# where `sbatch "$0"` would lose the options; the job id stays, the log is
# appended to (--open-mode=append) and SLURM_RESTART_COUNT counts the reruns.
# The rerun may start only after AuthInfo's cred_expire (120 s by default).
# The message goes first: a successful requeue ends this job at once, and
# SLURM may kill this script before a line after it is written.
icedem_end() {
  if [ "$STEP_CODE" = 3 ]; then
    echo "job: icedem checkpointed and stopped (exit 3): job $SLURM_JOB_ID to be requeued"
    if scontrol requeue "$SLURM_JOB_ID"; then
      exit 0
    fi
    echo "job: icedem checkpointed and stopped (exit 3) but the requeue failed: resubmit with sbatch [options] $(icedem_script)" >&2
  fi
  exit "$STEP_CODE"
}
