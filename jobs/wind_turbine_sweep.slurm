#!/bin/bash
# The paper's ice-speed sweep on the wind turbine (Table 2): one array task
# per speed, then `tools/icedem-analyze sweep out/wt_*/history.h5`.
# Sheet length per speed (L >= V t_end + 2 Dp, physics.md §7): 25 m holds
# 60 s up to 0.2 m/s; 0.5 and 1.0 m/s get a longer sheet.
#SBATCH --job-name=icedem-wt
#SBATCH --array=0-4
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=1
#SBATCH --gpus-per-node=1
#SBATCH --time=24:00:00
#SBATCH --signal=USR1@600
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
module load openmpi hdf5/parallel cuda 2>/dev/null || true
SPEEDS=(0.04 0.1 0.2 0.5 1.0)
LENGTHS=(25 25 25 41 71)
V=${SPEEDS[$SLURM_ARRAY_TASK_ID]}
L=${LENGTHS[$SLURM_ARRAY_TASK_ID]}
ICEDEM=${ICEDEM:-$SLURM_SUBMIT_DIR/build/icedem}
OUT=$SLURM_SUBMIT_DIR/out/wt_$V
RESTART=()
# A folder, not a file: the newest checkpoint that verifies (a corrupt one is skipped).
ls "$OUT"/checkpoints/ckpt_*.h5 >/dev/null 2>&1 && RESTART=(--restart "$OUT")
rm -f "$OUT/exit_status"   # only this job's end may speak
srun "$ICEDEM" run "$SLURM_SUBMIT_DIR/inputs/wind_turbine.toml" --backend cuda \
     --set ice.speed=$V --set ice.length=$L --out "$OUT" "${RESTART[@]}" \
     --set output.checkpoint_minutes=30 &
code=0
wait $! || code=$?
# The ranks' own code (OUT/exit_status, written by rank 0) over the
# launcher's: mpirun returns 1 when it was signalled itself.
[ -s "$OUT/exit_status" ] && code=$(cut -d' ' -f1 "$OUT/exit_status")
if [ $code -eq 3 ]; then sbatch --array=$SLURM_ARRAY_TASK_ID "$0"; fi
exit $code
