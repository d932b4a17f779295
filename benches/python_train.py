"""`anfis.train` (the Python package) against anfis-toolbox and against the core via the
CLI, whole calls: 20,000 rows x 2 inputs, 5 generalized-bell MFs per input (25 rules,
linear consequents), 10 epochs of Jang's hybrid rule; each timed RUNS times (default 5),
the median printed. anfis-toolbox (PyPI `anfis-toolbox`, pure numpy) runs the same
structure with its HybridTrainer (full batch), timed interleaved with `anfis.train`
(ours, theirs, three times: machine load hits both alike) and the median of the three
ratios printed.
Needs the package installed (`pip install ./python`), a release build of the CLI and
anfis-toolbox:

    python3 benches/python_train.py [path/to/anfis]
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import anfis

RUNS = int(os.environ.get("RUNS", "5"))
CLI = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(__file__), "..", "target", "release", "anfis")


def median_time(f, runs=RUNS):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    rng = np.random.default_rng(1)
    x = np.column_stack([rng.uniform(-1, 1, 20000), rng.uniform(-2, 2, 20000)])
    y = np.sin(3 * x[:, 0]) * x[:, 1] + 0.3 * x[:, 0] ** 2
    ours = lambda: anfis.train(x, y, structure="grid", mfs=5, mf_type="gbellmf", epochs=10)  # noqa: E731
    py = median_time(ours)
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "perf.csv")
        np.savetxt(data, np.column_stack([x, y]), delimiter=",", header="x1,x2,y",
                   comments="", fmt="%.17g")
        cmd = [CLI, "train", "--data", data, "--epochs", "10", "--out",
               os.path.join(d, "m.json"), "--quiet"]
        cli = median_time(lambda: subprocess.run(cmd, check=True))
    print(f"anfis.train (Python):     {py:.3f} s")
    print(f"anfis train (CLI, whole process incl. CSV): {cli:.3f} s   Python/CLI {py / cli:.2f}")
    try:
        from anfis_toolbox import ANFISRegressor as Toolbox
    except ImportError:
        print("anfis-toolbox not installed: pip install anfis-toolbox")
        return
    model = Toolbox(n_mfs=5, mf_type="bell", optimizer="hybrid", epochs=10)
    ratios = []
    for k in range(3):
        a = median_time(ours, runs=1)
        b = median_time(lambda: model.fit(x, y), runs=1)
        ratios.append(b / a)
        print(f"  run {k + 1}: anfis.train {a:.3f} s, anfis-toolbox {b:.3f} s, ratio {b / a:.0f}")
    version = getattr(sys.modules["anfis_toolbox"], "__version__", "?")
    print(f"anfis-toolbox {version}: anfis.train is {statistics.median(ratios):.0f}x faster "
          f"(median of three interleaved ratios)")


if __name__ == "__main__":
    main()
