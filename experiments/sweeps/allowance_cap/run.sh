#!/bin/bash
# Issue 10: auto's allowance capped by the largest nearest-partner R^E against the prior alone, paired over 30 captures per condition
# (results/sweeps/allowance_cap/<condition>/). Usage: experiments/sweeps/allowance_cap/run.sh [FBM]
set -euo pipefail
cd "$(dirname "$0")/../../.."
fbm=${1:-build/fbm}
for spec in experiments/sweeps/allowance_cap/*.json; do
  name=$(basename "$spec" .json)
  out=results/sweeps/allowance_cap/$name
  rm -f "$out"/tasks-*.jsonl "$out"/spec.json
  "$fbm" sweep "$spec" --out "$out" --jobs 2 2> /dev/null
  "$fbm" sweep merge "$out" -o "$out/table.csv" --pair-by auto-allowance-cap > /dev/null
done
echo "| condition | prior ARI | capped ARI | difference [95 % CI], p | prior F1 | capped F1 | difference [95 % CI] |"
echo "|---|---|---|---|---|---|---|"
for spec in experiments/sweeps/allowance_cap/*.json; do
  name=$(basename "$spec" .json)
  /usr/bin/python3 - "$name" <<'PY'
import csv, sys
name = sys.argv[1]
d = "results/sweeps/allowance_cap/" + name
cells = {r["auto-allowance-cap"]: r for r in csv.DictReader(open(d + "/table.csv"))}
p = {r["score"]: r for r in csv.DictReader(open(d + "/table_paired.csv"))}
f = lambda r, s: "%.3f" % float(r[s + "_mean"])
g = lambda s: "%+.3f [%+.3f, %+.3f]" % (float(p[s]["mean_difference"]), float(p[s]["ci_low"] or 0), float(p[s]["ci_high"] or 0))
print(f"| {name} | {f(cells['false'], 'ari')} | {f(cells['true'], 'ari')} | {g('ari')}, p {float(p['ari']['p_value']):.2g} | "
      f"{f(cells['false'], 'edge_f1')} | {f(cells['true'], 'edge_f1')} | {g('edge_f1')} |")
PY
done
