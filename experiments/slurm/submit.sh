#!/bin/bash
# Submits an fbm sweep to Slurm: N array tasks (one shard each), then the merge once all of them
# succeeded. Prints the two job ids. Extra arguments go to the merge (e.g. --pair-by method).
#   experiments/slurm/submit.sh SPEC OUT N [FBM] [merge options]
# Any sbatch option (partition, account, time, cores per task) can be set in the environment:
# SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ... (see `man sbatch`), or by editing the
# #SBATCH lines of sweep.sbatch.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SPEC OUT N [FBM] [merge options]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
spec=$1 out=$2 n=$3 fbm=${4:-build/fbm}
shift $(( $# >= 4 ? 4 : 3 ))
mkdir -p "$out"
array=$(sbatch --parsable --array="1-$n" --output="$out/slurm-%A_%a.out" "$here/sweep.sbatch" "$spec" "$out" "$fbm")
merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" --output="$out/slurm-merge-%j.out" \
  "$here/merge.sbatch" "$out" "$fbm" "$@")
echo "$array $merge"
