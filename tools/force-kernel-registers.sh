#!/usr/bin/env bash
# Registers and spills of the CUDA force kernels, per shape, from ptxas -v:
# the local proxy that needs no GPU (docs/benchmarks.md runs 11-13: a change
# to the force body that costs lb4's 128 registers spills can take back what
# it gains, and is seen here before a device call).
#   bash tools/force-kernel-registers.sh [BUILD_DIR]   # default build/, CUDA on
# Compiles cuda/physics_exact.cu once more with -Xptxas -v into a scratch
# object (~20 s); prints one line per force kernel over every owned particle:
# loads (plain, readonly, prefetch kind), launch bounds, registers, spills.
set -euo pipefail
build="${1:-build}"
obj=CMakeFiles/icedem_cuda.dir/cuda/physics_exact.cu.o
cmd=$(cd "$build" && ninja -t commands "$obj" 2>/dev/null | tail -n 1) || true
if [ -z "$cmd" ]; then
  echo "no CUDA build in $build (configure with -DICEDEM_CUDA=ON and build once)" >&2
  exit 1
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# The same command, without the launcher, the dependency file and the
# object path, with ptxas's report.
cmd=$(sed -E 's/^(.* )?([^ ]*\/nvcc) /\2 -Xptxas -v /; s/ -MD -MT [^ ]+ -MF [^ ]+//; s/ -o [^ ]+/ -o '"${scratch//\//\\/}"'\/k.o/' <<< "$cmd")
(cd "$build" && eval "$cmd") > "$scratch/ptxas.txt" 2>&1 || { cat "$scratch/ptxas.txt" >&2; exit 1; }
python3 - "$scratch/ptxas.txt" <<'PY'
import re, sys
cur = None
lines = open(sys.argv[1]).read().split('\n')
for i, l in enumerate(lines):
    m = re.search(r"Compiling entry function '([^']+)'", l)
    if m:
        cur = m.group(1)
    r = re.search(r"Used (\d+) registers", l)
    if not (r and cur and 'ComputeForces' in cur) or 'OverList' in cur:
        continue
    k = re.search(r'PrefetchLoadsILi(\d)', cur)
    loads = 'prefetch %s' % k.group(1) if k else 'readonly' if 'ReadOnlyLoads' in cur else 'plain'
    b = re.search(r'BoundedILi128ELi(\d)E', cur)
    spill = [x.strip() for x in lines[max(0, i - 3):i + 1] if 'spill stores' in x]
    print('%-11s %-5s %3s registers  %s' % (loads, 'lb' + b.group(1) if b else 'none',
                                            r.group(1), spill[-1] if spill else ''))
PY
