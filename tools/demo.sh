#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the demo case on 2 MPI
# ranks (CPU) and writes its analysis and plots to out/demo.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
[ "$(id -u)" = 0 ] && bash tools/install-deps.sh
bash tools/build.sh
root_flags=()
[ "$(id -u)" = 0 ] && root_flags=(--allow-run-as-root)
# --overwrite: running the main job again makes the demo anew.
mpirun "${root_flags[@]}" --oversubscribe -np 2 build/icedem run inputs/demo.toml --out out/demo \
  --overwrite
# Default options: the tool fits its Welch segments to the ~0.6 s steady stage
# (2 pile periods each) and says so. Its verdict for this small sheet on a stiff
# 10 Hz pile is intermittent_contact: a train of separate impacts with the pile
# free about three quarters of the time, not steady crushing (docs/analysis.md 5).
tools/icedem-analyze out/demo/history.h5 --plots out/demo/plots | tee out/demo/analysis.txt
# One picture of the crushed ice (the last snapshot, elements coloured by bond
# damage, the pile drawn); `tools/icedem-render out/demo` without --movie none
# also makes the movie of all 51 snapshots.
tools/icedem-render out/demo --snapshots last --movie none --out out/demo/render
echo "history: out/demo/history.h5, plots: out/demo/plots/, analysis: out/demo/analysis.txt,"
echo "picture: out/demo/render/damage_*.png (the last snapshot)"
