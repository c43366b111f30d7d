"""PCA gap filling of Gløersen & Federolf (2016), a numpy peer for experiment 06.

Gløersen Ø, Federolf P (2016) Predicting Missing Marker Trajectories in Human Motion Data Using
Marker Intercorrelations. PLoS ONE 11(3): e0152616. Their reconstruction strategy R2, with their
defaults: per gapped marker, markers farther than 0.5 x the mean distance that have gaps of their
own, and markers whose gaps overlap the marker's, are left out; the rest (normalised to unit
variance, weighted by exp(-d^2 / (2 sigma^2)) with sigma = 200 mm, the gapped marker itself 0.02)
give two PCA bases, of the complete frames with and without the gapped marker's columns, each
truncated where the cumulative singular values reach 0.99; the gapped frames are projected from
the second into the first (Federolf 2013, eq. 1). Coordinates are taken relative to the mean
trajectory of the markers without gaps; where every marker has gaps (experiment 06 occludes every
marker), the mean trajectory is that of all markers with their gaps linearly interpolated (for the
mean only). The principal axes come from the eigenvectors of Y^T Y (Y the normalised data over
sqrt(n - 1)), which are the SVD's right singular vectors, with singular values sqrt(eigenvalue).

Written from the paper's description for fbm; Debian numpy only.
"""
import numpy as np


def _linear_fill(x):
    """Each column with its gaps linearly interpolated (ends held); all-NaN columns stay NaN."""
    out = x.copy()
    t = np.arange(x.shape[0])
    for c in range(x.shape[1]):
        ok = ~np.isnan(x[:, c])
        if ok.sum() >= 1 and not ok.all():
            out[~ok, c] = np.interp(t[~ok], t[ok], x[ok, c])
    return out


def _mean_distances(data, gapped_markers):
    """Mean distance over frames (at most 500, evenly spaced) from each gapped marker to every marker."""
    frames, columns = data.shape
    step = max(1, frames // 500)
    p = data[::step].reshape(-1, columns // 3, 3)
    d = np.linalg.norm(p[:, gapped_markers, None, :] - p[:, None, :, :], axis=3)
    with np.errstate(invalid="ignore"):
        return np.nanmean(d, axis=0)  # gapped x markers


def _principal_axes(y):
    """Right singular vectors and singular values of y / sqrt(n - 1), largest first."""
    n = max(y.shape[0] - 1, 1)
    w, v = np.linalg.eigh(y.T @ y / n)
    order = np.argsort(w)[::-1]
    return v[:, order], np.sqrt(np.clip(w[order], 0.0, None))


def _reconstruct(sub, gap_cols, weights, min_cum_sv):
    """Federolf's projection: the columns `gap_cols` of the rows of `sub` that miss them."""
    complete = ~np.isnan(sub).any(axis=1)
    n_complete = sub[complete]
    if n_complete.shape[0] < 2:
        return None
    m_zeros = np.where(np.isnan(sub), 0.0, sub)
    m_zeros[:, gap_cols] = 0.0
    n_zeros = n_complete.copy()
    n_zeros[:, gap_cols] = 0.0
    mean_n, mean_z = n_complete.mean(axis=0), n_zeros.mean(axis=0)
    sd = n_complete.std(axis=0)
    sd[sd == 0] = 1.0
    w = np.repeat(weights, 3)
    mz = (m_zeros - mean_z) / sd * w
    nn = (n_complete - mean_n) / sd * w
    nz = (n_zeros - mean_z) / sd * w
    v_n, s_n = _principal_axes(nn)
    v_z, s_z = _principal_axes(nz)

    def count(s):
        total = s.sum()
        return 1 if total <= 0 else int(np.searchsorted(np.cumsum(s), min_cum_sv * total) + 1)

    k = min(max(count(s_n), count(s_z)), v_n.shape[1])
    v_n, v_z = v_n[:, :k], v_z[:, :k]
    t = v_n.T @ v_z
    rec = mz @ v_z @ t @ v_n.T
    rec = mean_n + rec * sd / w
    return rec[:, gap_cols]


def fill_pca(data, weight_scale=200.0, mm_weight=0.02, distal_threshold=0.5, min_cum_sv=0.99):
    """data: frames x 3M (x1 y1 z1 x2 ...), mm, NaN where missing. Returns the filled copy; a
    sample the method cannot reconstruct (no complete frame to learn from) stays NaN."""
    x = np.array(data, dtype=float)
    frames, columns = x.shape
    markers = columns // 3
    missing = np.isnan(x).reshape(frames, markers, 3).any(axis=2)
    gapped = np.where(missing.any(axis=0))[0]
    if len(gapped) == 0:
        return x
    whole = ~missing.any(axis=0)
    p = x.reshape(frames, markers, 3)
    if whole.any():
        mean = p[:, whole, :].mean(axis=1)
    else:
        mean = _linear_fill(x).reshape(frames, markers, 3)
        with np.errstate(invalid="ignore"):
            mean = np.nanmean(mean, axis=1)
    centred = (p - mean[:, None, :]).reshape(frames, columns)
    out = centred.copy()
    distances = _mean_distances(x, gapped)
    for row, i in enumerate(gapped):
        d = distances[row]
        with np.errstate(invalid="ignore"):
            threshold = distal_threshold * np.nanmean(d)
        keep = np.ones(markers, dtype=bool)
        keep[(d > threshold) & missing.any(axis=0)] = False
        keep[i] = True
        gap_frames = missing[:, i]
        for j in gapped:
            if j != i and keep[j] and missing[gap_frames, j].any():
                keep[j] = False
        sub = np.where(np.repeat(keep, 3)[None, :], centred, 0.0)
        sub[:, 3 * i:3 * i + 3] = centred[:, 3 * i:3 * i + 3]
        rows_complete = np.where(~np.isnan(sub).any(axis=1))[0]
        rows_fill = np.where(gap_frames)[0]
        rows = np.concatenate([rows_complete, rows_fill])
        weights = np.exp(-np.nan_to_num(d, nan=np.inf) ** 2 / (2 * weight_scale ** 2))
        weights[i] = mm_weight
        rec = _reconstruct(sub[rows], np.arange(3 * i, 3 * i + 3), weights, min_cum_sv)
        if rec is not None:
            out[rows_fill, 3 * i:3 * i + 3] = rec[len(rows_complete):]
    return (out.reshape(frames, markers, 3) + mean[:, None, :]).reshape(frames, columns)
