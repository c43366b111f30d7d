#!/usr/bin/python3
"""Experiment 04, joint-axis markers: how much of auto's ARI is lost on markers that sit on a hinge.

A marker on the axis of a hinge (a knee marker on the flexion axis, an ankle marker on the
ankle's) keeps its distance to both segments of the joint, so whichever of the two an inference
puts it in, the data are met; only a labelling convention (Plug-in-Gait counts such landmarks
with the proximal bone) says which. This script scores `fbm infer --method auto` on fresh
captures twice: against the truth, and against the truth with every hinge-axis marker counted in
whichever of its two segments the inference put it with. The hinge-axis markers are found from
the body's geometry (`fbm synth --write-body`): within TOL mm (15) of the axis line of a hinge
between the marker's segment and its parent or a child. On our human body: KNE and ANK on their
axes, ELB 10 mm from the elbow's; the dog and the dense human have none.

  /usr/bin/python3 experiments/04_method_comparison/axis_markers.py [--seeds 50] [--out DIR]
      [--variant "--auto-axis-markers bridge"] [--conditions ...]

Writes DIR/captures.csv (one row per capture) and DIR/table.md (means with bootstrap 95 %
intervals, 10 000 resamples, seeded), and prints the table. With --variant, each capture is
inferred a second time with those options added, and the table gives the variant's ARI (strict)
and edge F1 paired against the defaults'. The strict ARI is `fbm score`'s;
scikit-learn's adjusted_rand_score recomputes it as an independent check (they must agree to
1e-12) and computes the tolerant one.
"""
import argparse, collections, concurrent.futures as cf, csv, json, os, subprocess, tempfile

import numpy as np
from sklearn.metrics import adjusted_rand_score

ROM = ['--body', 'human', '--motion', 'rom']
CONDITIONS = {  # experiment 04's conditions (main.cc)
    'human_rom': ROM,
    'poor_rom': ROM + ['--amplitude', '0.4'],
    'occlusion20': ROM + ['--occlusion', '0.2'],
    'noise1': ROM + ['--noise', '1'],
    'sta15': ROM + ['--sta', '15'],
    'gait_only': ['--body', 'human', '--motion', 'gait'],
    'human_dense': ['--body', 'human-dense', '--motion', 'rom'],
    'dog_gait': ['--body', 'dog', '--motion', 'gait'],
}
BASE = ['--seconds', '60', '--artefacts', 'demo']


def hinge_axis_markers(body, tol_mm):
    """{marker: (its segment, the segment across the hinge)} for markers within tol_mm of a hinge axis."""
    segs = {s['name']: s for s in body['segments']}
    out = {}
    for m in body['markers']:
        s = segs[m['segment']]
        p = np.array(m['offset_in_segment_mm'], dtype=float)
        joints = []
        if s['parent'] and s['joint']['type'] == 'hinge':  # the segment's own joint, at its origin
            joints.append((s['parent'], np.zeros(3), np.array(s['joint']['axis'], dtype=float)))
        for c in body['segments']:
            if c['parent'] == s['name'] and c['joint']['type'] == 'hinge':
                joints.append((c['name'], np.array(c['joint_in_parent_mm'], dtype=float), np.array(c['joint']['axis'], dtype=float)))
        for other, origin, axis in joints:
            axis /= np.linalg.norm(axis)
            d = p - origin
            if np.linalg.norm(d - d.dot(axis) * axis) <= tol_mm:
                out[m['name']] = (m['segment'], other)
    return out


def scores(model, truth, axis):
    seg = {x['label']: x['segment'] for x in truth['markers']}
    labels = model['markers']
    group = {}
    for g in model['groups']:
        for l in g['markers']:
            group[l] = g['id']
    for k, i in enumerate(model.get('unassigned', [])):
        group[labels[i]] = -1 - k  # each unassigned marker a group of its own, as fbm score counts it
    body = [l for l in labels if l in seg]
    found = [group[l] for l in body]
    strict = adjusted_rand_score([seg[l] for l in body], found)
    tolerant_truth, moved = [], 0
    for l in body:
        s = seg[l]
        if l in axis:
            mates = collections.Counter(seg[x] for x in body if group[x] == group[l] and x != l)
            if mates and mates.most_common(1)[0][0] == axis[l][1]:
                s, moved = axis[l][1], moved + 1
        tolerant_truth.append(s)
    return strict, adjusted_rand_score(tolerant_truth, found), moved


def infer_and_score(fbm, d, capture, name, extra):
    model = f'{d}/{name}.json'
    subprocess.run([fbm, 'infer', capture, '-o', model, '--method', 'auto'] + extra, check=True, capture_output=True)
    s = json.loads(subprocess.run([fbm, 'score', model, d + '/truth.json', '--json'], check=True, capture_output=True, text=True).stdout)
    return json.load(open(model)), s


def one(fbm, condition, seed, tol_mm, variant):
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([fbm, 'synth', '-o', d, '--seed', str(seed), '--write-body', d + '/body.json'] + BASE + CONDITIONS[condition],
                       check=True, capture_output=True)
        capture = next(os.path.join(d, f) for f in os.listdir(d) if f.endswith('.c3d'))
        model, fbm_score = infer_and_score(fbm, d, capture, 'model', [])
        axis = hinge_axis_markers(json.load(open(d + '/body.json')), tol_mm)
        strict, tolerant, moved = scores(model, json.load(open(d + '/truth.json')), axis)
        row = {'condition': condition, 'seed': seed, 'ari': strict, 'ari_axis_tolerant': tolerant, 'edge_f1': fbm_score['edges']['f1'],
               'axis_markers': len(axis), 'axis_markers_counted_across': moved}
        if variant:
            _, v = infer_and_score(fbm, d, capture, 'variant', variant)
            row['variant_ari'], row['variant_edge_f1'] = v['adjusted_rand_index'], v['edges']['f1']
    if abs(strict - fbm_score['adjusted_rand_index']) > 1e-12:
        raise SystemExit(f'{condition} seed {seed}: scikit-learn ARI {strict} != fbm score {fbm_score["adjusted_rand_index"]}')
    return row


def interval(x, rng):
    x = np.asarray(x, dtype=float)
    means = rng.choice(x, size=(10000, len(x)), replace=True).mean(axis=1)
    return x.mean(), np.percentile(means, 2.5), np.percentile(means, 97.5)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=50)
    ap.add_argument('--first-seed', type=int, default=1001)
    ap.add_argument('--tolerance-mm', type=float, default=15.0)
    ap.add_argument('--fbm', default=os.path.join(root, 'build', 'fbm'))
    ap.add_argument('--out', default=os.path.join(root, 'results', '04_method_comparison', 'axis_markers'))
    ap.add_argument('--conditions', nargs='+', default=list(CONDITIONS))
    ap.add_argument('--variant', default='', help='fbm infer options of a variant scored beside the defaults')
    a = ap.parse_args()
    variant = a.variant.split()
    jobs = [(c, a.first_seed + i) for c in a.conditions for i in range(a.seeds)]
    with cf.ThreadPoolExecutor(os.cpu_count() or 2) as ex:
        rows = list(ex.map(lambda j: one(a.fbm, j[0], j[1], a.tolerance_mm, variant), jobs))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, 'captures.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rng = np.random.default_rng(4)
    lines = [f'`--method auto`, {a.seeds} captures per condition (seeds {a.first_seed}-{a.first_seed + a.seeds - 1}), hinge-axis '
             f'markers within {a.tolerance_mm:g} mm of the axis', '',
             '| condition | ARI [95 % CI] | ARI, axis markers on either side [95 % CI] | difference [95 % CI] | axis markers counted across (mean) |',
             '|---|---|---|---|---|']
    for c in a.conditions:
        r = [x for x in rows if x['condition'] == c]
        s = interval([x['ari'] for x in r], rng)
        t = interval([x['ari_axis_tolerant'] for x in r], rng)
        d = interval([x['ari_axis_tolerant'] - x['ari'] for x in r], rng)
        moved = np.mean([x['axis_markers_counted_across'] for x in r])
        lines.append(f'| {c} | {s[0]:.3f} [{s[1]:.3f}, {s[2]:.3f}] | {t[0]:.3f} [{t[1]:.3f}, {t[2]:.3f}] | '
                     f'{d[0]:+.3f} [{d[1]:+.3f}, {d[2]:+.3f}] | {moved:.2f} of {r[0]["axis_markers"]} |')
    if variant:
        lines += ['', f'Variant `{a.variant}` paired against the defaults (the same captures):', '',
                  '| condition | ARI | variant ARI | difference [95 % CI] | edge F1 | variant F1 | difference [95 % CI] |',
                  '|---|---|---|---|---|---|---|']
        for c in a.conditions:
            r = [x for x in rows if x['condition'] == c]
            da = interval([x['variant_ari'] - x['ari'] for x in r], rng)
            df = interval([x['variant_edge_f1'] - x['edge_f1'] for x in r], rng)
            lines.append(f'| {c} | {np.mean([x["ari"] for x in r]):.3f} | {np.mean([x["variant_ari"] for x in r]):.3f} | '
                         f'{da[0]:+.3f} [{da[1]:+.3f}, {da[2]:+.3f}] | {np.mean([x["edge_f1"] for x in r]):.3f} | '
                         f'{np.mean([x["variant_edge_f1"] for x in r]):.3f} | {df[0]:+.3f} [{df[1]:+.3f}, {df[2]:+.3f}] |')
    text = '\n'.join(lines) + '\n'
    open(os.path.join(a.out, 'table.md'), 'w').write(text)
    print(text, end='')


if __name__ == '__main__':
    main()
