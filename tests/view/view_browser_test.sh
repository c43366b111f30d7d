#!/usr/bin/env bash
# fbm view in a real browser (CTest label browser): the demo's page (a human, auto's groups,
# joints, truth) and a dog's (auto's groups, truth), each opened in Debian's chromium headless by
# view_browser_test.cjs through playwright-core. Skips (exit 77) without node, playwright-core or
# chromium. FBM_VIEW_SCREENSHOTS=DIR keeps the screenshots there (results/figures/ holds them).
#   view_browser_test.sh FBM SOURCE_DIR
set -euo pipefail
fbm=$1
src=$2
modules=$src/experiments/fbm/view/node_modules
command -v node > /dev/null || { echo "SKIP: node not found (apt install nodejs npm)"; exit 77; }
[ -d "$modules/playwright-core" ] || { echo "SKIP: no playwright-core in $modules (npm ci --prefix experiments/fbm/view)"; exit 77; }
[ -x "${FBM_CHROMIUM:-/usr/bin/chromium}" ] || { echo "SKIP: no chromium (apt install chromium)"; exit 77; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
groups() { node -e 'console.log(JSON.parse(require("fs").readFileSync(process.argv[1])).groups.length)' "$1"; }

"$fbm" demo -o "$work/demo" --seconds 30 > "$work/demo.log"
grep -q "3-D view .*view.html" "$work/demo/report.md" || { echo "the demo's report does not name view.html"; exit 1; }
NODE_PATH=$modules node "$src/tests/view/view_browser_test.cjs" "$work/demo/view.html" "$work/human.png" "$(groups "$work/demo/model.json")"

"$fbm" synth -o "$work/dog" --body dog --motion gait --seconds 30 --seed 3 > /dev/null
"$fbm" infer "$work/dog/dog_gait.c3d" --method auto -o "$work/dog/model.json" > /dev/null
"$fbm" view "$work/dog/dog_gait.c3d" "$work/dog/model.json" --truth "$work/dog/truth.json" -o "$work/dog/view.html"
NODE_PATH=$modules node "$src/tests/view/view_browser_test.cjs" "$work/dog/view.html" "$work/dog.png" "$(groups "$work/dog/model.json")"

if [ -n "${FBM_VIEW_SCREENSHOTS:-}" ]; then
  mkdir -p "$FBM_VIEW_SCREENSHOTS"
  cp "$work/human.png" "$FBM_VIEW_SCREENSHOTS/view_human_demo.png"
  cp "$work/dog.png" "$FBM_VIEW_SCREENSHOTS/view_dog_gait.png"
  echo "screenshots in $FBM_VIEW_SCREENSHOTS"
fi
