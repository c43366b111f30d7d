#!/bin/bash
# One shard of an fbm sweep per array task: submit with experiments/slurm/submit.sh, or by hand
#   sbatch --array=1-N experiments/slurm/sweep.sbatch SPEC OUT [FBM]
# Shard I of N is array task I of N (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT); --resume
# lets a requeued or resubmitted task continue where it stopped. The task's cores are shared by
# --jobs captures at once.
#SBATCH --job-name=fbm-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=fbm-sweep-%A_%a.out
set -euo pipefail
spec=$1 out=$2 fbm=${3:-build/fbm}
: "${SLURM_ARRAY_TASK_ID:?submit as an array: sbatch --array=1-N}"
"$fbm" sweep "$spec" --out "$out" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
