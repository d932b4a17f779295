"""Subtractive clustering + ANFIS against linear regression on a real tabular dataset:
scikit-learn's `load_diabetes` (442 rows, 10 inputs), one held-out split
(`train_test_split(test_size=0.25, random_state=0)`), test RMSE. ANFIS runs through the
CLI (`anfis genfis --method subclust`, `anfis train --init-model`, `anfis eval`): once on
the whole training part, and once MATLAB's way with checking data (the last 25 % of the
training part held back, the best-validation epoch kept). Needs a release build and
python3 with numpy and scikit-learn:

    python3 benches/diabetes.py [path/to/anfis]
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from sklearn.datasets import load_diabetes
from sklearn.linear_model import LinearRegression
from sklearn.model_selection import train_test_split

ANFIS = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(__file__), "..", "target", "release", "anfis")
NAMES = [f"x{i}" for i in range(10)]


def save(path, x, y=None):
    cols = NAMES + (["y"] if y is not None else [])
    data = x if y is None else np.column_stack([x, y])
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.17g")


def run(*args):
    subprocess.run([ANFIS, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def anfis_rmse(d, radius, epochs, validation):
    g, m, p = (os.path.join(d, f) for f in ("g.json", "m.json", "p.csv"))
    run("genfis", "--data", os.path.join(d, "fit.csv" if validation else "train.csv"),
        "--method", "subclust", "--radii", str(radius), "--out", g)
    model = g
    if epochs:
        extra = ["--validation", os.path.join(d, "check.csv")] if validation else []
        data = "fit.csv" if validation else "train.csv"
        run("train", "--data", os.path.join(d, data), "--init-model", g, "--epochs",
            str(epochs), "--out", m, "--quiet", *extra)
        model = m
    run("eval", "--model", model, "--input", os.path.join(d, "test.csv"), "--out", p)
    return np.loadtxt(p, skiprows=1), rules(g)


def rules(path):
    with open(path) as f:
        return len(json.load(f)["rules"])


def main():
    x, y = load_diabetes(return_X_y=True)
    xtr, xte, ytr, yte = train_test_split(x, y, test_size=0.25, random_state=0)
    cut = int(len(ytr) * 0.75)
    rmse = lambda p: float(np.sqrt(np.mean((p - yte) ** 2)))
    lin = rmse(LinearRegression().fit(xtr, ytr).predict(xte))
    print(f"rows: {len(ytr)} train, {len(yte)} test")
    print(f"linear regression                          test RMSE {lin:.2f}")
    with tempfile.TemporaryDirectory() as d:
        save(os.path.join(d, "train.csv"), xtr, ytr)
        save(os.path.join(d, "fit.csv"), xtr[:cut], ytr[:cut])
        save(os.path.join(d, "check.csv"), xtr[cut:], ytr[cut:])
        save(os.path.join(d, "test.csv"), xte)
        for radius in (0.7, 1.0):
            for epochs, validation in ((0, False), (10, False), (50, True)):
                p, n = anfis_rmse(d, radius, epochs, validation)
                how = ("genfis2 only" if not epochs else
                       f"{epochs} epochs" + (", checking data" if validation else ""))
                print(f"subclust r={radius} ({n:2} rules), {how:24} test RMSE {rmse(p):.2f}")


if __name__ == "__main__":
    main()
