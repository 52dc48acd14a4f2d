#!/usr/bin/env bash
# issue 15: `icedem lab` and `icedem calibrate` from the command line: the
# JSON output of the tension strip (its E within 2 % of the homogenised bar,
# docs/calibration.md §2), the HDF5 file it names with the curve and the
# PNG drawn by tools/icedem-lab-plot (or the note that says why not), and
# bad input as one line naming the key with exit code 2.
set -euo pipefail
icedem="$1"; case_file="$2"; out="$3"; python="$4"
rm -rf "$out"; mkdir -p "$out"
"$icedem" lab tension "$case_file" --axis x --json --out "$out" > "$out/tension.json"
"$python" - "$out/tension.json" <<'PY'
import json, os, sys
import h5py
doc = json.load(open(sys.argv[1]))
(r,) = doc["results"]
v = r["values"]
assert r["specimen"] == "tension_x", r["specimen"]
ratio = v["youngs_modulus"] / v["youngs_modulus_bar"]
assert abs(ratio - 1) < 0.02, f"E {v['youngs_modulus']} vs the bar's {v['youngs_modulus_bar']}"
assert v["strength"] > 0 and v["peak_reached"] == 1, v
with h5py.File(r["file"], "r") as f:
    g = f["curves/tension_x"]
    s, e = g["stress_Pa"][()], g["gauge_strain"][()]
    assert g["stress_Pa"].attrs["units"] in (b"Pa", "Pa")
    assert abs(s.max() - v["strength"]) <= 1e-9 * v["strength"], "the curve's peak is the strength"
    assert abs(f["results"].attrs["youngs_modulus"] / v["youngs_modulus"] - 1) < 1e-8
    assert len(e) > 100
png = r["plot"]
assert png.endswith(".png") and os.path.getsize(png) > 10000 or png.startswith("no PNG"), png
print(f"  tension_x: E {v['youngs_modulus']:.4g} Pa = {ratio:.4f} x bar, strength {v['strength']:.4g} Pa, plot {png}")
PY
expect_refusal() {  # $1: text the one line must hold, then the command's arguments
  local want="$1"; shift
  set +e
  "$icedem" "$@" > "$out/refused.out" 2> "$out/refused.err"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "exit $rc, expected 2: $*"; cat "$out/refused.err"; exit 1; }
  # One error line (the machine may add its own noise to stderr: count ours).
  [ "$(grep -c 'icedem: error' "$out/refused.err")" -eq 1 ] ||
    { echo "not one error line: $*"; cat "$out/refused.err"; exit 1; }
  grep 'icedem: error' "$out/refused.err" | grep -q -- "$want" || { echo "no '$want': $(cat "$out/refused.err")"; exit 1; }
}
expect_refusal "specimen = shear" lab shear "$case_file" --out "$out"
expect_refusal "axis = w" lab tension "$case_file" --axis w --out "$out"
expect_refusal "target = strength=2e6" calibrate "$case_file" --target strength=2e6 --out "$out"
expect_refusal "rate" lab tension "$case_file" --rate -1 --out "$out"
echo "lab cli: ok"
