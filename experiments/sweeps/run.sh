#!/bin/bash
# The artefact and body sweeps (README "Accuracy against artefacts and bodies"): each spec here but
# the smoke test through fbm sweep into results/sweeps/<name>/, merged with the paired comparison
# of the methods (auto minus paper). Usage: experiments/sweeps/run.sh [FBM]; about 5 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
fbm=${1:-build/fbm}
for spec in experiments/sweeps/*.json; do
  name=$(basename "$spec" .json)
  [ "$name" = smoke ] && continue
  out=results/sweeps/$name
  rm -f "$out"/tasks-*.jsonl "$out"/spec.json
  "$fbm" sweep "$spec" --out "$out" --jobs 2
  "$fbm" sweep merge "$out" -o "$out/table.csv" --pair-by method
done
/usr/bin/python3 experiments/sweeps/plot.py
