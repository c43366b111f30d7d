"""Experiment 06: gap filling from the FBM against the truth and against the methods in use.

For each body (human ROM, dense human ROM, dog gait; fbm synth with the demo's artefacts and no
occlusion of its own) and each occluded fraction (5, 15, 30 %), over seeds: gaps are cut into
every marker's complete trajectory (lengths log-uniform from 5 frames to 3 s, placed uniformly,
until the marker has lost its fraction), the FBM is inferred from the gapped capture
(`fbm infer --method auto`), and `fbm fill` fills it. The same gapped capture is filled by
linear and cubic-spline interpolation (numpy, scipy: interior gaps only) and by the PCA method of
Gløersen & Federolf (2016; experiments/peers/pca_gap_fill.py). Each removed sample's error is
its distance to the sample before it was removed. The labelled real recordings of
FBM_DATA_DIR get the same treatment, gaps cut only into stretches where the marker was seen, at
15 %.

Reported per condition, fraction, method and gap length (0.05-0.1 s, 0.1-0.3, 0.3-1, 1-3 s: at
100 Hz 5-9 frames, 10-29, 30-99, 100-300): samples, the fraction each method filled, RMSE, median and P95 of the
errors it filled, with 95 % percentile-bootstrap intervals over captures (the capture is the
unit: its samples are resampled together); for fbm also on the samples with three or more group
mates seen; and paired per capture, fbm against each baseline on the samples both filled: the
mean over captures of the difference of the median errors, with its bootstrap interval.

    /usr/bin/python3 experiments/06_gap_filling/run.py [--fbm build/fbm] [--seeds 6] [--out results/06_gap_filling]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.interpolate import CubicSpline

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "peers"))
from pca_gap_fill import fill_pca  # noqa: E402

BODIES = {"human_rom": ("human", "rom"), "human_dense": ("human-dense", "rom"), "dog_gait": ("dog", "gait")}
FRACTIONS = [0.05, 0.15, 0.30]
BINS = [(0.05, 0.1, "0.05-0.1 s"), (0.1, 0.3, "0.1-0.3 s"), (0.3, 1.0, "0.3-1 s"), (1.0, 3.001, "1-3 s")]  # [low, high)
REAL = ["btkdata/mocap36.c3d", "c3d-org-samples/sample_01/Eb015pi.c3d", "mocaptoolbox/walk2.tsv"]
METHODS = ["fbm", "linear", "spline", "pca"]
RESAMPLES = 2000


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(" ".join(cmd) + ":\n" + r.stdout + r.stderr)
    return r.stdout


def read_csv(path):
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    labels = [h[:-2] for h in header[2::3]]
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=float)
    return labels, data[:, 2:]


def write_gapped_trc(src_trc, dst_trc, missing):
    """The TRC `src_trc` with the cells of missing samples (frames x markers) left empty."""
    with open(src_trc) as f:
        lines = f.read().split("\n")
    out = lines[:6]
    row = 0
    for line in lines[6:]:
        if not line.strip():
            out.append(line)
            continue
        cells = line.split("\t")
        for m in np.where(missing[row])[0]:
            for k in range(3):
                cells[2 + 3 * m + k] = ""
        out.append("\t".join(cells))
        row += 1
    with open(dst_trc, "w") as f:
        f.write("\n".join(out))


def cut_gaps(seen, fraction, rate, rng):
    """Missing mask (frames x markers): gaps inside seen stretches, log-uniform 5 frames .. 3 s."""
    frames, markers = seen.shape
    missing = np.zeros_like(seen)
    lo, hi = np.log(5), np.log(3 * rate)
    for m in range(markers):
        target = fraction * seen[:, m].sum()
        tries = 0
        while missing[:, m].sum() < target and tries < 10000:
            tries += 1
            length = int(round(np.exp(rng.uniform(lo, hi))))
            start = int(rng.integers(1, max(2, frames - length - 1)))
            span = slice(start - 1, start + length + 1)  # a seen sample on each side
            if seen[span, m].all() and not missing[span, m].any():
                missing[start:start + length, m] = True
    return missing


def runs_of(mask):
    """Per True sample of a 1-D mask, the length of its run."""
    lengths = np.zeros(len(mask), dtype=int)
    f = 0
    while f < len(mask):
        if not mask[f]:
            f += 1
            continue
        e = f
        while e + 1 < len(mask) and mask[e + 1]:
            e += 1
        lengths[f:e + 1] = e - f + 1
        f = e + 1
    return lengths


def interpolate(gapped, kind):
    out = gapped.copy()
    t = np.arange(gapped.shape[0])
    for c in range(gapped.shape[1]):
        ok = ~np.isnan(gapped[:, c])
        if ok.all() or ok.sum() < 4:
            continue
        inside = (~ok) & (t > t[ok][0]) & (t < t[ok][-1])
        if kind == "linear":
            out[inside, c] = np.interp(t[inside], t[ok], gapped[ok, c])
        else:
            out[inside, c] = CubicSpline(t[ok], gapped[ok, c])(t[inside])
    return out


def one_capture(fbm, work, name, trc, rate, fraction, seed):
    """Errors of every method on one gapped capture: a dict of per-sample arrays."""
    labels, complete = read_csv_of(fbm, trc, work)
    frames, markers = complete.shape[0], complete.shape[1] // 3
    seen = ~np.isnan(complete).reshape(frames, markers, 3).any(axis=2)
    rng = np.random.default_rng(seed)
    missing = cut_gaps(seen, fraction, rate, rng)
    gapped_trc = os.path.join(work, name + "_gapped.trc")
    write_gapped_trc(trc, gapped_trc, missing)
    model = os.path.join(work, name + "_model.json")
    run([fbm, "infer", gapped_trc, "--method", "auto", "-o", model])
    filled_trc = os.path.join(work, name + "_filled.trc")
    run([fbm, "fill", gapped_trc, model, "-o", filled_trc])
    _, filled = read_csv_of(fbm, filled_trc, work)
    g_labels, gapped = read_csv_of(fbm, gapped_trc, work)
    assert g_labels == labels
    fills = {"fbm": filled, "linear": interpolate(gapped, "linear"), "spline": interpolate(gapped, "spline"),
             "pca": fill_pca(gapped)}
    # Group mates seen at each removed sample (the model's groups, the gapped capture).
    with open(model) as f:
        groups = json.load(f)["groups"]
    index = {l: k for k, l in enumerate(labels)}
    mates = np.zeros((frames, markers), dtype=int)
    gseen = ~np.isnan(gapped).reshape(frames, markers, 3).any(axis=2)
    for g in groups:
        ids = [index[l] for l in g["markers"]]
        count = gseen[:, ids].sum(axis=1)
        for k in ids:
            mates[:, k] = count - gseen[:, k]
    f_idx, m_idx = np.where(missing)
    length = np.zeros_like(missing, dtype=int)
    for m in range(markers):
        length[:, m] = runs_of(missing[:, m] | ~seen[:, m])
    truth = complete.reshape(frames, markers, 3)[f_idx, m_idx]
    out = {"length": length[f_idx, m_idx] / rate, "mates": mates[f_idx, m_idx]}
    for method, x in fills.items():
        est = x.reshape(frames, markers, 3)[f_idx, m_idx]
        out[method] = np.linalg.norm(est - truth, axis=1)  # NaN where not filled
    return out


def read_csv_of(fbm, capture, work):
    path = os.path.join(work, os.path.basename(capture) + ".csv")
    run([fbm, "convert", capture, path])
    return read_csv(path)


def stats(errors):
    e = errors[~np.isnan(errors)]
    if len(e) == 0:
        return np.nan, np.nan, np.nan
    return float(np.sqrt(np.mean(e ** 2))), float(np.median(e)), float(np.percentile(e, 95))


def bootstrap(per_capture, statistic, rng):
    """Percentile 95 % interval of statistic(concatenated samples) over captures resampled."""
    n = len(per_capture)
    if n < 2:
        return np.nan, np.nan
    values = []
    for _ in range(RESAMPLES):
        pick = rng.integers(0, n, n)
        values.append(statistic(np.concatenate([per_capture[k] for k in pick])))
    values = np.array(values)
    values = values[~np.isnan(values)]
    if len(values) == 0:
        return np.nan, np.nan
    return float(np.percentile(values, 2.5)), float(np.percentile(values, 97.5))


def summarise(condition, fraction, captures, rng, table, paired):
    for lo, hi, label in BINS:
        for subset in ["all", "three_mates"]:
            for method in METHODS:
                if subset == "three_mates" and method != "fbm":
                    continue
                per = []
                total = 0
                for c in captures:
                    sel = (c["length"] >= lo) & (c["length"] < hi)
                    if subset == "three_mates":
                        sel &= c["mates"] >= 3
                    total += int(sel.sum())
                    per.append(c[method][sel])
                if total == 0:
                    continue
                pooled = np.concatenate(per)
                filled = float(np.mean(~np.isnan(pooled)))
                rmse, median, p95 = stats(pooled)
                row = {"condition": condition, "fraction": fraction, "gap": label, "subset": subset, "method": method,
                       "captures": len(captures), "samples": total, "filled_fraction": round(filled, 4),
                       "rmse_mm": rmse, "median_mm": median, "p95_mm": p95}
                for key, fn in [("rmse", lambda e: stats(e)[0]), ("median", lambda e: stats(e)[1]), ("p95", lambda e: stats(e)[2])]:
                    row[key + "_ci_low"], row[key + "_ci_high"] = bootstrap(per, fn, rng)
                table.append(row)
        # fbm against each baseline, on the samples both filled, per capture.
        for base in ["linear", "spline", "pca"]:
            diffs, fm, bm, n = [], [], [], 0
            for c in captures:
                sel = (c["length"] >= lo) & (c["length"] < hi) & ~np.isnan(c["fbm"]) & ~np.isnan(c[base])
                if sel.sum() == 0:
                    continue
                n += int(sel.sum())
                fm.append(np.median(c["fbm"][sel]))
                bm.append(np.median(c[base][sel]))
                diffs.append(fm[-1] - bm[-1])
            if not diffs:
                continue
            diffs = np.array(diffs)
            boots = [np.mean(diffs[rng.integers(0, len(diffs), len(diffs))]) for _ in range(RESAMPLES)] if len(diffs) > 1 else [np.nan]
            paired.append({"condition": condition, "fraction": fraction, "gap": label, "baseline": base, "captures": len(diffs),
                           "samples": n, "fbm_median_mm": float(np.mean(fm)), "baseline_median_mm": float(np.mean(bm)),
                           "difference_mm": float(np.mean(diffs)), "ci_low": float(np.nanpercentile(boots, 2.5)),
                           "ci_high": float(np.nanpercentile(boots, 97.5)),
                           "fbm_better_captures": int(np.sum(diffs < 0))})


def write_table(rows, path):
    if not rows:
        return
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.abspath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fbm", default=os.path.join(root, "build", "fbm"))
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--conditions", nargs="*", default=list(BODIES))
    ap.add_argument("--fractions", nargs="*", type=float, default=FRACTIONS)
    ap.add_argument("--real", nargs="*", default=REAL, help="recordings under FBM_DATA_DIR (none: skip)")
    ap.add_argument("--out", default=os.path.join(root, "results", "06_gap_filling"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = np.random.default_rng(2016)
    table, paired = [], []
    start = time.time()
    with tempfile.TemporaryDirectory() as work:
        for condition in a.conditions:
            body, motion = BODIES[condition]
            for fraction in a.fractions:
                captures = []
                for seed in range(1, a.seeds + 1):
                    d = os.path.join(work, f"{condition}_{seed}")
                    run([a.fbm, "synth", "--body", body, "--motion", motion, "--seconds", str(a.seconds), "--artefacts", "demo",
                         "--occlusion", "0", "--seed", str(seed), "-o", d])
                    trc = os.path.join(d, f"{body}_{motion}.trc")
                    captures.append(one_capture(a.fbm, d, f"f{int(fraction * 100)}", trc, 100.0, fraction, 1000 * seed + int(fraction * 100)))
                summarise(condition, fraction, captures, rng, table, paired)
                print(f"{condition} {fraction:.2f}: {len(captures)} captures, {time.time() - start:.0f} s", flush=True)
        data_dir = os.environ.get("FBM_DATA_DIR", os.path.join(root, "..", "shared", "data", "real"))
        for rel in a.real:
            src = os.path.join(data_dir, rel)
            if not os.path.exists(src):
                print(f"skip {rel}: not in {data_dir}")
                continue
            name = os.path.splitext(os.path.basename(rel))[0]
            trc = os.path.join(work, name + ".trc")
            run([a.fbm, "convert", src, trc])
            info = json.loads(run([a.fbm, "info", "--json", src]))
            rate = float(info.get("rate_hz", 100.0))
            captures = [one_capture(a.fbm, work, f"{name}_{seed}", trc, rate, 0.15, seed) for seed in range(1, a.seeds + 1)]
            summarise("real:" + rel, 0.15, captures, rng, table, paired)
            print(f"{rel}: {len(captures)} cuts, {time.time() - start:.0f} s", flush=True)
    write_table(table, os.path.join(a.out, "table.csv"))
    write_table(paired, os.path.join(a.out, "paired.csv"))
    revision = subprocess.run(["git", "-C", root, "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    with open(os.path.join(a.out, "run.json"), "w") as f:
        json.dump({"command": " ".join(sys.argv), "seeds": a.seeds, "seconds": a.seconds, "conditions": a.conditions,
                   "fractions": a.fractions, "real": a.real, "resamples": RESAMPLES, "revision": revision,
                   "elapsed_s": round(time.time() - start, 1)}, f, indent=2)
    print(f"wrote {a.out}/table.csv, paired.csv, run.json ({time.time() - start:.0f} s)")


if __name__ == "__main__":
    main()
