#!/bin/bash
# Experiment 05: the paper's s swept (README "Experiments"). Runs every condition's spec through
# fbm sweep into results/05_s_sweep/<condition>/, merges each, then draws the heat maps.
# Usage: experiments/05_s_sweep/run.sh [FBM] (default build/fbm); about 3 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
fbm=${1:-build/fbm}
for spec in experiments/05_s_sweep/*.json; do
  name=$(basename "$spec" .json)
  out=results/05_s_sweep/$name
  rm -f "$out"/tasks-*.jsonl "$out"/spec.json
  "$fbm" sweep "$spec" --out "$out" --jobs 2
  "$fbm" sweep merge "$out" -o "$out/table.csv"
done
/usr/bin/python3 experiments/05_s_sweep/heatmaps.py
