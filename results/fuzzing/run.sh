#!/usr/bin/env bash
# Long fuzz runs by hand, one target after another, each for SECONDS (default 400) from seed
# FBM_FUZZ_SEED (default 1; another seed takes other paths than the runs before), on the corpus
# tests/fuzz/smoke.sh builds; the log of each goes to results/fuzzing/<target>.log, or to
# <target>.<FBM_FUZZ_LOG>.log when FBM_FUZZ_LOG is set. FBM_FUZZ_TIMEOUT (seconds per input, the
# smoke runs' 10 by default) for runs at low priority beside other work, where a starved input
# would otherwise be reported as a hang.
#   results/fuzzing/run.sh [SECONDS] [TARGET...]     (after ./fbm.sh test built build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-400}; shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(c3d trc tsv model_json truth_json body_json values_csv infer)
for t in "${targets[@]}"; do
  # Shorter inputs than the smoke runs allow for the text readers: more executions per second.
  args="-print_pcs=0 -seed=${FBM_FUZZ_SEED:-1}${FBM_FUZZ_TIMEOUT:+ -timeout=$FBM_FUZZ_TIMEOUT}"
  case $t in trc|tsv|values_csv) args="$args -max_len=16384" ;; c3d) args="$args -max_len=65536" ;; esac
  log="results/fuzzing/$t${FBM_FUZZ_LOG:+.$FBM_FUZZ_LOG}.log"
  echo "fuzz $t: $seconds s"
  FBM_FUZZ_ARGS="$args" bash tests/fuzz/smoke.sh build-sanitize/tests/fuzz/fuzz_$t "$t" "$seconds" build-sanitize/fbm "$PWD" \
    > "$log" 2>&1 || echo "fuzz $t: FINDING (see $log)"
  grep -E "^#[0-9]+\s+DONE|number_of_executed_units|average_exec_per_sec|peak_rss_mb|^fuzz " "$log" | tail -6
done
