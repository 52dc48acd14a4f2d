#!/bin/bash
# The paper's ice-speed sweep on the wind turbine (Table 2): one array task
# per speed, then `tools/icedem-analyze sweep out/wt_*/history.h5`.
# Sheet length per speed (L >= V t_end + 2 Dp, physics.md §7): 25 m holds
# 60 s up to 0.2 m/s; 0.5 and 1.0 m/s get a longer sheet.
#   sbatch jobs/wind_turbine_sweep.slurm             # from the repository root
#   END_TIME=10 sbatch --array=0,4 jobs/wind_turbine_sweep.slurm   # 10 s, two speeds
#   SPEEDS="0.5 1" LENGTHS="0.5 0.5" CASE=tests/cases/tiny.toml END_TIME=0.02 \
#     BACKEND=cpu sbatch --array=0-1 jobs/wind_turbine_sweep.slurm   # what CI runs
# Each task writes out/wt_<speed> (OUT_PREFIX=out/wt_ by default), checkpoints
# every 30 min, requeues itself on exit 3 (jobs/icedem_job.sh), and keeps no
# final checkpoint (FINAL_CHECKPOINT=1 keeps it). BACKEND=cpu: the CPU backend.
# Site-specific (marked SITE): the GPU request (--gpus-per-node here; some
# sites want --gres=gpu:1 or a GPU partition: without a gpu generic resource
# on the cluster sbatch rejects the job at once), partition/account, modules.
#SBATCH --job-name=icedem-wt
#SBATCH --array=0-4
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=1
#SBATCH --gpus-per-node=1            # SITE: or --gres=gpu:1, -p gpu
#SBATCH --time=24:00:00
#SBATCH --signal=USR1@600            # to every task, 10 min before the limit: checkpoint, exit 3
#                                    # (a --time under 10 min needs a smaller lead, e.g. --signal=USR1@60,
#                                    # or the job is signalled at once, and again after each requeue)
#SBATCH --requeue                    # exit 3 requeues the task (jobs/icedem_job.sh)
#SBATCH --open-mode=append           # a requeued task appends to its log
#SBATCH --output=%x-%A_%a.log
##SBATCH --partition=...  --account=...   # SITE
set -euo pipefail
module load openmpi hdf5/parallel cuda 2>/dev/null || true   # SITE: module names
ROOT=${ICEDEM_ROOT:-$SLURM_SUBMIT_DIR}
read -r -a speeds <<< "${SPEEDS:-0.04 0.1 0.2 0.5 1.0}"
read -r -a lengths <<< "${LENGTHS:-25 25 25 41 71}"
i=$SLURM_ARRAY_TASK_ID
if [ "$i" -ge "${#speeds[@]}" ] || [ "${#lengths[@]}" -ne "${#speeds[@]}" ]; then
  echo "job: array index $i: SPEEDS has ${#speeds[@]} entries, LENGTHS ${#lengths[@]}; give one length per speed and --array=0-$((${#speeds[@]} - 1))" >&2
  exit 2
fi
V=${speeds[$i]}
L=${lengths[$i]}
ICEDEM=${ICEDEM:-$ROOT/build/icedem}
CASE=${CASE:-$ROOT/inputs/wind_turbine.toml}
OUT=${OUT_PREFIX:-$ROOT/out/wt_}$V
source "$ROOT/jobs/icedem_job.sh"
export OMP_NUM_THREADS=1
icedem_start_args
icedem_step "$ICEDEM" run "$CASE" --backend "${BACKEND:-cuda}" \
     --set ice.speed="$V" --set ice.length="$L" --out "$OUT" "${START_ARGS[@]}" \
     --set output.checkpoint_minutes="${CHECKPOINT_MINUTES:-30}"
icedem_end
