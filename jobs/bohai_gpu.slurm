#!/bin/bash
# The Bohai case on GPUs: one MPI rank per GPU (ranks bind to GPUs by
# node-local rank). Build with -DICEDEM_CUDA=ON (docs/gpu.md). With a
# CUDA-aware MPI add --set run.cuda_aware_mpi=true (the run refuses it when
# the MPI library is not CUDA-aware).
#SBATCH --job-name=icedem-bohai-gpu
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=4
#SBATCH --gpus-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=08:00:00
#SBATCH --signal=USR1@600
#SBATCH --output=%x-%j.log
set -euo pipefail
module load openmpi hdf5/parallel cuda 2>/dev/null || true
ICEDEM=${ICEDEM:-$SLURM_SUBMIT_DIR/build/icedem}
CASE=${CASE:-$SLURM_SUBMIT_DIR/inputs/bohai_hybrid.toml}
OUT=${OUT:-$SLURM_SUBMIT_DIR/out/bohai_hybrid_gpu}
RESTART=()
# A folder, not a file: the newest checkpoint that verifies (a corrupt one is skipped).
ls "$OUT"/checkpoints/ckpt_*.h5 >/dev/null 2>&1 && RESTART=(--restart "$OUT")
rm -f "$OUT/exit_status"   # only this job's end may speak
srun "$ICEDEM" run "$CASE" --backend cuda --out "$OUT" "${RESTART[@]}" \
     --set output.checkpoint_minutes=30 &
code=0
wait $! || code=$?
# The ranks' own code (OUT/exit_status, written by rank 0) over the
# launcher's: mpirun returns 1 when it was signalled itself.
[ -s "$OUT/exit_status" ] && code=$(cut -d' ' -f1 "$OUT/exit_status")
if [ $code -eq 3 ]; then sbatch "$0"; fi
exit $code
