#!/usr/bin/env bash
#SBATCH --job-name=landform-tiles
#SBATCH --array=0-15
#SBATCH --cpus-per-task=16
#SBATCH --mem=16G
#SBATCH --time=01:00:00
# One share of the 64x64-tile world per array task, on a shared file system; merge and verify
# once every task is done (README.md).
set -euo pipefail
landform tiles --range 0..64,0..64 --erosion \
  --part "${SLURM_ARRAY_TASK_ID}/16" --out "world.part${SLURM_ARRAY_TASK_ID}"
