#!/usr/bin/python3
"""Times `fbm infer` against the numpy peer on the same file: alternating, median of 5 each.

fbm is timed as the whole command (reading, statistics, mixtures, clustering, writing the
model), once per method: `--method paper` computes the statistics the peer computes (R^E, R^c
and their mixtures), `--method auto` (infer's default) R^E and its log mixture; the peer only
for its statistics and mixtures (reading excluded, as it reports them), so the ratio is
conservative for fbm. Both use all cores (numpy's BLAS does not enter here).

  /usr/bin/python3 experiments/peers/time_vs_numpy.py CAPTURE.c3d [--fbm build/fbm] [--runs 5]
                  [--methods paper auto] [--json results/speed/numpy_ratio.json]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("capture")
    ap.add_argument("--fbm", default=os.path.join(HERE, "..", "..", "build", "fbm"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--methods", nargs="+", default=["paper", "auto"], choices=["paper", "auto"])
    ap.add_argument("--json", help="also write the timings here")
    args = ap.parse_args()
    fbm_times, peer_times = {m: [] for m in args.methods}, []
    with tempfile.TemporaryDirectory() as tmp:
        model = os.path.join(tmp, "model.json")
        for _ in range(args.runs):
            for method in args.methods:
                t0 = time.perf_counter()
                subprocess.run([args.fbm, "infer", args.capture, "--method", method, "-o", model], check=True,
                               stdout=subprocess.DEVNULL)
                fbm_times[method].append(time.perf_counter() - t0)
            out = subprocess.run([sys.executable, os.path.join(HERE, "numpy_fbm.py"), args.capture, "--json"], check=True,
                                 capture_output=True, text=True).stdout
            peer_times.append(json.loads(out)["total_s"])
    peer_s = statistics.median(peer_times)
    result = {"capture": args.capture, "runs": args.runs, "numpy_peer_s": peer_s, "numpy_all_s": peer_times,
              "cores": os.cpu_count(), "methods": {}}
    for method in args.methods:
        fbm_s = statistics.median(fbm_times[method])
        result["methods"][method] = {"fbm_infer_s": fbm_s, "ratio": peer_s / fbm_s, "fbm_all_s": fbm_times[method]}
        print(f"fbm infer --method {method} {fbm_s:.3f} s, numpy peer {peer_s:.3f} s (median of {args.runs}): "
              f"fbm is {peer_s / fbm_s:.1f}x faster")
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
