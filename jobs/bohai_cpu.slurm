#!/bin/bash
# The paper's Bohai JZ9-3 case on CPU nodes: one MPI rank per core, slabs
# along x (594,000 elements: up to ~350 ranks at the ghost width 5.4 cm; the
# load balance keeps the busiest rank within ~10 % of the mean).
#SBATCH --job-name=icedem-bohai
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=USR1@600            # to every task, 10 min before the limit: checkpoint, exit 3
#SBATCH --output=%x-%j.log
set -euo pipefail
module load openmpi hdf5/parallel 2>/dev/null || true   # site-specific names
ICEDEM=${ICEDEM:-$SLURM_SUBMIT_DIR/build/icedem}
CASE=${CASE:-$SLURM_SUBMIT_DIR/inputs/bohai_hybrid.toml}   # or bohai_mohr_coulomb.toml
OUT=${OUT:-$SLURM_SUBMIT_DIR/out/bohai_hybrid}
export OMP_NUM_THREADS=1
RESTART=()
# A folder, not a file: the newest checkpoint that verifies (a corrupt one is skipped).
ls "$OUT"/checkpoints/ckpt_*.h5 >/dev/null 2>&1 && RESTART=(--restart "$OUT")
rm -f "$OUT/exit_status"   # only this job's end may speak
srun "$ICEDEM" run "$CASE" --out "$OUT" "${RESTART[@]}" \
     --set output.checkpoint_minutes=60 &
code=0
wait $! || code=$?
# The ranks' own code (OUT/exit_status, written by rank 0) over the
# launcher's: mpirun returns 1 when it was signalled itself.
[ -s "$OUT/exit_status" ] && code=$(cut -d' ' -f1 "$OUT/exit_status")
# Exit code 3: stopped by the signal after writing a checkpoint: resubmit.
if [ $code -eq 3 ]; then sbatch "$0"; fi
exit $code
