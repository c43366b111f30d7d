#!/bin/bash
# Issue 10: auto's joint-axis rule rigid-every against off, paired over 30 captures per condition
# (results/sweeps/axis_markers/<condition>/). Usage: experiments/sweeps/axis_markers/run.sh [FBM]
set -euo pipefail
cd "$(dirname "$0")/../../.."
fbm=${1:-build/fbm}
for spec in experiments/sweeps/axis_markers/*.json; do
  name=$(basename "$spec" .json)
  out=results/sweeps/axis_markers/$name
  rm -f "$out"/tasks-*.jsonl "$out"/spec.json
  "$fbm" sweep "$spec" --out "$out" --jobs 2 2> /dev/null
  "$fbm" sweep merge "$out" -o "$out/table.csv" --pair-by auto-axis-markers > /dev/null
done
echo "| condition | off ARI | rigid-every ARI | difference [95 % CI], p | off F1 | rigid-every F1 | difference [95 % CI] |"
echo "|---|---|---|---|---|---|---|"
for spec in experiments/sweeps/axis_markers/*.json; do
  name=$(basename "$spec" .json)
  /usr/bin/python3 - "$name" <<'PY'
import csv, sys
name = sys.argv[1]
d = "results/sweeps/axis_markers/" + name
cells = {r["auto-axis-markers"]: r for r in csv.DictReader(open(d + "/table.csv"))}
p = {r["score"]: r for r in csv.DictReader(open(d + "/table_paired.csv"))}
f = lambda r, s: "%.3f" % float(r[s + "_mean"])
g = lambda s: "%+.3f [%+.3f, %+.3f]" % (float(p[s]["mean_difference"]), float(p[s]["ci_low"] or 0), float(p[s]["ci_high"] or 0))
print(f"| {name} | {f(cells['off'], 'ari')} | {f(cells['rigid-every'], 'ari')} | {g('ari')}, p {float(p['ari']['p_value']):.2g} | "
      f"{f(cells['off'], 'edge_f1')} | {f(cells['rigid-every'], 'edge_f1')} | {g('edge_f1')} |")
PY
done
