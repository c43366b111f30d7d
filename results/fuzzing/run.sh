#!/usr/bin/env bash
# Long fuzz runs by hand, one target after another, each for SECONDS (default 400) from seed 1,
# on the corpus tests/fuzz/smoke.sh builds; the log of each goes to results/fuzzing/<target>.log.
#   results/fuzzing/run.sh [SECONDS] [TARGET...]     (after ./fbm.sh test built build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-400}; shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(c3d trc tsv model_json truth_json body_json values_csv infer)
for t in "${targets[@]}"; do
  # Shorter inputs than the smoke runs allow for the text readers: more executions per second.
  args="-print_pcs=0"
  case $t in trc|tsv|values_csv) args="$args -max_len=16384" ;; c3d) args="$args -max_len=65536" ;; esac
  echo "fuzz $t: $seconds s"
  FBM_FUZZ_ARGS="$args" bash tests/fuzz/smoke.sh build-sanitize/tests/fuzz/fuzz_$t "$t" "$seconds" build-sanitize/fbm "$PWD" \
    > "results/fuzzing/$t.log" 2>&1 || echo "fuzz $t: FINDING (see results/fuzzing/$t.log)"
  grep -E "^#[0-9]+\s+DONE|number_of_executed_units|average_exec_per_sec|peak_rss_mb|^fuzz " "results/fuzzing/$t.log" | tail -6
done
