#!/usr/bin/python3
"""Experiment 08: the real benchmark.

Scores `--method paper` at s = 1, `--method paper` at its best s (one s for every trial, the one
of the highest mean ARI over the grid), and `--method auto` on the 13 labelled real trials of
FBM_DATA_DIR/../real-labelled (each with a .truth.json) and on experiment 04's three real files
(scored by their marker-set conventions). Each trial is scored twice: every scored marker, and
without the axis and convention markers its truth lists (joint landmarks that ride on two parts).

Scoring is `fbm score` against a label map made from the truth (one rule per marker), so the
metrics are the product's own (ARI, edge F1 of the undirected tree, groups).

  /usr/bin/python3 experiments/08_real_benchmark/run.py [--fbm build/fbm] [--out results/08_real_benchmark]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
S_GRID = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]


def data_dirs():
    real = os.environ.get("FBM_DATA_DIR") or os.path.join(ROOT, "..", "shared", "data", "real")
    return os.path.abspath(real), os.path.abspath(os.path.join(real, "..", "real-labelled"))


def labelled_trials(labelled):
    trials = []
    for repo in sorted(os.listdir(labelled)):
        folder = os.path.join(labelled, repo)
        if not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".truth.json"):
                continue
            base = name[: -len(".truth.json")]
            data = [f for f in sorted(os.listdir(folder)) if f.startswith(base + ".") and not f.endswith(".json")]
            trials.append({"name": repo + "/" + data[0], "file": os.path.join(folder, data[0]),
                           "truth": json.load(open(os.path.join(folder, name)))})
    return trials


def label_map(truth, without_axis):
    """An fbm-label-map from a .truth.json: one rule per scored marker."""
    left_out = set(truth.get("axis_markers", [])) | set(truth.get("convention_markers", [])) if without_axis else set()
    segments = [{"name": s["name"], "parent": s["parent"]} for s in truth["segments"]]
    rules = [{"match": "^" + re.escape(m) + "$", "segment": truth["marker_segment"][m]}
             for m in truth["markers"] if m not in left_out]
    return {"schema": "fbm-label-map", "schema_version": 1, "name": "truth", "source": "real-labelled",
            "segments": segments, "rules": rules}


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(" ".join(cmd) + ": " + (p.stderr.strip() or p.stdout.strip()))
    return p.stdout


def score(fbm, model, mapping, tmp):
    path = os.path.join(tmp, "map.json")
    json.dump(mapping, open(path, "w"))
    s = json.loads(run([fbm, "score", model, path, "--json"]))
    return {"ari": s["adjusted_rand_index"], "edge_f1": s["edges"]["f1"], "groups": s["groups"],
            "segments": s["segments"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fbm", default=os.path.join(ROOT, "build", "fbm"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "08_real_benchmark"))
    ap.add_argument("--auto-options", default="", help="options added to auto's fbm infer (a variant to measure)")
    ap.add_argument("--auto-only", action="store_true", help="score auto alone (no paper grid)")
    args = ap.parse_args()
    real, labelled = data_dirs()
    if not os.path.isdir(labelled):
        print("experiment 08: skipped, no labelled recordings at " + labelled)
        return 0
    trials = labelled_trials(labelled)
    for rel, conv in [("btkdata/PiG_Motion-FlatFoot-Full.c3d", "plug_in_gait.json"),
                      ("c3d-org-samples/sample_01/Eb015pi.c3d", "segment_clusters_lower_body.json"),
                      ("btkdata/mocap36.c3d", "skeleton_segment_names.json")]:
        path = os.path.join(real, rel)
        if os.path.exists(path):
            trials.append({"name": rel, "file": path, "map": os.path.join(ROOT, "experiments", "04_method_comparison",
                                                                           "label_maps", conv)})
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for t in trials:
            read = ["--strip-subject"] if t.get("truth", {}).get("strip_subject") else []
            variants = [("auto", ["--method", "auto"] + args.auto_options.split())]
            if not args.auto_only:
                variants += [("paper s=%g" % s, ["--method", "paper", "--s", str(s)]) for s in S_GRID]
            for method, opts in variants:
                model = os.path.join(tmp, "model.json")
                run([args.fbm, "infer", t["file"], "-o", model] + opts + read)
                for without_axis in (False, True):
                    if "truth" in t:
                        mapping = label_map(t["truth"], without_axis)
                    elif without_axis:
                        continue  # experiment 04's files: their convention's maps list no axis markers
                    else:
                        mapping = json.load(open(t["map"]))
                    sc = score(args.fbm, model, mapping, tmp)
                    rows.append({"trial": t["name"], "labelled": "truth" in t, "method": method,
                                 "markers": "without axis" if without_axis else "all", **sc})
            print("experiment 08: " + t["name"], file=sys.stderr, flush=True)
    with open(os.path.join(args.out, "scores.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    summary(rows, args.out)
    return 0


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def summary(rows, out):
    lab = [r for r in rows if r["labelled"] and r["markers"] == "without axis"]
    by = {}
    for r in lab:
        by.setdefault(r["method"], []).append(r)
    papers = [m for m in by if m.startswith("paper")]
    best_s = max(papers, key=lambda m: mean([r["ari"] for r in by[m]])) if papers else None
    methods = (["paper s=1", best_s] if papers else []) + ["auto"]
    lines = ["# Experiment 08: the real benchmark", "",
             "Paper's best s over the grid %s: %s (highest mean ARI, axis markers excluded)." % (S_GRID, best_s), "",
             "auto's options: %s" % (" ".join(sys.argv[1:]) or "defaults"), "",
             "| trial | markers | " + " | ".join("%s ARI | %s F1 | groups" % (m, m) for m in methods) + " | segments |",
             "|---|---|" + "---|---|---|" * len(methods) + "---|"]
    key = {}
    for r in rows:
        key[(r["trial"], r["markers"], r["method"])] = r
    for trial in dict.fromkeys(r["trial"] for r in rows):
        for markers in ("all", "without axis"):
            if (trial, markers, "auto") not in key:
                continue
            cells = []
            for m in methods:
                r = key[(trial, markers, m)]
                cells += ["%.3f" % r["ari"], "%.3f" % r["edge_f1"], str(r["groups"])]
            lines.append("| %s | %s | %s | %d |" % (trial, markers, " | ".join(cells), key[(trial, markers, "auto")]["segments"]))
    lines.append("")
    for markers in ("without axis", "all"):
        sel = [r for r in rows if r["labelled"] and r["markers"] == markers]
        for m in methods:
            v = [r for r in sel if r["method"] == m]
            lines.append("- labelled trials, %s, %s: mean ARI %.3f (min %.3f), mean edge F1 %.3f, trials with fewer groups "
                         "than half their segments: %d of %d" % (
                             markers, m, mean([r["ari"] for r in v]), min(r["ari"] for r in v),
                             mean([r["edge_f1"] for r in v]), sum(r["groups"] * 2 < r["segments"] for r in v), len(v)))
    open(os.path.join(out, "summary.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
