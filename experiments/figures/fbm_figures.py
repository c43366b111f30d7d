"""Shared loading for the figure scripts: a case folder as make_all.sh writes it holds model.json,
distance_range.csv, coherence_range.csv, tree.dot and (synthetic cases, or a real one while the
figures are made) static_frame.csv with the markers at the model's most static frame."""
import csv
import json
import os

import numpy as np

# Colours for up to 40 groups (tab20 twice, the second darker).
def group_colours(n):
    import matplotlib.cm as cm
    base = [cm.tab20(i) for i in range(20)]
    dark = [tuple(0.6 * c for c in col[:3]) + (1.0,) for col in base]
    return [(base + dark)[i % 40] for i in range(n)]


def load_model(case):
    with open(os.path.join(case, "model.json")) as f:
        return json.load(f)


def load_matrix(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    labels = rows[0][1:]
    m = np.array([[float(x) if x not in ("", "nan", "NaN") else np.nan for x in r[1:]] for r in rows[1:]])
    return labels, m


def figure_order(model):
    """Markers by group (ids are in TDCB order), then by TDCB rank within the group; the group of each."""
    rank = {o["marker"]: i for i, o in enumerate(model["tdcb"]["order"])}
    order, group_of = [], {}
    for g in model["groups"]:
        for m in sorted(g["markers"], key=lambda x: rank.get(x, 1e9)):
            order.append(m)
            group_of[m] = g["id"]
    for m in model.get("unassigned", []) + model.get("computed", []):
        if m not in group_of:
            order.append(m)
            group_of[m] = -1
    return order, group_of


def threshold(t, s):
    """T(s) of eq. (5), as lib/fbm/gmm/threshold.h."""
    mu1, o = t["mu1"], t["o"]
    if s < 0:
        return mu1 - abs(s) * mu1
    return mu1 + s * (o - mu1)


def load_static_frame(case):
    """{label: (x, y, z)} at the most static frame, NaN where not seen."""
    path = os.path.join(case, "static_frame.csv")
    with open(path) as f:
        rows = list(csv.reader(f))
    return {r[0]: tuple(float(v) for v in r[1:4]) for r in rows[1:]}


def save(fig, case, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(case, f"{name}.{ext}"), dpi=120)
