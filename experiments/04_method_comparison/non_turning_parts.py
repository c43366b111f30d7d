#!/usr/bin/python3
"""Experiment 04, poor ROM: can the data tell one deforming body part from two parts whose joint
does not move?

On the poor-ROM condition auto leaves the thorax's front (CLAV, STRN) and back (C7, T10, RBAK)
apart: both are rigid cores, they do not turn against each other, and breathing moves the front
by more than the deformation allowance, which scales with the range of motion. On the dog's gait
the pelvis and the thorax are two rigid cores whose joint the gait does not turn. The truth says
one body part for the first and two for the second. This script measures both pairs (and, on the
human gait, the head against the thorax's front, which the truth also calls two parts) the way
every rule auto could use sees them, on fresh captures:

  rot_p99_deg        P99 of the rotation of one in the other's frame, per frame (Kabsch; the
                     two-marker cluster's direction), as auto's rotation test;
  rot_smooth_p99_deg the same after a 25-frame (0.25 s) moving mean of the rotation vector:
                     noise averages out, a joint's slow rotation does not;
  trans_smooth_p99   P99 of the smoothed translation of the second cluster's centroid in the
                     first one's frame (mm): what is left when nothing turns;
  max_cross_re       the largest R^E (P99.5 - P0.5 of the distance) between their markers (mm);
  centroid_mm        the distance between the two centroids in the first valid frame;
  cross_re_per_median  max_cross_re over the capture's median R^E (auto's allowance is 8 % of
                     that median; the pair merges under complete linkage when it is below).

  /usr/bin/python3 experiments/04_method_comparison/non_turning_parts.py [--seeds 20] [--out DIR]

Writes DIR/pairs.csv (one row per capture and pair) and DIR/table.md (means with bootstrap 95 %
intervals, 10 000 resamples, seeded). Captures: `fbm synth --artefacts demo --seconds 60`,
seeds 1..N, as experiment 04's conditions (poor ROM: human ROM at amplitude 0.4).
"""
import argparse, csv, os, subprocess, sys, tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'peers'))
from numpy_fbm import read_c3d_float  # noqa: E402

PAIRS = [  # (condition, synth options, first cluster, second cluster, one body part in the truth)
    ('poor_rom', ['--body', 'human', '--motion', 'rom', '--amplitude', '0.4'], 'C7,T10,RBAK', 'CLAV,STRN', True),
    ('human_rom', ['--body', 'human', '--motion', 'rom'], 'C7,T10,RBAK', 'CLAV,STRN', True),
    ('gait_only', ['--body', 'human', '--motion', 'gait'], 'C7,T10,RBAK', 'CLAV,STRN', True),
    ('gait_only', ['--body', 'human', '--motion', 'gait'], 'LFHD,RFHD,LBHD,RBHD', 'CLAV,STRN', False),
    ('dog_gait', ['--body', 'dog', '--motion', 'gait'], 'pelvis1,pelvis2,pelvis3', 'thorax1,thorax2,thorax3', False),
]
SMOOTH = 25


def kabsch(p, q):
    """R, t with q ~ R p + t (least squares)."""
    pc, qc = p.mean(0), q.mean(0)
    u, _, vt = np.linalg.svd((p - pc).T @ (q - qc))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, qc - r @ pc


def rotation_vector(r):
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))
    if angle < 1e-12:
        return np.zeros(3)
    return np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / (2 * np.sin(angle)) * angle


def moving_mean(v, w):
    k = np.ones(w) / w
    return np.stack([np.convolve(v[:, i], k, mode='valid') for i in range(v.shape[1])], 1)


def measure(x, a, b):
    frames = np.where(~np.isnan(x[:, a + b, 0]).any(1))[0]
    ref = frames[0]
    rot, trans = [], []
    for f in frames:
        r, t = kabsch(x[f, a], x[ref, a])  # world -> a's reference frame
        mapped = x[f, b] @ r.T + t
        if len(b) >= 3:
            rot.append(rotation_vector(kabsch(x[ref, b], mapped)[0]))
        else:
            u0 = x[ref, b[1]] - x[ref, b[0]]
            u = mapped[1] - mapped[0]
            c = np.cross(u0 / np.linalg.norm(u0), u / np.linalg.norm(u))
            s = np.linalg.norm(c)
            rot.append(c / s * np.arcsin(min(s, 1.0)) if s > 1e-15 else np.zeros(3))
        trans.append(mapped.mean(0) - x[ref, b].mean(0))
    rot, trans = np.array(rot), np.array(trans)
    smooth_rot, smooth_trans = moving_mean(rot, SMOOTH), moving_mean(trans, SMOOTH)
    deg = lambda v: np.degrees(np.linalg.norm(v - np.median(v, 0), axis=1))
    cross = []
    for i in a:
        for j in b:
            d = np.linalg.norm(x[:, i] - x[:, j], axis=1)
            d = d[~np.isnan(d)]
            cross.append(np.percentile(d, 99.5) - np.percentile(d, 0.5))
    return {
        'rot_p99_deg': np.percentile(deg(rot), 99),
        'rot_smooth_p99_deg': np.percentile(deg(smooth_rot), 99),
        'trans_smooth_p99': np.percentile(np.linalg.norm(smooth_trans - np.median(smooth_trans, 0), axis=1), 99),
        'max_cross_re': max(cross),
        'centroid_mm': np.linalg.norm(x[ref, a].mean(0) - x[ref, b].mean(0)),
    }


def median_re(x):
    m = x.shape[1]
    values = []
    for i in range(m):
        for j in range(i + 1, m):
            d = np.linalg.norm(x[:, i] - x[:, j], axis=1)
            d = d[~np.isnan(d)]
            if len(d) >= 20:
                values.append(np.percentile(d, 99.5) - np.percentile(d, 0.5))
    return float(np.median(values))


def interval(v, rng):
    means = rng.choice(v, size=(10000, len(v))).mean(1)
    return np.mean(v), np.percentile(means, 2.5), np.percentile(means, 97.5)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seeds', type=int, default=20)
    ap.add_argument('--out', default='results/04_method_comparison/non_turning_parts')
    ap.add_argument('--fbm', default='build/fbm')
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    cache = {}
    with tempfile.TemporaryDirectory() as tmp:
        for condition, options, first, second, same in PAIRS:
            for seed in range(1, args.seeds + 1):
                key = (condition, seed)
                if key not in cache:
                    d = os.path.join(tmp, f'{condition}_{seed}')
                    subprocess.run([args.fbm, 'synth', '--artefacts', 'demo', '--seconds', '60', '--seed', str(seed),
                                    '-o', d, '--name', 'capture'] + options, check=True, capture_output=True)
                    labels, x = read_c3d_float(os.path.join(d, 'capture.c3d'))
                    cache[key] = (labels, x, median_re(x))
                labels, x, med = cache[key]
                index = {label.upper(): k for k, label in enumerate(labels)}
                a = [index[n.upper()] for n in first.split(',')]
                b = [index[n.upper()] for n in second.split(',')]
                row = {'condition': condition, 'seed': seed, 'first': first, 'second': second,
                       'one_part_in_truth': same, 'median_re': med}
                row.update(measure(x, a, b))
                row['cross_re_per_median'] = row['max_cross_re'] / med
                rows.append(row)
    with open(os.path.join(args.out, 'pairs.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f'{v:.4f}' if isinstance(v, float) else v) for k, v in r.items()})
    rng = np.random.default_rng(1)
    columns = ['rot_p99_deg', 'rot_smooth_p99_deg', 'trans_smooth_p99', 'max_cross_re', 'centroid_mm',
               'cross_re_per_median']
    lines = [f'Captures: seeds 1-{args.seeds} per row, `fbm synth --artefacts demo --seconds 60`; means with '
             'bootstrap 95 % intervals.', '',
             '| condition | clusters | one part in truth | ' + ' | '.join(columns) + ' |',
             '|' + '---|' * (3 + len(columns))]
    for condition, _, first, second, same in PAIRS:
        sel = [r for r in rows if r['condition'] == condition and r['first'] == first and r['second'] == second]
        cells = []
        for c in columns:
            m, lo, hi = interval(np.array([r[c] for r in sel]), rng)
            cells.append(f'{m:.3g} [{lo:.3g}, {hi:.3g}]')
        lines.append(f'| {condition} | {first} / {second} | {"yes" if same else "no"} | ' + ' | '.join(cells) + ' |')
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(args.out, 'table.md'), 'w') as f:
        f.write(text)
    print(text)


if __name__ == '__main__':
    main()
