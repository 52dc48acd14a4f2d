#!/usr/bin/env bash
# The history of a run with crushing, bond failures and migrations is bit for
# bit the same on 1, 2 and 3 ranks (h5diff with no tolerance), and on 2 ranks
# with and without the ghost refresh overlapped with the forces.
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; shift 3
extra=("$@")   # e.g. --end-time 0.2
rm -rf "$out"; mkdir -p "$out"
flags=(--allow-run-as-root --oversubscribe --bind-to none)
for np in 1 2 3; do
  mpirun "${flags[@]}" -np "$np" "$icedem" run "$case_file" --out "$out/np$np" --quiet "${extra[@]}"
done
# The ghost refresh overlapped with the interior forces (the default) and
# not (ICEDEM_GHOST_OVERLAP=0): both paths of the multi-rank step.
ICEDEM_GHOST_OVERLAP=0 mpirun "${flags[@]}" -x ICEDEM_GHOST_OVERLAP -np 2 "$icedem" run "$case_file" \
  --out "$out/np2_serial" --quiet "${extra[@]}"
for np in 2 3 2_serial; do
  h5diff -r "$out/np1/history.h5" "$out/np$np/history.h5" /history /history > "$out/diff_np$np.txt" || {
    echo "history differs between 1 and $np ranks:"; head -40 "$out/diff_np$np.txt"; exit 1; }
done
# The run must contain what makes the comparison meaningful.
failures=$(h5dump -y -d /history/bond_failures_total "$out/np1/history.h5" | tr -s ' ,' '\n' | grep -E '^[0-9]+$' | tail -n 1)
echo "bond failures in the compared run: $failures"
[ "$failures" -gt 0 ] || { echo "no bond failed: comparison too weak"; exit 1; }
echo "1, 2 and 3 ranks: identical histories"
