#!/usr/bin/env bash
# The history of a run with crushing, bond failures and migrations is bit for
# bit the same on 1, 2 and 3 ranks (h5diff with no tolerance), and on 2 ranks
# with and without the ghost refresh overlapped with the forces.
# The comparison means something only if the runs contain what can go wrong
# between rank counts, so the script checks it in the runs it compares: pile
# contact and bond failures (the 1-rank history; the others equal it), and on
# every multi-rank run neighbour rebuilds and particles migrating between
# slabs. A case or an end time too short for any of these fails the test.
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; shift 3
extra=("$@")   # e.g. --end-time 0.05 --set pile.gap=0.002
rm -rf "$out"; mkdir -p "$out"
flags=(--allow-run-as-root --oversubscribe --bind-to none)
count() {  # count LOG 'TEXT': the number printed before TEXT in the run summary
  grep -Eo "[0-9]+ $2" "$1" | grep -Eo '^[0-9]+' | tail -n 1
}
run() {  # run NAME NP [mpirun options...]: one run, its summary in NAME.log
  local name="$1" np="$2"; shift 2
  mpirun "${flags[@]}" "$@" -np "$np" "$icedem" run "$case_file" \
    --out "$out/$name" --set output.progress_seconds=1e9 "${extra[@]}" > "$out/$name.log" 2>&1 || {
    echo "icedem failed ($name):"; tail -n 20 "$out/$name.log"; exit 1; }
  local rebuilds migrations
  rebuilds=$(count "$out/$name.log" 'neighbour rebuilds')
  migrations=$(count "$out/$name.log" 'particle migrations')
  echo "$name: $rebuilds neighbour rebuilds, $migrations particle migrations"
  # The count includes the build at setup: more than one means lists were
  # rebuilt (and particles migrated) during the run.
  [ "${rebuilds:-0}" -gt 1 ] || { echo "$name: no neighbour rebuild: comparison too weak"; exit 1; }
  if [ "$np" -gt 1 ]; then
    [ "${migrations:-0}" -gt 0 ] || { echo "$name: no particle changed rank: comparison too weak"; exit 1; }
  fi
}
for np in 1 2 3; do run "np$np" "$np"; done
# The ghost refresh overlapped with the interior forces (the default) and
# not (ICEDEM_GHOST_OVERLAP=0): both paths of the multi-rank step.
ICEDEM_GHOST_OVERLAP=0 run np2_serial 2 -x ICEDEM_GHOST_OVERLAP
for np in 2 3 2_serial; do
  h5diff -r "$out/np1/history.h5" "$out/np$np/history.h5" /history /history > "$out/diff_np$np.txt" || {
    echo "history differs between 1 and $np ranks:"; head -40 "$out/diff_np$np.txt"; exit 1; }
done
last() { h5dump -y -d "/history/$1" "$out/np1/history.h5" | tr -s ' ,' '\n' | grep -E '^[0-9]+$' | sort -n | tail -n 1; }
failures=$(last bond_failures_total)
contacts=$(last pile_contacts)
echo "compared run: $failures bond failures, up to $contacts particles on the pile"
[ "$failures" -gt 0 ] || { echo "no bond failed: comparison too weak"; exit 1; }
[ "$contacts" -gt 0 ] || { echo "the ice never reached the pile: comparison too weak"; exit 1; }
echo "1, 2 and 3 ranks: identical histories"
