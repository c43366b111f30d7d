#!/usr/bin/python3
"""The seed paper's statistics in plain numpy, as a peer for fbm's speed and a check of its values.

For every pair of markers A, B of a capture (Skurowski & Pawlyta, eqs. 1-3, 5):
  R^E = P99.5 - P0.5 of |P_A(n) - P_B(n)| over frames where both are valid;
  R^c = P99 - P1 of 0.5 (|dA| + |dB|) (1 - cos(dA, dB)), d = P(n) - P(n-1), over frames where
        both gradients are defined and non-zero;
  pairs with fewer than 20 usable frames are unknown (NaN);
then one BIC-selected Gaussian mixture (scikit-learn, k = 1..6, three starts) per statistic and
the threshold T(1) = o(g1, g2), the crossing of the two lowest weighted densities (mu1 + 2 sd1
for one component). Percentiles are numpy's default ("linear"), as fbm's.

Vectorised as well as numpy allows: markers x frames layout (each pair's series contiguous),
pairs in blocks of about 200 000 values (larger blocks were slower here), percentiles by
np.percentile's partition for complete series and one sort per block for series with gaps
(np.nanpercentile loops in Python over such rows), no Python loop over pairs or frames.

Reads float C3D files (the ones `fbm synth` writes: Intel, float, no analog channels needed).

  /usr/bin/python3 experiments/peers/numpy_fbm.py CAPTURE.c3d [--matrices PREFIX] [--json]

prints the thresholds and the time taken by the statistics and the mixtures (reading excluded);
--matrices writes PREFIX_distance_range.csv and PREFIX_coherence_range.csv like `fbm infer`.
"""

import argparse
import json
import struct
import sys
import time

import numpy as np


def read_c3d_float(path):
    """Returns (labels, X) with X frames x markers x 3 (mm, NaN where invalid)."""
    with open(path, "rb") as f:
        data = f.read()
    parameter_block = data[0]
    if data[1] != 0x50:
        sys.exit(f"{path}: not a C3D file")
    points, _, first, last = struct.unpack_from("<HHHH", data, 2)
    scale, data_block, analog = struct.unpack_from("<fHH", data, 12)
    if scale >= 0:
        sys.exit(f"{path}: integer C3D; this peer reads float files only")
    if data[512 * (parameter_block - 1) + 3] != 84:
        sys.exit(f"{path}: not an Intel C3D; this peer reads Intel files only")
    labels = _point_labels(data, parameter_block, points)
    frames = last - first + 1
    per_frame = 4 * points + analog
    raw = np.frombuffer(data, dtype="<f4", count=frames * per_frame, offset=512 * (data_block - 1))
    raw = raw.reshape(frames, per_frame)[:, : 4 * points].reshape(frames, points, 4).astype(np.float64)
    x = raw[:, :, :3].copy()
    x[raw[:, :, 3] < 0] = np.nan
    return labels, x


def _point_labels(data, parameter_block, points):
    """POINT:LABELS from the parameter section (names in upper case, as the specification)."""
    offset = 512 * (parameter_block - 1) + 4
    groups, labels = {}, None
    while offset < len(data):
        name_len = struct.unpack_from("<b", data, offset)[0]
        if name_len == 0:
            break
        gid = struct.unpack_from("<b", data, offset + 1)[0]
        name = data[offset + 2 : offset + 2 + abs(name_len)].decode("latin-1").upper()
        pos = offset + 2 + abs(name_len)
        next_off = struct.unpack_from("<H", data, pos)[0]
        if gid < 0:
            groups[-gid] = name
        elif groups.get(gid) == "POINT" and name == "LABELS":
            p = pos + 2
            kind, ndims = struct.unpack_from("<bB", data, p)
            dims = struct.unpack_from("<" + "B" * ndims, data, p + 2)
            p += 2 + ndims
            width, count = dims[0], dims[1] if ndims > 1 else 1
            labels = [data[p + i * width : p + (i + 1) * width].decode("latin-1").strip() for i in range(count)]
        if next_off == 0:
            break
        offset = pos + next_off
    if labels is None:
        labels = [f"P{i + 1}" for i in range(points)]
    return labels[:points]


def row_range(values, low, high, min_count):
    """P_high - P_low of each row (numpy's linear method), NaN entries ignored.

    Rows without NaN go to np.percentile (a partition, linear time); rows with gaps are sorted
    (NaN last) and interpolated at their own count (np.nanpercentile loops over such rows in
    Python)."""
    n = np.sum(~np.isnan(values), axis=1)
    r = np.full(values.shape[0], np.nan)
    full = n == values.shape[1]
    if full.any():
        q = np.percentile(values[full], [low, high], axis=1)
        r[full] = q[1] - q[0]
    gappy = ~full & (n > 0)
    if gappy.any():
        s = np.sort(values[gappy], axis=1)
        m = n[gappy]

        def percentile(p):
            h = (m - 1) * (p / 100.0)
            lo = np.floor(h).astype(np.int64)
            hi = np.minimum(lo + 1, m - 1)
            a = np.take_along_axis(s, lo[:, None], axis=1)[:, 0]
            b = np.take_along_axis(s, hi[:, None], axis=1)[:, 0]
            return a + (h - lo) * (b - a)

        r[gappy] = percentile(high) - percentile(low)
    r[n < min_count] = np.nan
    return r


def pairwise_ranges(x, min_frames=20, block_values=200_000):
    """R^E and R^c of every pair of x (frames x markers x 3): M x M matrices and the pair vectors."""
    frames, markers, _ = x.shape
    p = np.ascontiguousarray(x.transpose(1, 0, 2))  # markers x frames x 3: each pair's rows contiguous
    grad = p[:, 1:] - p[:, :-1]
    norm = np.sqrt(np.einsum("mnc,mnc->mn", grad, grad))
    norm[norm == 0] = np.nan  # zero-length gradients have no cosine
    unit = grad / norm[:, :, None]
    ia, ib = np.triu_indices(markers, 1)
    re = np.full(len(ia), np.nan)
    rc = np.full(len(ia), np.nan)
    step = max(1, block_values // frames)
    for start in range(0, len(ia), step):
        a, b = ia[start : start + step], ib[start : start + step]
        diff = p[a] - p[b]
        d = np.sqrt(np.einsum("knc,knc->kn", diff, diff))
        re_block = row_range(d, 0.5, 99.5, min_frames)
        cos = np.einsum("knc,knc->kn", unit[a], unit[b])
        dc = 0.5 * (norm[a] + norm[b]) * (1.0 - cos)
        rc_block = row_range(dc, 1.0, 99.0, min_frames)
        unknown = np.isnan(re_block) | np.isnan(rc_block)  # too few frames for either statistic
        re_block[unknown] = np.nan
        rc_block[unknown] = np.nan
        re[start : start + step] = re_block
        rc[start : start + step] = rc_block

    def matrix(v):
        m = np.zeros((markers, markers))
        m[ia, ib] = v
        m[ib, ia] = v
        return m

    return matrix(re), matrix(rc), re, rc


def threshold(values, seed=1):
    """T(1) of eq. (5) from the BIC-selected mixture of k = 1..6 components."""
    from sklearn.mixture import GaussianMixture

    v = values[np.isfinite(values)].reshape(-1, 1)
    best, best_bic = None, np.inf
    for k in range(1, min(6, max(1, len(v) // 10)) + 1):
        g = GaussianMixture(n_components=k, n_init=3, random_state=seed).fit(v)
        bic = g.bic(v)
        if bic < best_bic:
            best, best_bic = g, bic
    order = np.argsort(best.means_[:, 0])
    w = best.weights_[order]
    mu = best.means_[order, 0]
    sd = np.sqrt(best.covariances_[order, 0, 0])
    if len(mu) == 1:
        return mu[0] + 2 * sd[0], 1
    # w1 N(x; mu1, sd1) = w2 N(x; mu2, sd2): a quadratic in x; the root between the means.
    a = 1 / (2 * sd[1] ** 2) - 1 / (2 * sd[0] ** 2)
    b = mu[0] / sd[0] ** 2 - mu[1] / sd[1] ** 2
    c = (mu[1] ** 2 / (2 * sd[1] ** 2) - mu[0] ** 2 / (2 * sd[0] ** 2)
         + np.log(w[0] / sd[0]) - np.log(w[1] / sd[1]))
    roots = np.roots([a, b, c]) if abs(a) > 1e-300 else np.array([-c / b])
    roots = [r.real for r in np.atleast_1d(roots) if abs(r.imag) < 1e-12 and mu[0] <= r.real <= mu[1]]
    return (min(roots) if roots else mu[1]), len(mu)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("capture")
    ap.add_argument("--matrices", help="write PREFIX_distance_range.csv and PREFIX_coherence_range.csv")
    ap.add_argument("--no-mixtures", action="store_true", help="statistics only")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    labels, x = read_c3d_float(args.capture)
    t0 = time.perf_counter()
    re_m, rc_m, re, rc = pairwise_ranges(x)
    t1 = time.perf_counter()
    out = {"markers": x.shape[1], "frames": x.shape[0], "statistics_s": t1 - t0}
    if not args.no_mixtures:
        out["distance_threshold"], out["distance_components"] = threshold(re)
        out["coherence_threshold"], out["coherence_components"] = threshold(rc)
        out["mixtures_s"] = time.perf_counter() - t1
    out["total_s"] = time.perf_counter() - t0
    if args.matrices:
        header = "," + ",".join(labels)
        for name, m in (("distance_range", re_m), ("coherence_range", rc_m)):
            rows = [header] + [labels[i] + "," + ",".join("" if np.isnan(v) else repr(float(v)) for v in m[i])
                               for i in range(len(labels))]
            with open(f"{args.matrices}_{name}.csv", "w") as f:
                f.write("\n".join(rows) + "\n")
    if args.json:
        print(json.dumps({k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in out.items()}))
    else:
        for k, v in out.items():
            print(f"{k}: {v}")


if __name__ == "__main__":
    main()
