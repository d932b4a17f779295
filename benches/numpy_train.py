"""Whole-process numpy ANFIS training, the comparison of `benches/train_vs_numpy.sh`:
read a CSV (inputs, then the target), build genfis1's 5-gbell grid on two inputs, run
the hybrid epochs of `numpy_epoch.epoch` and write the parameters — what
`anfis train --data D.csv --epochs N --out M.json` does, timed the same way:

    python3 benches/numpy_train.py D.csv 10 out.json
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from numpy_epoch import epoch  # noqa: E402


def main():
    path, epochs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    x, y = d[:, :2], d[:, 2]
    lo, hi = x.min(axis=0), x.max(axis=0)
    a = np.repeat(((hi - lo) / 8)[:, None], 5, axis=1)
    b = np.full((2, 5), 2.0)
    c = np.stack([np.linspace(lo[i], hi[i], 5) for i in range(2)])
    errors = []
    for _ in range(epochs):
        rmse, a, b, c = epoch(x, y, a, b, c)
        errors.append(float(rmse))
    with open(out, "w") as f:
        json.dump({"a": a.tolist(), "b": b.tolist(), "c": c.tolist(), "rmse": errors}, f)


if __name__ == "__main__":
    main()
