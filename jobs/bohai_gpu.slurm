#!/bin/bash
# The Bohai case on GPUs: one MPI rank per GPU (ranks bind to GPUs by
# node-local rank). Build with -DICEDEM_CUDA=ON (docs/gpu.md). With a
# CUDA-aware MPI add --set run.cuda_aware_mpi=true (the run refuses it when
# the MPI library is not CUDA-aware).
#   sbatch jobs/bohai_gpu.slurm                      # from the repository root
#   END_TIME=2 sbatch --time=00:30:00 jobs/bohai_gpu.slurm
# BACKEND=cpu runs the same job on the CPU backend (the CI's one-node SLURM,
# which has no GPU). Variables: jobs/icedem_job.sh.
# Site-specific (marked SITE): the GPU request (--gpus-per-node here; some
# sites want --gres=gpu:4 or a GPU partition: without a gpu generic resource
# on the cluster sbatch rejects the job at once), partition/account, modules.
#SBATCH --job-name=icedem-bohai-gpu
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=4
#SBATCH --gpus-per-node=4            # SITE: or --gres=gpu:4, -p gpu
#SBATCH --cpus-per-task=8
#SBATCH --time=08:00:00
#SBATCH --signal=USR1@600            # to every task, 10 min before the limit: checkpoint, exit 3
#                                    # (a --time under 10 min needs a smaller lead, e.g. --signal=USR1@60,
#                                    # or the job is signalled at once, and again after each requeue)
#SBATCH --requeue                    # exit 3 requeues the job (jobs/icedem_job.sh)
#SBATCH --open-mode=append           # a requeued run appends to the log
#SBATCH --output=%x-%j.log
##SBATCH --partition=...  --account=...   # SITE
set -euo pipefail
module load openmpi hdf5/parallel cuda 2>/dev/null || true   # SITE: module names
ROOT=${ICEDEM_ROOT:-$SLURM_SUBMIT_DIR}
ICEDEM=${ICEDEM:-$ROOT/build/icedem}
CASE=${CASE:-$ROOT/inputs/bohai_hybrid.toml}
OUT=${OUT:-$ROOT/out/bohai_hybrid_gpu}
source "$ROOT/jobs/icedem_job.sh"
export OMP_NUM_THREADS=1
icedem_start_args
icedem_step "$ICEDEM" run "$CASE" --backend "${BACKEND:-cuda}" --out "$OUT" "${START_ARGS[@]}" \
     --set output.checkpoint_minutes="${CHECKPOINT_MINUTES:-30}"
icedem_end
