#!/bin/bash
# 2-rank CPU smoke test of a fresh build on a cluster: the demo, shortened,
# and the MPI test binary.
#SBATCH --job-name=icedem-smoke
#SBATCH --nodes=1
#SBATCH --ntasks=2
#SBATCH --time=00:20:00
#SBATCH --output=%x-%j.log
set -euo pipefail
module load openmpi hdf5/parallel 2>/dev/null || true
cd "$SLURM_SUBMIT_DIR"
export OMP_NUM_THREADS=1
srun build/tests/mpi_tests
srun build/icedem run inputs/demo.toml --end-time 0.2 --out out/smoke --overwrite
tools/icedem-analyze out/smoke/history.h5
