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
last=$(ls -1 "$OUT"/checkpoints/ckpt_*.h5 2>/dev/null | tail -n 1 || true)
[ -n "$last" ] && RESTART=(--restart "$last")
srun "$ICEDEM" run "$CASE" --backend cuda --out "$OUT" "${RESTART[@]}" \
     --set output.checkpoint_minutes=30 &
wait $!
code=$?
if [ $code -eq 3 ]; then sbatch "$0"; fi
exit $code
