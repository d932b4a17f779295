"""The package and the CLI are one core: the same data give the same model bit for bit,
the same `evalfis` numbers, the same generated files and codegen summary; and MATLAB's
published results hold."""

import json
import subprocess

import numpy as np
import pytest

import anfis


def run(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def write_csv(path, header, rows):
    # repr() of a float is its shortest round-trip form: the CLI reads the same doubles.
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def params(fis):
    ins = [m["params"] for i in fis.inputs for m in i["mfs"]]
    outs = [m["params"] for o in fis.outputs for m in o["mfs"]]
    return ins, outs


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"mfs": [3, 4], "mf_type": "gaussmf", "epochs": 7, "step_size": 0.05},
        {"mfs": 2, "order": "constant", "ridge": 0.0, "method": "backprop", "epochs": 4},
    ],
)
def test_training_equals_the_cli_bit_for_bit(cli, tmp_path, sinc, options):
    x, y = sinc
    data = tmp_path / "d.csv"
    write_csv(data, ["e", "de", "u"], np.column_stack([x, y]))
    flags = {
        "mfs": lambda v: ",".join(map(str, v)) if isinstance(v, list) else v,
        "mf_type": str, "epochs": str, "step_size": str, "order": str, "ridge": str,
        "method": str,
    }
    args = []
    for k, v in options.items():
        args += ["--" + k.replace("_", "-"), flags[k](v)]
    out = run(cli, "train", "--data", data, "--out", tmp_path / "m.json", "--json", "--quiet", *args)
    summary = json.loads(out)
    cli_fis = anfis.read(tmp_path / "m.json")
    py_fis = anfis.train(x, y, **options)
    assert params(py_fis) == params(cli_fis)
    assert py_fis.training["train_rmse"] == [e["train_rmse"] for e in summary["epochs"]]
    assert py_fis.training["step_size"] == [e["step_size"] for e in summary["epochs"]]
    assert py_fis.training["best_epoch"] == summary["best_epoch"]


def test_validation_training_equals_the_cli(cli, tmp_path, sinc):
    x, y = sinc
    write_csv(tmp_path / "t.csv", ["e", "de", "u"], np.column_stack([x[:450], y[:450]]))
    write_csv(tmp_path / "v.csv", ["e", "de", "u"], np.column_stack([x[450:], y[450:]]))
    run(cli, "train", "--data", tmp_path / "t.csv", "--validation", tmp_path / "v.csv",
        "--mfs", 3, "--epochs", 12, "--out", tmp_path / "m.json", "--quiet")
    py_fis = anfis.train(x[:450], y[:450], mfs=3, epochs=12, validation=(x[450:], y[450:]))
    assert params(py_fis) == params(anfis.read(tmp_path / "m.json"))


def golden_systems(repo):
    models = sorted((repo / "datasets/models").glob("*imitation.json"))
    models += [repo / "datasets/models/altitude.json"]
    return models + sorted((repo / "tests/data").glob("*.fis")) + [repo / "tests/data/tipper.fcl"]


def test_evalfis_equals_cli_eval_on_committed_and_golden_systems(cli, repo, tmp_path):
    rng = np.random.default_rng(3)
    checked = 0
    for path in golden_systems(repo):
        fis = anfis.read(path)
        lo = np.array([i["range"][0] for i in fis.inputs])
        hi = np.array([i["range"][1] for i in fis.inputs])
        span = hi - lo
        x = rng.uniform(lo - 0.2 * span, hi + 0.2 * span, (300, len(lo)))
        names = [i["name"] for i in fis.inputs]
        write_csv(tmp_path / "x.csv", names, x)
        out = run(cli, "eval", "--model", path, "--input", tmp_path / "x.csv").splitlines()
        want = np.array([[float(v) for v in line.split(",")] for line in out[1:]])
        got = fis.evalfis(x).reshape(len(x), -1)
        assert np.array_equal(got, want), path.name
        checked += 1
    assert checked >= 8


@pytest.mark.parametrize(
    "kwargs,flags",
    [
        ({}, ["--lang", "c", "--variant", "eval"]),
        ({"lang": "rust", "variant": "lut", "lut_size": [9, 7]}, ["--lang", "rust", "--variant", "lut", "--lut-size", "9x7"]),
        ({"variant": "lut", "precision": "q15"}, ["--lang", "c", "--variant", "lut", "--precision", "q15"]),
    ],
)
def test_codegen_equals_the_cli(cli, repo, tmp_path, kwargs, flags):
    model = repo / "datasets/models/altitude-imitation.json"
    summary = json.loads(run(cli, "codegen", "--model", model, "--out-dir", tmp_path / "cli", "--json", *flags))
    fis = anfis.read(model)
    got = fis.codegen(tmp_path / "py", **kwargs)
    for a, b in zip(summary["files"], got["files"]):
        assert open(a, "rb").read() == open(b, "rb").read(), b
    for key in ("files", "cortex_m4f"):
        summary.pop(key), got.pop(key)
    assert got == summary


def test_codegen_of_a_system_in_memory_names_its_json(tmp_path, sinc):
    x, y = sinc
    fis = anfis.train(x, y, mfs=2, epochs=1, name="sinc")
    files = fis.codegen(tmp_path / "a")["files"]
    header = open([f for f in files if f.endswith(".h")][0]).read()
    assert "sinc.json" in header
    fis.write(tmp_path / "written.json")
    files = fis.codegen(tmp_path / "b")["files"]
    assert "written.json" in open([f for f in files if f.endswith(".h")][0]).read()


def test_matlab_published_results(repo):
    # MATLAB's documentation: evalfis(readfis('tipper'), [1 2]) = 5.5586.
    tipper = anfis.read(repo / "tests/data/tipper.fis")
    assert round(float(tipper.evalfis([1, 2])[0]), 4) == 5.5586
    # genfis1's initial gbellmf grid (MATLAB's genparam): a = span/(2(m−1)), b = 2,
    # centres evenly spaced over the data's range. After one epoch the saved system is
    # that epoch's, whose premises are still the initial ones.
    x = np.column_stack([np.linspace(0, 4, 50), np.linspace(-1, 1, 50) ** 3])
    fis = anfis.train(x, x[:, 0], mfs=3, epochs=1)
    got = [p for m in fis.inputs[0]["mfs"] for p in m["params"]]
    assert got == pytest.approx([1.0, 2.0, 0.0, 1.0, 2.0, 2.0, 1.0, 2.0, 4.0], abs=1e-12)
