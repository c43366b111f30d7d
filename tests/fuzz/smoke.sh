#!/usr/bin/env bash
# A short libFuzzer run of one fbm fuzz target from a fixed seed, as CTest runs it (label fuzz).
#   smoke.sh FUZZER KIND SECONDS FBM SOURCE_DIR
# The seed corpus is built at run time in a temporary folder (removed at the end): captures,
# models and truths that FBM (the fbm binary of the same tree) generates, the committed regression
# inputs of KIND, and for the readers the real recordings under FBM_DATA_DIR (default
# SOURCE_DIR/../shared/data/real; copied, never committed). A crash, a hang (10 s; 30 s for
# infer) or memory use beyond 2.5 GB fails the test; the input is kept in the fuzzer's folder as
# findings/KIND-*, with the command that reproduces it. FBM_FUZZ_ARGS adds libFuzzer options (long runs: results/fuzzing/).
set -euo pipefail
fuzzer=$1 kind=$2 seconds=$3 fbm=$4 src=$5
data=${FBM_DATA_DIR:-$src/../shared/data/real}
work=$(mktemp -d "${TMPDIR:-/tmp}/fbm-fuzz-$kind.XXXXXX")
trap 'rm -rf "$work"' EXIT
corpus=$work/corpus gen=$work/gen
mkdir -p "$corpus" "$gen"

# Small generated inputs: a 12-marker chain (200 frames), a human and a dog (1 s), with artefacts.
"$fbm" synth --body chain --chain-segments 4 --chain-markers 3 --seconds 8 --rate 25 --noise 0.5 --occlusion 0.1 \
       --seed 1 -o "$gen/chain" --write-body "$gen/chain/body.json" > /dev/null
"$fbm" synth --body human --seconds 1 --rate 50 --noise 0.5 --sta 10 --occlusion 0.05 --swaps 1 --ghosts 1 \
       --seed 2 -o "$gen/human" --write-body "$gen/human/body.json" > /dev/null
"$fbm" synth --body dog --motion gait --seconds 1 --rate 50 --seed 3 -o "$gen/dog" --write-body "$gen/dog/body.json" > /dev/null
for b in chain human; do
  c3d=$(ls "$gen/$b"/*.c3d)
  "$fbm" convert "$c3d" "$gen/$b/int.c3d" --c3d-int > /dev/null
  "$fbm" convert "$c3d" "$gen/$b/capture.tsv" > /dev/null
done
real() { [ -d "$data" ] && find "$data" -type f -iname "$1" -size -3M || true; }
case $kind in
  c3d) for f in "$gen"/*/*.c3d; do cp "$f" "$corpus/$(basename "$(dirname "$f")")-$(basename "$f")"; done; real '*.c3d' | while read -r f; do cp "$f" "$corpus/real-$(basename "$f")"; done ;;
  trc) for b in chain human dog; do cp "$gen/$b"/*.trc "$corpus/$b.trc"; done
       real '*.trc' | while read -r f; do cp "$f" "$corpus/real-$(basename "$f")"; done ;;
  tsv) for b in chain human; do cp "$gen/$b/capture.tsv" "$corpus/$b.tsv"; done
       real '*.tsv' | while read -r f; do cp "$f" "$corpus/real-$(basename "$f")"; done ;;
  model_json)
    for b in chain human; do
      c3d=$(ls "$gen/$b"/*_*.c3d | head -1)
      "$fbm" infer "$c3d" --method paper -o "$corpus/$b-paper.json" > /dev/null
      "$fbm" infer "$c3d" --method auto -o "$corpus/$b-auto.json" > /dev/null
    done ;;
  truth_json) for b in chain human dog; do cp "$gen/$b/truth.json" "$corpus/$b-truth.json"; done
              cp "$src"/experiments/04_method_comparison/label_maps/*.json "$corpus"/ ;;
  body_json) for b in chain human dog; do cp "$gen/$b/body.json" "$corpus/$b-body.json"; done ;;
  values_csv)
    "$fbm" infer "$(ls "$gen"/chain/*_*.c3d | head -1)" --matrices "$gen/chain/m" > /dev/null
    for f in "$gen"/chain/m_*.csv; do printf '\002' | cat - "$f" > "$corpus/$(basename "$f")"; done
    printf '\001value\n1.5\n2.5\n\n3\nnan\n40\n41\n42.5\n' > "$corpus/plain.csv" ;;
  infer) cp "$gen"/chain/*_*.c3d "$corpus/chain.c3d"; cp "$gen/chain/capture.tsv" "$corpus/chain.tsv"
         cp "$gen"/chain/*.trc "$corpus/chain.trc" ;;
  *) echo "smoke.sh: unknown kind $kind" >&2; exit 2 ;;
esac
[ -d "$src/tests/data/fuzz/$kind" ] && cp "$src/tests/data/fuzz/$kind"/* "$corpus"/ 2>/dev/null || true
echo "fuzz $kind: $(ls "$corpus" | wc -l) seed inputs, $seconds s from seed 1${FBM_FUZZ_ARGS:+ (then FBM_FUZZ_ARGS, whose -seed wins: $FBM_FUZZ_ARGS)}"

findings=$(dirname "$fuzzer")/findings
mkdir -p "$findings"
max_len=1048576 timeout=10
# An inference under the sanitizers takes up to seconds: a hang is 30 s there.
[ "$kind" = infer ] && max_len=131072 timeout=30
set +e
"$fuzzer" -seed=1 -max_total_time="$seconds" -timeout=$timeout -rss_limit_mb=2560 -max_len=$max_len -print_final_stats=1 \
          -artifact_prefix="$findings/$kind-" ${FBM_FUZZ_ARGS:-} "$corpus" 2>&1 | grep -v -E '^#[0-9]+\s+(NEW|REDUCE|pulse)' | tail -n 60
rc=${PIPESTATUS[0]}
set -e
if [ "$rc" -ne 0 ]; then
  echo "fuzz $kind: FAILED (exit $rc); the input is in $findings (replay: $fuzzer FILE)" >&2
  exit 1
fi
echo "fuzz $kind: no crash, hang or leak in $seconds s"
