#!/bin/bash
# 2-rank CPU smoke test of a fresh build on a cluster: the MPI test binary,
# the demo shortened to END_TIME (default 0.3 s: first contact at 0.115 s),
# and the analysis of its history.
#   sbatch jobs/smoke_2rank_cpu.slurm                # from the repository root
# The analysis is told its window (--from 0.1, one Welch segment): a 0.2 s
# record has no automatic steady stage (3 pile periods after the load
# builds up), and a 10 Hz pile needs 0.2 s per segment (docs/analysis.md).
# Site-specific (marked SITE): partition/account, module names.
#SBATCH --job-name=icedem-smoke
#SBATCH --nodes=1
#SBATCH --ntasks=2
#SBATCH --time=00:20:00
#SBATCH --open-mode=append
#SBATCH --output=%x-%j.log
##SBATCH --partition=...  --account=...   # SITE
set -euo pipefail
module load openmpi hdf5/parallel 2>/dev/null || true   # SITE: module names
ROOT=${ICEDEM_ROOT:-$SLURM_SUBMIT_DIR}
OUT=${OUT:-$ROOT/out/smoke}
ICEDEM=${ICEDEM:-$ROOT/build/icedem}
MPI_TESTS=${MPI_TESTS:-$ROOT/build/tests/mpi_tests}
source "$ROOT/jobs/icedem_job.sh"
export OMP_NUM_THREADS=1
srun --mpi="$ICEDEM_SRUN_MPI" "$MPI_TESTS"
srun --mpi="$ICEDEM_SRUN_MPI" "$ICEDEM" run "$ROOT/inputs/demo.toml" \
     --end-time "${END_TIME:-0.3}" --out "$OUT" --overwrite --quiet
"$ROOT/tools/icedem-analyze" "$OUT/history.h5" --from 0.1 --segments 1
