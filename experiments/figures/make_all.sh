#!/bin/bash
# The seed paper's figures (Fig. 2a/2b/2c, 3a, 3b/3c) for a synthetic human ROM, a synthetic dog
# and a real recording, for the paper's method (s = 1) and for --method auto, into
# results/figures/<case>/<method>/ with the data each figure is drawn from beside it.
# Run by ./fbm.sh figures (which builds fbm and installs graphviz). Usage: make_all.sh [FBM]
# The real recording's marker positions (static_frame.csv) are only used while drawing and are
# not kept: the recordings are not ours to copy (their derived R^E / R^c matrices and models are).
set -euo pipefail
cd "$(dirname "$0")/../.."
fbm=${1:-build/fbm}
py=/usr/bin/python3
here=experiments/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
data=${FBM_DATA_DIR:-../shared/data/real}

"$fbm" synth --artefacts demo --seed 7 -o "$tmp/human" > /dev/null
"$fbm" synth --body dog --motion gait --artefacts demo --seed 7 -o "$tmp/dog" > /dev/null
cases=("human_rom:$tmp/human/human_rom.c3d:synthetic" "dog_gait:$tmp/dog/dog_gait.c3d:synthetic")
real=btkdata/mocap36.c3d
if [ -f "$data/$real" ]; then
  cases+=("real_mocap36:$data/$real:real")
else
  echo "make_all.sh: $data/$real not found (FBM_DATA_DIR): the real recording's figures are skipped" >&2
fi
for entry in "${cases[@]}"; do
  IFS=: read -r name capture kind <<< "$entry"
  "$fbm" convert "$capture" "$tmp/$name.csv" > /dev/null
  for method in paper auto; do
    out=results/figures/$name/$method
    mkdir -p "$out"
    "$fbm" infer "$capture" --method "$method" -o "$out/model.json" --dot "$out/tree.dot" --matrices "$tmp/m" > /dev/null
    mv "$tmp/m_distance_range.csv" "$out/distance_range.csv"
    mv "$tmp/m_coherence_range.csv" "$out/coherence_range.csv"
    $py $here/static_frame.py "$tmp/$name.csv" "$out/model.json" "$out/static_frame.csv"
    for fig in fig2ab_matrices fig2c_histogram fig3a_tree fig3bc_fbm; do
      (cd $here && $py $fig.py "../../$out")
    done
    [ "$kind" = real ] && rm "$out/static_frame.csv"
    echo "make_all.sh: $out"
  done
done
