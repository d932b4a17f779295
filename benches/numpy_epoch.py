"""Vectorized numpy implementation of one hybrid ANFIS epoch (the same algorithm as
`anfis train`: gbell MFs, product AND, normalized strengths, ridge least squares with
lambda = 1e-6 via the normal equations, gradient of the squared error w.r.t. the premise
parameters, normalized step). Used only to measure the README's speed comparison:

    python3 benches/numpy_epoch.py 10000 100000
"""
import sys
import time

import numpy as np


def epoch(x, y, a, b, c, ss=0.01, lam=1e-6):
    n_rows, n_in = x.shape
    m = a.shape[1]
    # Memberships, shape (rows, inputs, mfs).
    t = (x[:, :, None] - c[None]) / a[None]
    t2 = t * t
    tb = t2 ** b[None]
    mu = 1.0 / (1.0 + tb)
    # Rule strengths for the grid (last input fastest), 2 inputs.
    w = (mu[:, 0, :, None] * mu[:, 1, None, :]).reshape(n_rows, m * m)
    s = w.sum(axis=1, keepdims=True)
    wn = w / s
    xe = np.hstack([x, np.ones((n_rows, 1))])
    A = (wn[:, :, None] * xe[:, None, :]).reshape(n_rows, -1)
    G = A.T @ A + lam * np.eye(A.shape[1])
    theta = np.linalg.solve(G, A.T @ y)
    f = xe @ theta.reshape(m * m, n_in + 1).T
    yhat = (wn * f).sum(axis=1)
    e = y - yhat
    rmse = np.sqrt(np.mean(e * e))
    g = (-2.0 * e)[:, None] * (f - yhat[:, None]) / s
    g = g.reshape(n_rows, m, m)
    de_dmu0 = (g * mu[:, 1, None, :]).sum(axis=2)
    de_dmu1 = (g * mu[:, 0, :, None]).sum(axis=1)
    de_dmu = np.stack([de_dmu0, de_dmu1], axis=1)
    dy_dtb = -mu * mu
    with np.errstate(divide="ignore", invalid="ignore"):
        da = dy_dtb * (-2.0 * b[None] * tb / a[None])
        db = dy_dtb * (tb * np.log(np.where(t2 > 0, t2, 1.0)))
        dc = dy_dtb * (-2.0 * b[None] * tb / (x[:, :, None] - c[None]))
    da, db, dc = (np.nan_to_num(v) for v in (da, db, dc))
    ga = (de_dmu * da).sum(axis=0)
    gb = (de_dmu * db).sum(axis=0)
    gc = (de_dmu * dc).sum(axis=0)
    length = np.sqrt((ga ** 2).sum() + (gb ** 2).sum() + (gc ** 2).sum())
    return rmse, a - ss * ga / length, b - ss * gb / length, c - ss * gc / length


def main():
    rng = np.random.default_rng(1)
    for rows in [int(v) for v in sys.argv[1:]] or [10000, 100000]:
        x = np.column_stack([rng.uniform(-1, 1, rows), rng.uniform(-2, 2, rows)])
        y = np.sin(3 * x[:, 0]) * x[:, 1] + 0.3 * x[:, 0] ** 2
        lo, hi = x.min(axis=0), x.max(axis=0)
        a = np.repeat(((hi - lo) / 8)[:, None], 5, axis=1)
        b = np.full((2, 5), 2.0)
        c = np.stack([np.linspace(lo[i], hi[i], 5) for i in range(2)])
        epoch(x, y, a, b, c)
        reps = 20 if rows <= 20000 else 5
        t0 = time.perf_counter()
        for _ in range(reps):
            epoch(x, y, a, b, c)
        dt = (time.perf_counter() - t0) / reps
        print(f"numpy hybrid epoch, 2x5 gbell, {rows} rows: {dt * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
