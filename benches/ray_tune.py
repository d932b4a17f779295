"""``anfis.tune`` on a local Ray cluster of 1 and 2 workers against the CLI: wall time,
speedup, and the files compared byte for byte with ``anfis tune``'s.

The config is ``datasets/tune.json`` cut to 20 PID generations on its 40 tuning
flights (24 drawn, 16 on the envelope's vertices) of 10 s, and validation draws of 32:
each generation is ≈ 500 flights, a few hundred milliseconds of work per Ray task, far
above Ray's per-task overhead. Needs a release build of the CLI, the package installed
with Ray (``pip install ./python[ray]``):

    python3 benches/ray_tune.py [path/to/anfis] [--controller pd|anfis] [--repeats 3]

Runs of 1 and 2 workers alternate, so load on the machine hits both alike; the median
ratio is printed, beside the CLI's own one-core/two-core ratio (the machine's ceiling).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import anfis

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def same(a, b):
    fa, fb = sorted(os.listdir(a)), sorted(os.listdir(b))
    if fa != fb:
        return False
    return all(open(os.path.join(a, f), "rb").read() == open(os.path.join(b, f), "rb").read()
               for f in fa)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cli", nargs="?", default=os.path.join(ROOT, "target", "release", "anfis"))
    ap.add_argument("--controller", default="pd", choices=["pd", "anfis"])
    ap.add_argument("--generations", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    import ray

    with open(os.path.join(ROOT, "datasets", "tune.json")) as f:
        cfg = json.load(f)
    cfg["duration"] = 10.0
    cfg["rounds"] = {"validation_flights": 32, "add_worst": 4, "extra": 0}
    cfg["pd_search"]["generations"] = args.generations // 2
    cfg["anfis_scale_search"]["generations"] = args.generations // 2
    cfg["anfis_search"]["generations"] = args.generations // 2
    models = os.path.join(ROOT, "datasets", "models")
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "tune.json")
        with open(path, "w") as f:
            json.dump(cfg, f)
        cli_out = os.path.join(d, "cli")
        cmd = [args.cli, "tune", "--controller", args.controller, "--models", models,
               "--config", path, "--out-dir", cli_out, "--quiet"]
        # The machine's own ceiling: the CLI pinned to one core, then on both.
        native = {}
        for cores, prefix in ((1, ["taskset", "-c", "0"]), (2, [])):
            t0 = time.perf_counter()
            subprocess.run(prefix + cmd, check=True)
            native[cores] = time.perf_counter() - t0
        print(f"anfis tune (CLI): one core {native[1]:.2f} s, two {native[2]:.2f} s, "
              f"ratio {native[1] / native[2]:.2f}x")
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        print(f"Ray {ray.__version__}, {ray.cluster_resources().get('CPU')} CPUs")
        # Warm-up, untimed: Ray starts its worker processes (each imports anfis) on first
        # use; that start-up is paid once per cluster, not per tuning run.
        warm = dict(cfg, flights=2, vertex_flights=0, duration=1.0,
                    rounds={"validation_flights": 1, "add_worst": 0, "extra": 0})
        for s in ("pd_search", "anfis_scale_search", "anfis_search"):
            warm[s] = dict(cfg[s], generations=1)
        warm_path = os.path.join(d, "warm.json")
        with open(warm_path, "w") as f:
            json.dump(warm, f)
        anfis.tune(warm_path, controller=args.controller, models=models,
                   out_dir=os.path.join(d, "warm"), executor=anfis.ray_executor(workers=2),
                   quiet=True)
        ratios = []
        for rep in range(args.repeats):
            times = {}
            for w in (1, 2):
                out = os.path.join(d, f"ray{w}")
                t0 = time.perf_counter()
                anfis.tune(path, controller=args.controller, models=models, out_dir=out,
                           executor=anfis.ray_executor(workers=w), quiet=True)
                times[w] = time.perf_counter() - t0
                if not same(cli_out, out):
                    raise SystemExit(f"workers={w}: files differ from the CLI's")
            ratios.append(times[1] / times[2])
            print(f"run {rep + 1}: 1 worker {times[1]:.2f} s, 2 workers {times[2]:.2f} s, "
                  f"speedup {ratios[-1]:.2f}x (files equal to the CLI's)")
        ratios.sort()
        print(f"median speedup 2 workers / 1: {ratios[len(ratios) // 2]:.2f}x")
        ray.shutdown()


if __name__ == "__main__":
    sys.exit(main())
