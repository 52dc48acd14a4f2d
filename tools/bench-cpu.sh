#!/usr/bin/env bash
# CPU benchmarks: particle-steps per second of the demo and the Bohai case on
# 1 and 2 MPI ranks (one thread each), with rank 0's split of the step time.
# --peers: instead, the per-core comparison with Yade and ESyS-Particle
# (issue 17 item 4): the bonded sheet of inputs/peer_sheet.toml at 5,850 and
# 54,940 elements on one core, icedem and each peer installed (tools/peers/)
# in turn, REPS rounds interleaved, the median of each printed, then icedem
# over the best peer on each sheet.
# Usage: tools/bench-cpu.sh [--peers [REPS]] [build/icedem]. Record results
# with the machine in docs/benchmarks.md.
set -euo pipefail
peers=0 reps=3
if [ "${1:-}" = "--peers" ]; then
  peers=1
  shift
  if [[ "${1:-}" =~ ^[0-9]+$ ]]; then reps="$1"; shift; fi
fi
icedem="${1:-build/icedem}"
here="$(cd "$(dirname "$0")" && pwd)"
flags=(--oversubscribe --bind-to core)
[ "$(id -u)" = 0 ] && flags+=(--allow-run-as-root)
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"

if [ "$peers" = 0 ]; then
  for spec in "inputs/demo.toml 3000" "inputs/bohai_hybrid.toml 30"; do
    set -- $spec
    for np in 1 2; do
      echo "== $1, $np rank(s), $2 steps"
      OMP_NUM_THREADS=1 mpirun "${flags[@]}" -x OMP_NUM_THREADS -np "$np" "$icedem" bench "$1" --steps "$2"
    done
  done
  exit 0
fi

# --- Per core against the peers: one core each, interleaved rounds. ---------
# sheet: label, lattice columns rows layers, icedem overrides, timed steps.
sheets=("5850 65 45 2 - 500" "54940 205 134 2 ice.length=9.02,ice.width=4.94 60")
have_yade=0 have_esys=0
command -v yade > /dev/null && have_yade=1
command -v esysparticle > /dev/null && have_esys=1
[ "$have_yade" = 1 ] || echo "yade not installed (apt-get install yade): skipped"
[ "$have_esys" = 1 ] || echo "esysparticle not installed (apt-get install esys-particle): skipped"
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
rate() { grep -m1 'particle-steps/s:' | awk '{print $2}'; }
cpurate() { grep -m1 'per processor second' | awk '{print $(NF-4)}'; }
declare -A runs cpus
record() {  # code, sheet, output: the wall rate and, where printed, the processor-time rate
  local r c
  r=$(rate <<< "$3")
  c=$(cpurate <<< "$3" || true)
  runs[$1_$2]+="$r "
  [ -z "$c" ] || cpus[$1_$2]+="$c "
  echo "round $k, $2 elements: $1 $r particle-steps/s${c:+, $c per processor second}"
}
for ((k = 1; k <= reps; ++k)); do
  for spec in "${sheets[@]}"; do
    read -r n nx ny nz over steps <<< "$spec"
    sets=()
    if [ "$over" != - ]; then
      IFS=, read -r -a kv <<< "$over"
      for x in "${kv[@]}"; do sets+=(--set "$x"); done
    fi
    record icedem "$n" "$(OMP_NUM_THREADS=1 "$icedem" bench inputs/peer_sheet.toml --steps "$steps" ${sets[@]+"${sets[@]}"} 2>/dev/null)"
    if [ "$have_yade" = 1 ]; then
      record yade "$n" "$(cd /tmp && yade -j1 -n -x "$here/peers/yade_sheet.py" "$nx" "$ny" "$nz" "$steps" 2>/dev/null)"
    fi
    if [ "$have_esys" = 1 ]; then
      # ESyS-Particle runs a master and one worker: the worker does the work.
      record esys "$n" "$(cd /tmp && mpirun "${flags[@]}" -np 2 esysparticle "$here/peers/esys_sheet.py" "$nx" "$ny" "$nz" "$((steps / 10))" 2>/dev/null)"
    fi
  done
done
echo "medians of $reps (particle-steps/s, one core):"
for spec in "${sheets[@]}"; do
  read -r n _ <<< "$spec"
  for code in icedem yade esys; do
    [ -n "${runs[${code}_$n]:-}" ] || continue
    line="  $n elements, $code: $(tr ' ' '\n' <<< "${runs[${code}_$n]}" | grep . | median) particle-steps/s"
    [ -z "${cpus[${code}_$n]:-}" ] || line+=", $(tr ' ' '\n' <<< "${cpus[${code}_$n]}" | grep . | median) per processor second"
    echo "$line"
  done
done
# Item 4 of issue 17 asks icedem per core against the best peer: the ratio of
# the wall-rate medians (the figure ESyS-Particle reports too).
for spec in "${sheets[@]}"; do
  read -r n _ <<< "$spec"
  [ -n "${runs[icedem_$n]:-}" ] || continue
  mine=$(tr ' ' '\n' <<< "${runs[icedem_$n]}" | grep . | median)
  best=0 best_code=""
  for code in yade esys; do
    [ -n "${runs[${code}_$n]:-}" ] || continue
    m=$(tr ' ' '\n' <<< "${runs[${code}_$n]}" | grep . | median)
    if awk -v a="$m" -v b="$best" 'BEGIN{exit !(a > b)}'; then best=$m; best_code=$code; fi
  done
  [ -n "$best_code" ] || continue
  echo "  $n elements: icedem / best peer ($best_code) = $(awk -v a="$mine" -v b="$best" 'BEGIN{printf "%.2f", a / b}')"
done
