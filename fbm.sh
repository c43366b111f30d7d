#!/usr/bin/env bash
# fbm set-up and entry point on Debian 12.
#   ./fbm.sh demo   install what is missing, build, run the demo
#   ./fbm.sh test   install what is missing, build everything (and a clang tree with ASan, UBSan
#                   and the libFuzzer targets), run every test (CTest: unit, sanitize, fuzz,
#                   slurm, browser, ...)
#   ./fbm.sh build  install and build only; the binary is build/fbm (build/fbm-full beside it)
#   ./fbm.sh figures  the seed paper's figures into results/figures/ (installs graphviz)
#   ./fbm.sh paper    the write-up, paper/fbm.pdf, from results/ (installs texlive and latexmk)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake libeigen3-dev libceres-dev libboost-math-dev libgtest-dev libgmock-dev
          libbenchmark-dev nlohmann-json3-dev libcli11-dev python3-matplotlib python3-numpy python3-scipy python3-sklearn)
# For ./fbm.sh test only: clang with its sanitizer and libFuzzer runtimes; Slurm and munge for
# the test that runs a sweep on a one-node Slurm it starts itself (no service is enabled).
# chromium: the browser the test of fbm view drives headless (playwright-core, from npm below,
# uses it; nothing is downloaded at run time).
TEST_PACKAGES=(clang libclang-rt-14-dev slurmctld slurmd slurm-client munge chromium)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    mkdir -p build
    local log=${APT_LOG:-build/apt.log}
    echo "fbm.sh: installing with apt (Debian packages): ${missing[*]}"
    echo "fbm.sh: apt's output goes to $log"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    if ! { $sudo apt-get update && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y "${missing[@]}"; } > "$log" 2>&1; then
      echo "fbm.sh: apt failed; the end of $log:" >&2
      tail -n 20 "$log" >&2
      exit 1
    fi
    echo "fbm.sh: installed"
  fi
}

# fbm view's JavaScript from npm, pinned by experiments/fbm/view/package-lock.json: three.js (the
# build inlines it into every page) and playwright-core (the browser test). Debian's nodejs and
# npm when the machine has no npm. Skipped when node_modules already matches the lock file.
install_view_modules() {
  local dir=experiments/fbm/view stamp=experiments/fbm/view/node_modules/.fbm-package-lock.json
  if [ -f "$stamp" ] && cmp -s "$stamp" "$dir/package-lock.json"; then return; fi
  command -v npm > /dev/null || install_missing nodejs npm
  mkdir -p build
  echo "fbm.sh: installing three.js and playwright-core with npm (versions from $dir/package-lock.json); npm's output goes to build/npm.log"
  if ! npm ci --prefix "$dir" --no-audit --no-fund > build/npm.log 2>&1; then
    echo "fbm.sh: npm failed; the end of build/npm.log:" >&2
    tail -n 20 build/npm.log >&2
    exit 1
  fi
  cp "$dir/package-lock.json" "$stamp"
}

build() {
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
  cmake --build "$dir" -j"$(nproc)"
}

# The second tree of ./fbm.sh test: the library, the unit tests, fbm and the fuzz targets built by
# clang with AddressSanitizer and UndefinedBehaviorSanitizer; its tests run in the same ctest.
build_sanitizer_tree() {
  if ! command -v clang++ > /dev/null; then
    echo "fbm.sh: clang++ not found: the sanitizer and fuzz tests will be reported as skipped" >&2
    return
  fi
  echo "fbm.sh: building the sanitizer tree (clang, ASan + UBSan, libFuzzer) in build-sanitize"
  build build-sanitize -DCMAKE_CXX_COMPILER=clang++ "-DFBM_SANITIZE=address;undefined" -DFBM_BUILD_FUZZERS=ON \
        -DFBM_BUILD_BENCHMARKS=OFF -DFBM_BUILD_EXPERIMENT_DRIVERS=OFF -DFBM_TEST_PREFIX=sanitize.
}

cmd=${1:-demo}
shift || true
case "$cmd" in
  demo)
    install_missing
    install_view_modules
    build build -DFBM_BUILD_TESTS=OFF -DFBM_BUILD_BENCHMARKS=OFF
    ./build/fbm demo "$@"
    ;;
  test)
    install_missing
    install_view_modules
    # The packages only the tests need (clang, Slurm, chromium) install while the main tree builds.
    mkdir -p build
    APT_LOG=build/apt-test.log install_missing "${TEST_PACKAGES[@]}" &
    test_packages=$!
    build build -DFBM_BUILD_TESTS=ON -DFBM_BUILD_BENCHMARKS=ON -DFBM_SANITIZER_TREE="$PWD/build-sanitize"
    wait "$test_packages" || exit 1
    build_sanitizer_tree
    cd build && ctest --output-on-failure -j"$(nproc)" "$@"
    ;;
  build)
    install_missing
    install_view_modules
    build build "$@"
    ;;
  paper)
    # The write-up: paper/fbm.pdf from paper/fbm.tex, its tables made from results/ first.
    install_missing texlive-latex-base texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended latexmk
    /usr/bin/python3 paper/make_tables.py
    (cd paper && latexmk -pdf -interaction=nonstopmode -halt-on-error fbm.tex > latexmk.log 2>&1) \
      || { tail -n 30 paper/latexmk.log; exit 1; }
    (cd paper && latexmk -c fbm.tex > /dev/null 2>&1)
    echo "fbm.sh: wrote paper/fbm.pdf"
    ;;
  figures)
    # The seed paper's figures into results/figures/ (Graphviz renders the trees).
    install_missing graphviz
    build build -DFBM_BUILD_TESTS=OFF -DFBM_BUILD_BENCHMARKS=OFF
    experiments/figures/make_all.sh build/fbm
    ;;
  *)
    echo "usage: ./fbm.sh demo|test|build|figures|paper" >&2
    exit 2
    ;;
esac
