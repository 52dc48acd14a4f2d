#!/usr/bin/env bash
# The jobs/ templates submitted to a real one-node SLURM (tests/slurm/
# one_node_slurm.sh), as a user would, each shortened by its variables:
#   ref     bohai_gpu.slurm (BACKEND=cpu, tiny case, 2 ranks): uninterrupted
#   usr1    bohai_cpu.slurm: USR1 mid-run -> checkpoint, exit 3, the job
#           requeues itself and continues; its history = ref's, bit for bit
#           (h5diff, no tolerance), the job's options kept (time limit, name)
#   killed  bohai_cpu.slurm: SIGKILL before the first checkpoint; a fresh
#           submission into the folder refuses with the command that helps
#           (exit 2); the requeued job starts anew and ends = ref
#   sweep   wind_turbine_sweep.slurm as an array of 2 speeds (tiny sheet)
#   smoke   smoke_2rank_cpu.slurm: mpi_tests, the demo to 0.3 s, its analysis
# Passes only if every job ends COMPLETED (and the checks hold); exit 77
# (skipped) with one line only where the daemons cannot start at all.
# Usage: slurm_jobs.sh SOURCE_DIR BUILD_DIR WORK_DIR PYTHON
set -uo pipefail
src=$1 build=$2 work=$3
export ICEDEM_PYTHON=${4:-python3}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/one_node_slurm.sh"

skip() { echo "SKIPPED: $*"; exit 77; }
fail() {
  echo "FAIL: $*"
  for f in "$work"/jobs/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 25 "$f"; }; done
  [ -n "${daemons:-}" ] && tail -n 15 "$daemons"/log/slurmctld.log "$daemons"/log/slurmd.log
  exit 1
}

[ "$(id -u)" = 0 ] || skip "slurmd must run as root here (proctrack/linuxproc, no cgroups)"
for d in munged slurmctld slurmd sbatch; do
  command -v "$d" > /dev/null || skip "$d not installed (tools/install-deps.sh installs slurm-wlm, munge)"
done
command -v h5diff > /dev/null || fail "h5diff not found (hdf5-tools)"

rm -rf "$work"
mkdir -p "$work/jobs"
# Daemon files in a short /tmp path: a unix socket path has at most 107 bytes.
daemons=$(mktemp -d /tmp/icedem-slurm.XXXXXX)
cleanup() { slurm_stop; rm -rf "$daemons"; }
trap cleanup EXIT
t0=$SECONDS
slurm_start "$daemons" 1 || skip "the one-node SLURM did not start: $SLURM_START_ERROR"
echo "SLURM up in $((SECONDS - t0)) s ($(sinfo -h -o '%N %c CPUs %G'))"

case=$src/tests/cases/tiny.toml
export ICEDEM_ROOT=$src ICEDEM=$build/icedem MPI_TESTS=$build/tests/mpi_tests
# Sized for the 2-core node: one node, 2 tasks (these override the templates'
# #SBATCH lines, as a user's command line does). The time limit stays above
# the templates' --signal=USR1@600: a shorter one is signalled at once, every
# rerun again.
small=(--nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --time=00:15:00 --chdir="$work/jobs")
# Two ranks on two cores shared with other tests: ranks waiting for a message
# yield the core (mpirun does this itself when it sees oversubscription; a
# task started by srun does not know). sbatch passes it on to the jobs.
export OMPI_MCA_mpi_yield_when_idle=1

submit() {  # submit NAME VAR=VALUE... -- SBATCH_ARGS... : prints the job id
  local name=$1; shift
  local vars=()
  while [ "$1" != -- ]; do vars+=("$1"); shift; done
  shift
  env "${vars[@]}" sbatch --parsable --job-name="$name" "$@" || fail "sbatch $name refused"
}
state() { scontrol show job -o "$1" 2> /dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
field() { scontrol show job -o "$1" 2> /dev/null | grep -o " $2=[^ ]*" | cut -d= -f2; }
wait_for() {  # wait_for TEST_COMMAND... : up to WAIT_S (600 s; the jobs take ~2 min on
  local deadline=$((SECONDS + ${WAIT_S:-600}))  # an idle 2-core machine, 5+ under load 10)
  until "$@"; do
    [ $SECONDS -lt $deadline ] || fail "timed out waiting for: $*"
    sleep 0.2
  done
}
running_with_history() { [ "$(state "$1")" = RUNNING ] && [ -f "$2/history.h5" ]; }
finished() {
  local j s
  for j in "$@"; do
    s=$(state "$j")
    case $s in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED) ;; *) return 1 ;; esac
  done
}

ref=$(submit ci-ref BACKEND=cpu CASE="$case" OUT="$work/ref" END_TIME=0.08 -- \
  "${small[@]}" --gpus-per-node=1 "$src/jobs/bohai_gpu.slurm")
usr1=$(submit ci-usr1 CASE="$case" OUT="$work/usr1" END_TIME=0.08 -- \
  "${small[@]}" "$src/jobs/bohai_cpu.slurm")
wait_for running_with_history "$usr1" "$work/usr1"
sleep 0.3
scancel --signal=USR1 "$usr1" || fail "scancel --signal=USR1 $usr1"
echo "USR1 sent to job $usr1"

killed=$(submit ci-killed CASE="$case" OUT="$work/killed" -- "${small[@]}" "$src/jobs/bohai_cpu.slurm")
sweep=$(submit ci-sweep BACKEND=cpu CASE="$case" SPEEDS="0.5 1.0" LENGTHS="0.5 0.5" END_TIME=0.02 \
  OUT_PREFIX="$work/wt_" -- --nodes=1 --ntasks-per-node=1 --time=00:15:00 --array=0-1 \
  --chdir="$work/jobs" "$src/jobs/wind_turbine_sweep.slurm")
# The smoke job's MPI tests: the cheap ones (GTEST_FILTER reaches the tasks;
# ctest runs the whole binary on 1, 2 and 3 ranks anyway).
smoke=$(submit ci-smoke OUT="$work/smoke" \
  GTEST_FILTER='SlabExchange.ForceParts*:SlabExchange.TooManyRanks*:SlabExchange.Rebalance*:SheetAtRest.*' -- --time=00:15:00 --chdir="$work/jobs" \
  "$src/jobs/smoke_2rank_cpu.slurm")

wait_for running_with_history "$killed" "$work/killed"
# A hard kill (as the OOM killer or a crash would): SIGKILL to the job's icedem
# processes themselves (`scancel --signal=KILL` would cancel the job
# gracefully: SIGTERM first, which icedem answers with a checkpoint).
pids=()
for p in $(scontrol listpids "$killed" 2> /dev/null | awk 'NR > 1 {print $1}'); do
  [ "$(cat /proc/"$p"/comm 2> /dev/null)" = icedem ] && pids+=("$p")
done
[ ${#pids[@]} = 2 ] || fail "job $killed: expected 2 icedem tasks, found ${#pids[@]}"
kill -KILL "${pids[@]}"
echo "SIGKILL to the icedem tasks ${pids[*]} of job $killed"
wait_for finished "$killed"
[ -z "$(ls "$work/killed/checkpoints/" 2> /dev/null)" ] || fail "the killed job had checkpointed already"
# A new submission into that folder: nothing to continue, refused at once
# with the command that helps (run here as the batch script would run).
msg=$(cd "$work/jobs" && SLURM_SUBMIT_DIR=$src SLURM_JOB_ID=$killed CASE="$case" OUT="$work/killed" \
  bash "$src/jobs/bohai_cpu.slurm" 2>&1)
code=$?
[ $code = 2 ] || fail "a fresh job into a folder with a history and no checkpoint: exit $code, expected 2 ($msg)"
grep -q "OVERWRITE=1 sbatch" <<< "$msg" || fail "the refusal does not name the command that helps: $msg"
echo "refusal: $msg"
# The rerun of the killed job itself starts anew (its own results).
scontrol requeue "$killed" || fail "scontrol requeue $killed"

sweep_tasks=("${sweep}_0" "${sweep}_1")
wait_for finished "$ref" "$usr1" "$killed" "$smoke" "${sweep_tasks[@]}"
echo "all jobs ended after $((SECONDS - t0)) s"
bad=0
for j in "$ref" "$usr1" "$killed" "$smoke" "${sweep_tasks[@]}"; do
  s=$(state "$j")
  # Only usr1 and killed are meant to rerun (a time limit under the
  # templates' USR1 lead would signal every job at once).
  case $j in "$usr1" | "$killed") ;; *) [ "$(field "$j" Restarts)" = 0 ] || fail "job $j reran" ;; esac
  echo "job $j ran $(field "$j" RunTime) ($(field "$j" JobName)): $s, exit $(field "$j" ExitCode), restarts $(field "$j" Restarts)"
  [ "$s" = COMPLETED ] || bad=1
done
[ $bad = 0 ] || fail "not every job ended COMPLETED"

# USR1: stopped on the signal with a checkpoint, requeued (same job, same
# options), continued to the end, bit for bit.
log=$work/jobs/ci-usr1-$usr1.log
grep -q "stopping on a signal" "$log" || fail "job $usr1 did not stop on USR1 (it finished before the signal?)"
grep -q "requeued" "$log" || fail "job $usr1 was not requeued"
grep -q "continuing from the newest checkpoint" "$log" || fail "the requeued job $usr1 did not restart"
[ "$(field "$usr1" Restarts)" = 1 ] || fail "job $usr1: Restarts=$(field "$usr1" Restarts), expected 1"
[ "$(field "$usr1" TimeLimit)" = 00:15:00 ] || fail "job $usr1 lost its --time: $(field "$usr1" TimeLimit)"
[ "$(field "$usr1" NumTasks)" = 2 ] || fail "job $usr1 lost its task count: $(field "$usr1" NumTasks)"
for run in usr1 killed; do
  h5diff -r "$work/ref/history.h5" "$work/$run/history.h5" /history /history > "$work/h5diff_$run.txt" ||
    fail "$run: the history differs from the uninterrupted run: $(head -n 20 "$work/h5diff_$run.txt")"
done
# h5diff compares the rows both files have: the lengths must agree too, and
# the continued run must have rows after its checkpoint.
"$ICEDEM_PYTHON" - "$work" << 'PY' || fail "usr1/killed: history lengths"
import glob, sys, h5py
w = sys.argv[1]
n = {r: len(h5py.File("%s/%s/history.h5" % (w, r), "r")["/history/time"]) for r in ("ref", "usr1", "killed")}
ck = glob.glob(w + "/usr1/checkpoints/ckpt_*.h5")
t_ck = float(h5py.File(ck[0], "r").attrs["time"]) if len(ck) == 1 else 1e9
after = int((h5py.File(w + "/usr1/history.h5", "r")["/history/time"][:] > t_ck).sum())
print("history rows: %s; usr1: %d rows after its checkpoint at t = %.6g s" % (n, after, t_ck))
sys.exit(0 if n["usr1"] == n["ref"] == n["killed"] and n["ref"] > 100 and after > 0 else 1)
PY
echo "usr1 and killed: histories identical to the uninterrupted run (h5diff)"
# No final checkpoint unless asked: the reference's folder has none; usr1
# keeps only the one of the signal.
[ -z "$(ls "$work/ref/checkpoints/" 2> /dev/null)" ] || fail "ref wrote a final checkpoint: $(ls "$work/ref/checkpoints/")"
[ "$(ls "$work/usr1/checkpoints/" | wc -l)" = 1 ] || fail "usr1 checkpoints: $(ls "$work/usr1/checkpoints/")"
# The sweep: one folder per speed, each run to END_TIME at its speed.
for v in 0.5 1.0; do
  f=$work/wt_$v/history.h5
  [ -f "$f" ] || fail "sweep: no $f"
  "$ICEDEM_PYTHON" - "$f" "$v" << 'PY' || fail "sweep task of speed $v"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
v, t = float(f.attrs["ice_speed"]), f["/history/time"][-1]
print("sweep %s: ice_speed %g m/s, last sample t = %.4f s" % (sys.argv[1], v, t))
dt = float(f.attrs["sample_interval"])  # the last sample is within one interval of END_TIME
sys.exit(0 if abs(v - float(sys.argv[2])) < 1e-12 and 0.02 - dt < t <= 0.02 + 1e-12 else 1)
PY
done
grep -q "PASSED" "$work/jobs/ci-smoke-$smoke.log" || fail "smoke: mpi_tests did not pass"
grep -qi "regime" "$work/jobs/ci-smoke-$smoke.log" || fail "smoke: no analysis in the log"
echo "PASS ($((SECONDS - t0)) s)"
