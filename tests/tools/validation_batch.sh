#!/usr/bin/env bash
# tools/validation-runs.sh start|wait on the CPU backend: the batch started
# detached outlives the shell that started it (`start` returns at once with
# VALIDATION_WAIT=0, the run still going), and `wait` collects the whole
# history of a run that ended after `start` returned: the workflow that
# carries a long GPU run across device calls, where a lost run or a history
# copied half-written would be lost data.
# usage: validation_batch.sh SOURCE_DIR ICEDEM WORK
set -uo pipefail
src="$1" icedem="$2" work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
export VALIDATION_BACKEND=cpu ICEDEM="$icedem" OMP_NUM_THREADS=1
export VALIDATION_KEEP="$work/keep" VALIDATION_COPY="$work/copy" VALIDATION_WORK="$work/runs"
cd "$src"
# the coarse wind turbine sheet (3,876 elements) to 0.2 s: ~12 s of a quiet
# core, still running when `start` returns 5 s in; a snapshot every 0.1 s,
# drawn as a movie of 3 frames after the run (VALIDATION_SNAPSHOTS)
OUT="$work/call1" VALIDATION_WAIT=0 VALIDATION_LIMIT=300 VALIDATION_RUNS="wtcoarse@0.2@0.2" \
  VALIDATION_SNAPSHOTS=0.1 \
  bash tools/validation-runs.sh start > "$work/start.txt" 2>&1 || fail "start: exit $?"
grep -q "batch still running" "$work/start.txt" || fail "start waited for the batch: $(cat "$work/start.txt")"
[ -f "$work/call1/wtcoarse_02.h5" ] && fail "start collected a history before the run ended"
OUT="$work/call2" VALIDATION_WAIT=240 bash tools/validation-runs.sh wait > "$work/wait.txt" 2>&1
grep -q "batch finished" "$work/wait.txt" || fail "wait: $(cat "$work/wait.txt")"
grep -q "wtcoarse_02: exit 0" "$work/call2/runs.txt" || fail "the run: $(cat "$work/call2/runs.txt")"
grep -q "t = 0.2000 / 0.2000 s (100.0%)" "$work/call2/runs.txt" || fail "not to its end: $(cat "$work/call2/runs.txt")"
[ -s "$work/call2/wtcoarse_02.h5" ] || fail "no history collected"
grep -q "^=== wtcoarse_02.log" "$work/call2/logs.txt" || fail "no run log collected in logs.txt"
grep -q "^icedem .*3876 particles" "$work/call2/logs.txt" || fail "logs.txt lacks the run's log"
cmp -s "$work/call2/wtcoarse_02.h5" "$work/runs/wtcoarse_02/history.h5" || fail "the history collected is not the run's"
# the movie: every snapshot (t = 0, 0.1, 0.2 s) a frame, a GIF by its magic number
grep -q "wtcoarse_02: movie exit 0" "$work/call2/runs.txt" || fail "movie: $(cat "$work/call2/runs.txt")"
[ "$(head -c 6 "$work/call2/wtcoarse_02_damage.gif" 2>/dev/null)" = GIF89a ] || fail "no GIF movie collected"
grep -q "(3 frames," "$work/call2/logs.txt" || fail "the movie does not hold the 3 snapshots"
echo "PASS: started detached, collected after its end (runs.txt, history, logs, the snapshots' movie)"
