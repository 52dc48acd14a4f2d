#!/usr/bin/env bash
# The physics runs behind docs/validation.md, batched for one call on the
# GPU machine (or run here on the CPU backend with VALIDATION_BACKEND=cpu).
#
#   bash tools/gpu-check.sh prepare                       # here: the bundle
#   VALIDATION_RUNS="strip_hybrid,strip_mc,wt_020" bash tools/validation-runs.sh   # there
#
# Each run writes OUT/NAME.h5 (its history, 200 Hz or 1 kHz, a few MB at
# most) and a line in OUT/runs.txt: command, wall time, steps/s, the
# progress line's last state, the exit code. Histories are copied out even
# when a run stops early (the guard, a time limit). The runs:
#   strip_hybrid  the 3 m Bohai strip (22,260 elements, 1.0 m leg 2 mm away,
#                 0.05 s ramp) to 1.6 s, hybrid  (docs/validation.md, issue 14)
#   strip_mc      the same strip, Mohr-Coulomb
#   wt_020        wind turbine, 0.2 m/s, 20 s of ice, L = 15 m (V t + 2 Dp = 15 m)
#   wt_004        wind turbine, 0.04 m/s, 40 s of ice, L = 13 m; checkpoints
#                 every 4 wall minutes and stops with a checkpoint at the
#                 call's limit (SIGUSR1 to icedem itself, not to mpirun);
#   NAME_more     continues NAME from its checkpoint on the same machine (run
#                 first, before the new runs of the list)
#   bohai_hybrid, bohai_mc  the full Bohai sheet to VALIDATION_BOHAI_END s
#   wt@V@END@L    wind turbine at V m/s to END s on an L m sheet (L >= V END
#                 + 2 Dp, inputs/wind_turbine.toml), named wt_V; checkpoints
#                 every 4 wall minutes, so wt_V_more continues it
#   wtfeed@V@END@L@C  wind turbine at V m/s to END s with ice.feed (physics.md
#                 10): an L m sheet fed at x-, cleared C m past the pile axis;
#                 named wtfeed_V, checkpoints every 4 wall minutes
#                 (wtfeed_V_more continues it)
#   wtcoarse@V@END  the coarse compliant wind turbine of docs/validation.md
#                 ("The compliant wind turbine on the CPU"): the paper's pile
#                 in a 16.5 m (3 Dp) wide, 3 m long fed sheet of 0.20 m
#                 elements (2 layers), cleared 5.5 m past the axis, at V m/s
#                 to END s, 200 Hz; named wtcoarse_V (a CPU-sized case:
#                 VALIDATION_BACKEND=cpu, ~1 h of a core for 30 s of ice)
#   strip@MODEL@D[@END]  the 3 m strip with element diameter D m (the
#                 element-size sensitivity; MODEL hybrid or mc) to END s
#                 (default 3.0: the [1, 3] s window of the CPU strips in
#                 docs/validation.md), named strip_MODEL_DDDDD
#   bohai@MODEL@END@L  the Bohai case (MODEL hybrid or mc, paper width 10 m)
#                 on an L m sheet to END s (L >= V END + 2 Dp), named
#                 bohai_MODEL_L
# VALIDATION_SNAPSHOTS=S (seconds, default 0: none): the wind turbine and
# Bohai runs write a snapshot every S s of ice, and after each run (and each
# _more) tools/icedem-render draws them, coloured by damage, as one movie,
# OUT/NAME_damage.gif (matplotlib, which the lent machine's python3 has;
# ~1 s a frame at 100k elements, counted in the batch's time): what happened
# in front of the pile, where the history only shows the load.
# Streams: "a,b|c,d" runs the lists a,b and c,d side by side on the one GPU
# (processes time-share it; the host-side waits of one fill the other's).
# VALIDATION_LIMIT (seconds, default 560) bounds the whole batch; each run
# gets what is left.
# A batch longer than one device call (10 minutes) runs detached, so a run
# needs no checkpoint to cross calls (a 250 MB checkpoint cannot come back):
# the device keeps a process that started its own session while the
# machine stays warm (30 s after a call: make the next call at once).
#   VALIDATION_RUNS=... VALIDATION_LIMIT=1440 bash tools/validation-runs.sh start   # first call
#   bash tools/validation-runs.sh wait                                           # next calls
# `start` copies what the batch reads (tools, inputs, tests/cases and the
# bundle; the tree is re-sent on every call) to VALIDATION_COPY (default
# /tmp/validation-repo), starts the batch there with setsid, its OUT
# VALIDATION_KEEP (/tmp/validation-keep); `start`
# and `wait` then wait until the batch ends or VALIDATION_WAIT seconds
# (default 570) pass, and copy its histories, runs.txt and the runs' logs
# to $OUT. VALIDATION_LIMIT must end the batch within the session's device
# time (30 minutes held, the machine's start included).
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"

OUT="${OUT:-/tmp/validation-out}"
work="${VALIDATION_WORK:-/tmp/validation-work}"
keep="${VALIDATION_KEEP:-/tmp/validation-keep}"     # the detached batch's OUT
copy="${VALIDATION_COPY:-/tmp/validation-repo}"     # what it reads, copied
# collect: waits for the detached batch (its runs.txt's last line) at most
# VALIDATION_WAIT seconds, then copies what it has written to $OUT.
collect() {
  local waited=0 wait_s="${VALIDATION_WAIT:-570}"
  mkdir -p "$OUT"
  while [ "$waited" -lt "$wait_s" ] && ! grep -q '^batch:' "$keep/runs.txt" 2>/dev/null; do
    sleep 5; waited=$((waited + 5))
  done
  # (a device call brings back 8 files: the histories, the movies, runs.txt
  # and the runs' logs in one logs.txt; driver.log, the batch's stdout,
  # repeats runs.txt)
  cp "$keep"/*.h5 "$keep"/*.gif "$keep"/runs.txt "$OUT"/ 2>/dev/null
  : > "$OUT/logs.txt"
  for f in "$work"/*.log; do
    [ -f "$f" ] && { echo "=== $(basename "$f")"; cat "$f"; } >> "$OUT/logs.txt"
  done
  grep -q '^batch:' "$keep/runs.txt" 2>/dev/null && echo "batch finished" || echo "batch still running"
  cat "$keep/runs.txt" 2>/dev/null
  for f in "$work"/*.log; do
    [ -f "$f" ] && { echo "--- $f"; grep -E '^t = ' "$f" | tail -n 1; }
  done
  return 0
}
case "${1:-}" in
  start)
    rm -rf "$copy" "$keep"
    mkdir -p "$copy/tests" "$keep"
    cp -r tools inputs "$copy"/
    cp -r tests/cases "$copy/tests/"
    [ -d .devbundle ] && cp -r .devbundle "$copy"/
    OUT="$keep" setsid nohup bash "$copy/tools/validation-runs.sh" \
      > "$keep/driver.log" 2>&1 < /dev/null &
    sleep 5
    collect
    exit 0 ;;
  wait) collect; exit 0 ;;
  "") ;;
  *) echo "usage: $0 [start|wait] (no argument: run the batch here, in the foreground)" >&2; exit 2 ;;
esac
mkdir -p "$OUT" "$work"
backend="${VALIDATION_BACKEND:-cuda}"
limit_all="${VALIDATION_LIMIT:-560}"
start=$(date +%s)
log="$OUT/runs.txt"
left() { echo $(( limit_all - ( $(date +%s) - start ) )); }

if [ "$backend" = cuda ] && [ -f .devbundle/bundle.tgz ]; then
  mkdir -p /tmp/mpib
  [ -f /tmp/mpib/bundle/env.sh ] || tar xzf .devbundle/bundle.tgz -C /tmp/mpib
  # shellcheck disable=SC1091
  . /tmp/mpib/bundle/env.sh
  icedem=icedem
else
  icedem="${ICEDEM:-$here/build/icedem}"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-$(nproc)}"
snap="${VALIDATION_SNAPSHOTS:-0}"
strip=(--set ice.width=3.0 --set ice.length=2.6 --set pile.gap=0.002 --set ice.ramp_time=0.05
       --set output.history_interval=0.001 --set output.snapshot_interval=0)

# movie NAME: with VALIDATION_SNAPSHOTS, the run's snapshots as one movie,
# OUT/NAME_damage.gif (at most the batch's time left, 10 minutes at most).
movie() {
  local name="$1" t; t=$(left); [ "$t" -gt 600 ] && t=600
  if [ "$snap" = 0 ] || [ ! -d "$work/$name/snapshots" ]; then return 0; fi
  if [ "$t" -lt 20 ]; then echo "$name: no movie (batch time spent)" | tee -a "$log"; return 0; fi
  local t0; t0=$(date +%s)
  timeout -k 5 "$t" python3 "$here/tools/icedem-render" "$work/$name" --color damage \
    --snapshots last --movie gif --out "$work/${name}_render" >> "$work/$name.log" 2>&1
  local rc=$?
  cp "$work/${name}_render/damage.gif" "$OUT/${name}_damage.gif" 2>/dev/null || true
  echo "$name: movie exit $rc, $(( $(date +%s) - t0 )) s" | tee -a "$log"
}

# finish PID BUDGET SUBCOMMAND: waits for the icedem started in the background;
# past BUDGET seconds sends SIGUSR1 to icedem itself (checkpoint, exit 3),
# gives it a minute, and returns its exit code.
finish() {
  local pid="$1" budget="$2" sub="$3" waited=0  # $4: the run's name
  while kill -0 "$pid" 2>/dev/null && [ "$waited" -lt "$budget" ]; do sleep 2; waited=$((waited + 2)); done
  if kill -0 "$pid" 2>/dev/null; then
    # icedem itself, found by its own folder (a signal to mpirun does not
    # reach it on the lent machine; other streams' runs must not get it).
    pkill -USR1 -f "^([^ ]*/)?icedem $sub .*$work/$4( |\$)" || true
    for _ in $(seq 1 60); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
  fi
  wait "$pid"
}

# one NAME CASE [args...]: runs icedem on one rank in the background so a
# time limit can send SIGUSR1 to icedem itself (checkpoint, exit 3).
one() {
  local name="$1" case_file="$2"; shift 2
  local budget; budget=$(left)
  if [ "$budget" -lt 30 ]; then echo "$name: skipped (batch time spent)" | tee -a "$log"; return; fi
  local t0; t0=$(date +%s)
  echo "=== $name: $icedem run $case_file $* (limit ${budget} s)" | tee -a "$log"
  mpirun -np 1 "$icedem" run "$case_file" --out "$work/$name" --overwrite \
    --set run.backend="$backend" "$@" > "$work/$name.log" 2>&1 &
  finish "$!" "$budget" run "$name"; local rc=$?
  cp "$work/$name/history.h5" "$OUT/$name.h5" 2>/dev/null || true
  echo "$name: exit $rc, wall $(( $(date +%s) - t0 )) s; $(grep -E '^t = ' "$work/$name.log" | tail -n 1)" | tee -a "$log"
  grep -E "error|warning|wall time" "$work/$name.log" | tail -n 3 | tee -a "$log"
  movie "$name"
}

more() {  # continue NAME from its checkpoint
  local name="$1"
  local t0; t0=$(date +%s)
  local budget; budget=$(left)
  echo "=== ${name}_more: restart $work/$name (limit ${budget} s)" | tee -a "$log"
  mpirun -np 1 "$icedem" restart "$work/$name" > "$work/${name}_more.log" 2>&1 &
  finish "$!" "$budget" restart "$name"; local rc=$?
  cp "$work/$name/history.h5" "$OUT/$name.h5" 2>/dev/null || true
  echo "${name}_more: exit $rc, wall $(( $(date +%s) - t0 )) s; $(grep -E '^t = ' "$work/${name}_more.log" | tail -n 1)" | tee -a "$log"
  movie "$name"
}

# stream LIST: the runs of one comma-separated list, in order.
stream() {
  local r
  for r in ${1//,/ }; do
    case "$r" in
      *_more) more "${r%_more}" ;;
      strip_hybrid) one strip_hybrid inputs/bohai_hybrid.toml "${strip[@]}" --end-time 1.6 ;;
      strip_mc) one strip_mc inputs/bohai_mohr_coulomb.toml "${strip[@]}" --end-time 1.6 ;;
      wt_020) one wt_020 inputs/wind_turbine.toml --set ice.speed=0.2 --set ice.length=15 \
        --set output.snapshot_interval="$snap" --set output.checkpoint_minutes=4 --end-time 20 ;;
      wt_004) one wt_004 inputs/wind_turbine.toml --set ice.speed=0.04 --set ice.length=13 \
        --set output.snapshot_interval="$snap" --set output.checkpoint_minutes=4 --end-time 40 ;;
      wt@*)
        IFS=@ read -r _ v e l <<< "$r"
        one "wt_${v/./}" inputs/wind_turbine.toml --set ice.speed="$v" --set ice.length="$l" \
          --set output.snapshot_interval="$snap" --set output.checkpoint_minutes=4 --end-time "$e" ;;
      wtfeed@*)
        IFS=@ read -r _ v e l c <<< "$r"
        one "wtfeed_${v/./}" inputs/wind_turbine.toml --set ice.speed="$v" --set ice.length="$l" \
          --set ice.feed=true --set ice.clear_downstream="$c" --set output.snapshot_interval="$snap" \
          --set output.checkpoint_minutes=4 --end-time "$e" ;;
      wtcoarse@*)
        IFS=@ read -r _ v e <<< "$r"
        one "wtcoarse_${v/./}" inputs/wind_turbine.toml --set ice.speed="$v" --set ice.length=3 \
          --set ice.width=16.5 --set ice.element_diameter=0.20 --set ice.feed=true \
          --set ice.clear_downstream=5.5 --set pile.gap=0.01 --set output.history_interval=0.005 \
          --set output.snapshot_interval="$snap" --set output.checkpoint_minutes=4 --end-time "$e" ;;
      strip@*)
        IFS=@ read -r _ m d e <<< "$r"
        local f=inputs/bohai_hybrid.toml; [ "$m" = mc ] && f=inputs/bohai_mohr_coulomb.toml
        one "strip_${m}_${d/./}" "$f" "${strip[@]}" --set ice.element_diameter="$d" \
          --set output.checkpoint_minutes=4 --end-time "${e:-3.0}" ;;
      bohai@*)
        IFS=@ read -r _ m e l <<< "$r"
        local f=inputs/bohai_hybrid.toml; [ "$m" = mc ] && f=inputs/bohai_mohr_coulomb.toml
        one "bohai_${m}_${l/./}" "$f" --set ice.length="$l" --set output.history_interval=0.001 \
          --set output.snapshot_interval="$snap" --set output.checkpoint_minutes=4 --end-time "$e" ;;
      bohai_hybrid|bohai_mc)
        local f=inputs/bohai_hybrid.toml; [ "$r" = bohai_mc ] && f=inputs/bohai_mohr_coulomb.toml
        one "$r" "$f" --set pile.gap=0.002 --set ice.ramp_time=0.05 \
          --set output.history_interval=0.001 --set output.snapshot_interval="$snap" \
          --set output.checkpoint_minutes=0 --end-time "${VALIDATION_BOHAI_END:-1.0}" ;;
      *) echo "unknown run '$r' (see the header of $0)" | tee -a "$log" ;;
    esac
  done
}
IFS='|' read -r -a streams <<< "${VALIDATION_RUNS:-strip_hybrid,strip_mc}"
for s in "${streams[@]}"; do stream "$s" & done
wait
echo "batch: $(( $(date +%s) - start )) s" | tee -a "$log"
