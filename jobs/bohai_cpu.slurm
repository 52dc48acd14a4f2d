#!/bin/bash
# The paper's Bohai JZ9-3 case on CPU nodes: one MPI rank per core, slabs
# along x (594,000 elements: up to ~350 ranks at the ghost width 5.4 cm; the
# load balance keeps the busiest rank within ~10 % of the mean).
#   sbatch jobs/bohai_cpu.slurm                      # from the repository root
#   CASE=inputs/bohai_mohr_coulomb.toml OUT=out/bohai_mc sbatch jobs/bohai_cpu.slurm
#   END_TIME=2 sbatch --time=02:00:00 jobs/bohai_cpu.slurm   # a shorter run
# Command-line options override the #SBATCH lines below and are kept when the
# job requeues itself. Variables: jobs/icedem_job.sh.
# Site-specific (marked SITE): partition/account (-p, -A), module names.
#SBATCH --job-name=icedem-bohai
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=USR1@600            # to every task, 10 min before the limit: checkpoint, exit 3
#                                    # (a --time under 10 min needs a smaller lead, e.g. --signal=USR1@60,
#                                    # or the job is signalled at once, and again after each requeue)
#SBATCH --requeue                    # exit 3 requeues the job (jobs/icedem_job.sh)
#SBATCH --open-mode=append           # a requeued run appends to the log
#SBATCH --output=%x-%j.log
##SBATCH --partition=...  --account=...   # SITE
set -euo pipefail
module load openmpi hdf5/parallel 2>/dev/null || true   # SITE: module names
ROOT=${ICEDEM_ROOT:-$SLURM_SUBMIT_DIR}
ICEDEM=${ICEDEM:-$ROOT/build/icedem}
CASE=${CASE:-$ROOT/inputs/bohai_hybrid.toml}   # or bohai_mohr_coulomb.toml
OUT=${OUT:-$ROOT/out/bohai_hybrid}
source "$ROOT/jobs/icedem_job.sh"
export OMP_NUM_THREADS=1
icedem_start_args
icedem_step "$ICEDEM" run "$CASE" --out "$OUT" "${START_ARGS[@]}" \
     --set output.checkpoint_minutes="${CHECKPOINT_MINUTES:-60}"
icedem_end
