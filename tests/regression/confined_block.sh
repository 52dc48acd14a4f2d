#!/usr/bin/env bash
# issue 14: the default time step is stable for every legal damping input in
# the stiffest state the sheet meets, an unbreakable bonded block compressed
# against a wide fixed pile (tests/cases/confined_block.toml), and the
# run-time guard stops a run with one line and exit 1, keeping its history.
#
# Quiet means: no bond of strength 1e12 Pa fails and no element ever moves
# faster than 2 m/s (the guard at run.max_speed_factor 10 x 0.2 m/s with no
# floor, run.max_speed_floor = 0, checked
# at every 1 ms sample and every rebuild, stops the run otherwise). The
# compressed block's elements move at the drift speed, 0.2 m/s, plus the
# elastic waves of the contact (~1 mm/s): 2 m/s is a factor 10 above the
# physical motion, while the instabilities the old step allowed reached
# 383-567 m/s within 20 ms (issue 14). Before the pile contact entered the
# bound, pile.restitution = 0.01 (zeta 5.2 on the pile contact) tripped the
# guard here at 2.9 m/s; it is the last case below.
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; python="$4"
rm -rf "$out"; mkdir -p "$out"
check_quiet() {  # $1: folder
  "$python" - "$1/history.h5" <<'PY'
import sys
import h5py
h = h5py.File(sys.argv[1], "r")["history"]
fails, contacts, fx = h["bond_failures_total"][-1], h["pile_contacts"][:], h["force_x"][:]
assert fails == 0, f"{fails} unbreakable bonds failed: the integration is unstable"
assert contacts.max() > 0 and fx.max() > 0, "the block never pressed on the pile"
# The history's fastest element: the driven rows move at the ice speed V(t) in x from the
# first step (at t = 0 every element is at rest), so it is never slower than that (to
# rounding) after the first row, and the guard (2 m/s) bounds it from above.
vmax, v = h["max_element_speed"][:], h["ice_speed"][:]
assert vmax[0] == 0.0, f"max_element_speed {vmax[0]} at t = 0, where every element is at rest"
assert (vmax[1:] >= v[1:] * (1 - 1e-12)).all(), \
    f"max_element_speed below the ice speed: {(vmax[1:] - v[1:]).min()}"
assert vmax.max() < 2.0, f"max_element_speed {vmax.max()} m/s, above the guard's 2 m/s"
print(f"  quiet: 0 failures, {contacts.max()} elements on the pile, peak Fx {fx.max()/1e3:.1f} kN, "
      f"fastest element {vmax.max():.4g} m/s")
PY
}
run() {  # $1: name, then --set arguments
  local name="$1"; shift
  echo "$name"
  "$icedem" run "$case_file" --out "$out/$name" --quiet --set run.max_speed_factor=10 \
    --set run.max_speed_floor=0 "$@" \
    2> "$out/$name.err" || { cat "$out/$name.err"; echo "FAILED: $name exited non-zero"; exit 1; }
  check_quiet "$out/$name"
}
for e in 0.05 0.15 0.3 0.5 0.9; do run "restitution_$e" --set ice.restitution=$e; done
run "no_bond_damping" --set bond.damping_ratio=0 --set ice.restitution=0.9
run "pile_restitution_0.01" --set pile.restitution=0.01

# The guard: a speed limit below the drift speed (0.5 x 0.2 m/s) must stop
# the run at its first check after the start, on every rank, with one line
# and exit code 1, and leave a readable history with the rows before it.
echo "guard"
set +e
mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2 "$icedem" run "$case_file" \
  --out "$out/guard" --quiet --set run.max_speed_factor=0.5 --set run.max_speed_floor=0 \
  > "$out/guard.out" 2> "$out/guard.err"
code=$?
set -e
lines=$(grep -c "icedem: error:" "$out/guard.err" || true)
[ "$code" = 1 ] || { cat "$out/guard.err"; echo "FAILED: guard exit code $code, expected 1"; exit 1; }
[ "$lines" = 1 ] || { cat "$out/guard.err"; echo "FAILED: $lines error lines, expected 1"; exit 1; }
grep -q "moves at .* m/s, above max(run.max_speed_factor x ice.speed (at least 0.01 m/s), run.max_speed_floor 0 m/s) = 0.1 m/s" "$out/guard.err" ||
  { cat "$out/guard.err"; echo "FAILED: the guard's message"; exit 1; }
if grep -qi "segmentation\|signal 11\|MPI_ABORT\|bad_alloc" "$out/guard.err"; then
  cat "$out/guard.err"; echo "FAILED: not a clean stop"; exit 1
fi
"$python" - "$out/guard/history.h5" <<'PY'
import sys
import h5py
h = h5py.File(sys.argv[1], "r")["history"]
n = len(h["time"])
assert n >= 1, "the history lost its rows"
print(f"  guard: exit 1, one line, history readable with {n} row(s)")
PY
echo "confined block: all quiet at the default step; the guard stops cleanly"
