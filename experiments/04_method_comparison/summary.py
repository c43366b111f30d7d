#!/usr/bin/python3
"""Markdown tables of experiment 04 from results/04_method_comparison/table.csv (and real.csv):
per condition the paper at its best s (oracle) and auto with its defaults, the paired
differences, and the ablation (mean ARI of every auto variant). Reads results only."""
import csv
import os
import sys

out = sys.argv[1] if len(sys.argv) > 1 else 'results/04_method_comparison'
rows = list(csv.DictReader(open(os.path.join(out, 'table.csv'))))
conds = list(dict.fromkeys(r['condition'] for r in rows))
print('| condition | paper best s | paper ARI | auto ARI | auto - paper ARI [95 % CI] | paper F1 | auto F1 | auto - paper F1 [95 % CI] | paper rooted | auto rooted | auto groups |')
print('|---|---|---|---|---|---|---|---|---|---|---|')
for c in conds:
    d = {r['method']: r for r in rows if r['condition'] == c}
    papers = [r for m, r in d.items() if m.startswith('paper')]
    best = max(papers, key=lambda r: float(r['mean_ari']))
    a = d['auto']
    f = lambda r, k: '%.3f' % float(r[k])
    print('| %s | %s | %s [%s, %s] | %s [%s, %s] | %+.3f [%+.3f, %+.3f] | %s | %s | %+.3f [%+.3f, %+.3f] | %s | %s | %s |' % (
        c, best['method'].replace('paper-s', ''), f(best, 'mean_ari'), f(best, 'ari_ci_low'), f(best, 'ari_ci_high'),
        f(a, 'mean_ari'), f(a, 'ari_ci_low'), f(a, 'ari_ci_high'),
        float(a['ari_minus_best_paper']), float(a['diff_ci_low']), float(a['diff_ci_high']),
        f(best, 'mean_edge_f1'), f(a, 'mean_edge_f1'),
        float(a['f1_minus_best_paper']), float(a['f1_diff_ci_low']), float(a['f1_diff_ci_high']),
        f(best, 'mean_rooted_accuracy'), f(a, 'mean_rooted_accuracy'), a['mean_groups']))
print()
variants = [m for m in dict.fromkeys(r['method'] for r in rows) if m.startswith('auto')]
print('| condition | ' + ' | '.join(v.replace('auto-', '') for v in variants) + ' |')
print('|---|' + '---|' * len(variants))
for c in conds:
    d = {r['method']: r for r in rows if r['condition'] == c}
    print('| %s | ' % c + ' | '.join('%.3f' % float(d[v]['mean_ari']) for v in variants) + ' |')
print()
print('| condition (edge F1) | ' + ' | '.join(v.replace('auto-', '') for v in variants) + ' |')
print('|---|' + '---|' * len(variants))
for c in conds:
    d = {r['method']: r for r in rows if r['condition'] == c}
    print('| %s | ' % c + ' | '.join('%.3f' % float(d[v]['mean_edge_f1']) for v in variants) + ' |')
real = os.path.join(out, 'real.csv')
if os.path.exists(real):
    print()
    print('| file | label map | paper s = 1 ARI | paper best s (ARI) | auto ARI | auto F1 | auto groups / segments |')
    print('|---|---|---|---|---|---|---|')
    rr = list(csv.DictReader(open(real)))
    for fname in dict.fromkeys(r['file'] for r in rr):
        d = [r for r in rr if r['file'] == fname]
        p1 = [r for r in d if r['method'] == 'paper' and abs(float(r['s']) - 1) < 1e-9][0]
        pb = max((r for r in d if r['method'] == 'paper'), key=lambda r: float(r['ari']))
        a = [r for r in d if r['method'] == 'auto'][0]
        print('| %s | %s | %.3f | %.2g (%.3f) | %.3f | %.3f | %s / %s |' % (fname, d[0]['label_map'], float(p1['ari']), float(pb['s']),
              float(pb['ari']), float(a['ari']), float(a['edge_f1']), a['groups'], a['segments']))
    others = [m for m in dict.fromkeys(r['method'] for r in rr) if m.startswith('auto-')]
    if others:
        print()
        print('| file (ARI) | auto | ' + ' | '.join(v.replace('auto-', '') for v in others) + ' |')
        print('|---|---|' + '---|' * len(others))
        for fname in dict.fromkeys(r['file'] for r in rr):
            d = {r['method']: r for r in rr if r['file'] == fname}
            print('| %s | %.3f | ' % (fname, float(d['auto']['ari'])) + ' | '.join('%.3f' % float(d[v]['ari']) for v in others) + ' |')

# Paired differences auto minus one variant (e.g. `summary.py DIR auto-no-local-scale`): per
# condition the mean ARI and edge F1 difference over the same captures, with percentile bootstrap
# 95 % intervals (10 000 resamples, fixed seed).
if len(sys.argv) > 2:
    import numpy as np
    other = sys.argv[2]
    caps = list(csv.DictReader(open(os.path.join(out, 'captures.csv'))))
    rng = np.random.default_rng(4)
    print()
    print('| condition | %s ARI | auto ARI | auto - %s ARI [95 %% CI] | %s F1 | auto F1 | auto - %s F1 [95 %% CI] |' % (
        other, other, other, other))
    print('|---|---|---|---|---|---|---|')
    for c in conds:
        by = {}
        for r in caps:
            if r['condition'] == c and r['method'] in ('auto', other):
                by.setdefault(r['capture'], {})[r['method']] = r
        pairs = [v for v in by.values() if len(v) == 2]
        if not pairs:
            continue
        cells = []
        for key in ('ari', 'edge_f1'):
            a = np.array([float(v['auto'][key]) for v in pairs])
            b = np.array([float(v[other][key]) for v in pairs])
            d = a - b
            boot = d[rng.integers(0, len(d), size=(10000, len(d)))].mean(axis=1)
            lo, hi = np.percentile(boot, [2.5, 97.5])
            cells.append('%.3f | %.3f | %+.3f [%+.3f, %+.3f]' % (b.mean(), a.mean(), d.mean(), lo, hi))
        print('| %s | %s |' % (c, ' | '.join(cells)))
