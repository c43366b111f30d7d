#!/bin/bash
# The merge of an fbm sweep, after its shards (submit.sh makes it depend on the array):
#   sbatch --dependency=afterok:ARRAY_JOB experiments/slurm/merge.sbatch OUT [FBM] [merge options]
#SBATCH --job-name=fbm-sweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=fbm-sweep-merge-%j.out
set -euo pipefail
out=$1 fbm=${2:-build/fbm}
shift $(( $# >= 2 ? 2 : 1 ))
"$fbm" sweep merge "$out" -o "$out/table.csv" "$@"
