#!/usr/bin/env bash
# neighbor.adaptive_skin changes when neighbour lists are rebuilt, never the
# results: on 1, 2 and 3 ranks the history with it is bit for bit the one
# without it (h5diff, no tolerance), and the run rebuilds its lists fewer
# times. The case must throw debris clear of the crushing zone (the tiny
# case at 1 m/s does: 278 rebuilds without, 105 with, at 2 ranks).
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; shift 3
rm -rf "$out"; mkdir -p "$out"
flags=(--allow-run-as-root --oversubscribe --bind-to none)
rebuilds() { grep -Eo '[0-9]+ neighbour rebuilds' "$1" | grep -Eo '^[0-9]+'; }
for np in 1 2 3; do
  for a in true false; do
    mpirun "${flags[@]}" -np "$np" "$icedem" run "$case_file" --set neighbor.adaptive_skin=$a \
      --out "$out/np${np}_$a" "$@" > "$out/log_np${np}_$a.txt" 2>&1 || {
      echo "icedem failed at $np ranks, adaptive_skin = $a:"; tail -n 20 "$out/log_np${np}_$a.txt"; exit 1; }
  done
  h5diff -r "$out/np${np}_false/history.h5" "$out/np${np}_true/history.h5" /history /history \
    > "$out/diff_np$np.txt" || {
    echo "history differs with adaptive_skin at $np ranks:"; head -40 "$out/diff_np$np.txt"; exit 1; }
  on=$(rebuilds "$out/log_np${np}_true.txt"); off=$(rebuilds "$out/log_np${np}_false.txt")
  echo "$np ranks: identical histories; neighbour rebuilds $on with adaptive_skin, $off without"
  # Measured 2.6 times fewer; 1.5 leaves room for other fracture patterns of
  # the same case while an allowance that never widens (equal counts) fails.
  awk -v a="$on" -v b="$off" 'BEGIN { exit !(1.5 * a <= b) }' || {
    echo "adaptive_skin saved too few rebuilds at $np ranks ($on vs $off)"; exit 1; }
done
h5diff -r "$out/np1_false/history.h5" "$out/np3_true/history.h5" /history /history > /dev/null || {
  echo "history with adaptive_skin at 3 ranks differs from 1 rank without"; exit 1; }
failures=$(h5dump -y -d /history/bond_failures_total "$out/np1_true/history.h5" | tr -s ' ,' '\n' | grep -E '^[0-9]+$' | tail -n 1)
echo "bond failures in the compared run: $failures"
[ "$failures" -gt 0 ] || { echo "no bond failed: comparison too weak"; exit 1; }
