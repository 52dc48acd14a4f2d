#!/usr/bin/env bash
# The AVX2 build of the CPU sweep (src/cpu/fused_sweep_avx2.cpp) may define
# one global symbol, fusedSweepAvx2, and no weak one: a weak copy of an
# inline function built for AVX2 could be the one the linker keeps for the
# whole binary, which would then fault on a processor without AVX2 (the
# file's header says why it is built with -fno-weak). Fails naming each
# other global or weak symbol the object defines.
#   avx2_sweep_symbols.sh NM OBJECT...
set -uo pipefail
nm_bin="$1"; shift
[ $# -gt 0 ] || { echo "no object file given" >&2; exit 2; }
status=0
for obj in "$@"; do
  listing=$("$nm_bin" -C --defined-only "$obj") || { echo "nm failed on $obj" >&2; exit 2; }
  # Types: upper case = global (T, D, B, R), W/V weak, u unique global.
  bad=$(echo "$listing" | awk '$2 ~ /^[A-Zu]$/' | grep -v ' T icedem::fusedSweepAvx2(')
  entry=$(echo "$listing" | grep -c ' T icedem::fusedSweepAvx2(')
  echo "$obj: $(echo "$listing" | wc -l) defined symbols, entry point found: $entry"
  if [ "$entry" != 1 ]; then echo "FAIL: icedem::fusedSweepAvx2 is not defined once as a global function"; status=1; fi
  if [ -n "$bad" ]; then echo "FAIL: global or weak symbols besides the entry point:"; echo "$bad"; status=1; fi
done
[ $status = 0 ] && echo "PASS: the AVX2 sweep exports its entry point only"
exit $status
