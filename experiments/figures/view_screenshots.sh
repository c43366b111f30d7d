#!/usr/bin/env bash
# Screenshots of fbm view for results/figures/: the demo's human (auto method, joints, truth)
# and a dog walking (auto method, truth), each taken in Debian's chromium by the browser test's
# driver (tests/view/view_browser_test.cjs) after its checks.
#   experiments/figures/view_screenshots.sh [build/fbm]
set -euo pipefail
cd "$(dirname "$0")/../.."
fbm=${1:-build/fbm}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=results/figures
modules=experiments/fbm/view/node_modules
(cd "$work" && "$OLDPWD/$fbm" demo -o fbm-demo > /dev/null)
NODE_PATH=$modules node tests/view/view_browser_test.cjs "$work/fbm-demo/view.html" "$out/view_human_demo.png" > /dev/null
(cd "$work" && "$OLDPWD/$fbm" synth -o dog --body dog --motion gait --seconds 30 --seed 3 > /dev/null &&
 "$OLDPWD/$fbm" infer dog/dog_gait.c3d --method auto -o dog/model_auto.json > /dev/null &&
 "$OLDPWD/$fbm" view dog/dog_gait.c3d dog/model_auto.json --truth dog/truth.json -o dog/view.html > /dev/null)
NODE_PATH=$modules node tests/view/view_browser_test.cjs "$work/dog/view.html" "$out/view_dog_gait.png" > /dev/null
echo "wrote $out/view_human_demo.png and $out/view_dog_gait.png"
