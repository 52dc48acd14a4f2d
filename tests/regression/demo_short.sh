#!/usr/bin/env bash
# Regression on the demo case on 2 ranks, shortened: after first contact the
# ice force rises, the pile moves in +x, bonds fail. The pile 2 mm ahead of
# the sheet (instead of one D) and a 0.01 s ramp bring the first contact from
# 0.115 s to ~0.01 s, so 0.12 s (12,800 steps instead of 26,700 to 0.25 s)
# holds ~0.11 s of contact, one period of the 10 Hz pile: the checks below
# see the same phase of the run as before.
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; python="$4"
rm -rf "$out"
mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2 "$icedem" run "$case_file" \
  --out "$out" --end-time 0.12 --set pile.gap=0.002 --set ice.ramp_time=0.01 \
  --set output.snapshot_interval=0 --quiet
"$python" - "$out/history.h5" <<'PY'
import sys
import h5py
import numpy as np
h = h5py.File(sys.argv[1], "r")["history"]
t, fx, x = h["time"][:], h["force_x"][:], h["pile_x"][:]
contacts, fails = h["pile_contacts"][:], h["bond_failures_total"][:]
touch = np.nonzero(contacts > 0)[0]
assert touch.size > 0, "the ice never reached the pile"
first = t[touch[0]]
before = np.abs(fx[t < first]).max() if np.any(t < first) else 0.0
after = fx[t >= first]
print(f"first contact at {first:.4f} s, peak Fx {after.max()/1e3:.2f} kN, "
      f"pile x max {x.max()*1e3:.3f} mm, bonds failed {fails[-1]}")
assert before == 0.0, "a force on the pile before first contact"
# The load after contact must rise well above zero: mean over the contact
# phase of at least 1 kN (a 0.07 m sheet crushing over 0.2 m at MPa-level
# pressures gives tens of kN; 1 kN only rules out a stalled run).
assert after.mean() > 1e3, f"mean load after contact {after.mean():.1f} N"
# The pile rings at 10 Hz about a displaced mean: its mean over the contact
# phase is in +x (the ice pushes it), whatever the phase at the end.
assert x[t >= first].mean() > 0 and x.max() > 0, "the pile did not move in +x"
assert fails[-1] > 0, "no bond failed"
PY
