#!/usr/bin/python3
"""External reference for experiment 01: scikit-learn's GaussianMixture selected by BIC.

Runs only where Debian's python3-sklearn is installed (it is not a dependency of fbm). The
cases are those of main.cc (unit-variance components; heavy tails are Student-t with 3 degrees
of freedom), drawn here with numpy's generator from the same seeds, so the samples are the same
distributions, not the same draws; compare rates, not individual fits.

    /usr/bin/python3 experiments/01_gmm_selection/sklearn_reference.py \
        --sizes 100 1000 10000 --seeds 100 --out results/01_gmm_selection/sklearn

Writes OUT/table.csv (case, size, method, seeds, recovery with a Wilson 95 % interval, median
and 95th-percentile |mu1 error| and |o error|, 1-D only) and OUT/run.json.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

try:
    import sklearn
    from sklearn.mixture import GaussianMixture
except ImportError:
    print("sklearn_reference.py: python3-sklearn is not installed; nothing to do", file=sys.stderr)
    sys.exit(0)

CASES = [
    ("separated", 1, False, [0.3, 0.4, 0.3], [[0], [10], [20]]),
    ("overlapping", 1, False, [0.5, 0.5], [[0], [2.5]]),
    ("unequal", 1, False, [0.9, 0.1], [[0], [6]]),
    ("heavy_tails", 1, True, [0.5, 0.5], [[0], [10]]),
    ("separated_2d", 2, False, [0.3, 0.4, 0.3], [[0, 0], [8, 0], [0, 8]]),
    ("overlapping_2d", 2, False, [0.5, 0.5], [[0, 0], [2.5, 0]]),
]


def sample(case, n, rng):
    _, dims, student, weights, means = case
    k = rng.choice(len(weights), size=n, p=weights)
    noise = rng.standard_t(3, size=(n, dims)) if student else rng.standard_normal((n, dims))
    return np.asarray(means, dtype=float)[k] + noise


def crossing(w1, m1, s1, w2, m2, s2):
    """The point in [m1, m2] where w1 N(m1, s1) = w2 N(m2, s2), as threshold.h defines it."""
    a = 1 / (2 * s2 * s2) - 1 / (2 * s1 * s1)
    b = m1 / (s1 * s1) - m2 / (s2 * s2)
    c = m2 * m2 / (2 * s2 * s2) - m1 * m1 / (2 * s1 * s1) + math.log((w1 * s2) / (w2 * s1))
    roots = [-c / b] if abs(a) < 1e-12 else [(-b + sg * math.sqrt(max(b * b - 4 * a * c, 0))) / (2 * a) for sg in (1, -1)
                                             if b * b - 4 * a * c >= 0]
    inside = [r for r in roots if m1 <= r <= m2]
    if inside:
        return inside[0]
    # No crossing: the dominating component decides (threshold.h's rule).
    return m2 if w1 * math.exp(-((m2 - m1) ** 2) / (2 * s1 * s1)) / s1 > w2 / s2 else m1


def mu_o(weights, means, sds):
    order = np.argsort(means)
    w, m, s = np.asarray(weights)[order], np.asarray(means)[order], np.asarray(sds)[order]
    if len(m) == 1:
        return m[0], m[0] + 2 * s[0]
    return m[0], crossing(w[0], m[0], s[0], w[1], m[1], s[1])


def wilson(k, n):
    z = 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def git_revision():
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        return subprocess.run(["git", "-C", here, "describe", "--always", "--dirty"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10000])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--kmax", type=int, default=6)
    ap.add_argument("--n-init", type=int, default=3, help="EM starts per k (fbm's EM uses 3)")
    ap.add_argument("--out", default="results/01_gmm_selection/sklearn")
    args = ap.parse_args()
    revision = git_revision()
    rows = []
    for case in CASES:
        name, dims = case[0], case[1]
        true_mu, true_o = (mu_o(case[3], [m[0] for m in case[4]], [1.0] * len(case[3])) if dims == 1 else (None, None))
        for n in args.sizes:
            right, e_mu, e_o = 0, [], []
            for seed in range(1, args.seeds + 1):
                rng = np.random.default_rng(seed * 1000003 + n * 17 + CASES.index(case))
                x = sample(case, n, rng)
                best, best_bic = None, math.inf
                for k in range(1, min(args.kmax, max(1, n // 10)) + 1):
                    g = GaussianMixture(n_components=k, covariance_type="full", n_init=args.n_init, random_state=seed,
                                        reg_covar=1e-6 * float(np.var(x)))
                    g.fit(x)
                    b = g.bic(x)
                    if b < best_bic:
                        best, best_bic = g, b
                right += best.n_components == len(case[3])
                if dims == 1:
                    mu1, o = mu_o(best.weights_, best.means_[:, 0], np.sqrt(best.covariances_[:, 0, 0]))
                    e_mu.append(abs(mu1 - true_mu))
                    e_o.append(abs(o - true_o))
            lo, hi = wilson(right, args.seeds)
            q = (lambda v, p: float(np.quantile(v, p)) if v else float("nan"))
            rows.append([name, n, "sklearn_bic", args.seeds, right / args.seeds, lo, hi, q(e_mu, 0.5), q(e_mu, 0.95),
                         q(e_o, 0.5), q(e_o, 0.95)])
            print(f"{name:15s} n={n:6d} sklearn_bic recovery {right / args.seeds:.3f} [{lo:.3f}, {hi:.3f}]", flush=True)
    os.makedirs(args.out, exist_ok=True)
    header = "case,size,method,seeds,recovery,recovery_ci_low,recovery_ci_high,mu1_err_median,mu1_err_p95,o_err_median,o_err_p95\n"
    text = header + "".join(",".join(f"{v:.4f}" if isinstance(v, float) else str(v) for v in r) + "\n" for r in rows)
    for fname, content in (("table.csv", text), ("run.json", json.dumps(
            {"experiment": "01_gmm_selection/sklearn_reference", "sklearn_version": sklearn.__version__,
             "numpy_version": np.__version__, "sizes": args.sizes, "seeds": args.seeds, "kmax": args.kmax,
             "n_init": args.n_init, "selection": "BIC over k = 1..min(kmax, n / 10), full covariances",
             "git_revision": revision}, indent=2) + "\n")):
        fd, tmp = tempfile.mkstemp(dir=args.out)
        with os.fdopen(fd, "w") as f:
            f.write(content)
        os.replace(tmp, os.path.join(args.out, fname))
    print(f"wrote {args.out}/table.csv and run.json")


if __name__ == "__main__":
    main()
