"""The package's API: names, shapes, defaults, round trips, pickling, doctests."""

import doctest
import inspect
import os
import pickle

import numpy as np
import pytest

import anfis


def test_train_defaults_are_the_cores(cli):
    import subprocess

    sig = inspect.signature(anfis.train)
    for key, value in anfis.DEFAULTS.items():
        assert sig.parameters[key].default == value, key
    # The CLI prints the same defaults in its help (one owner: the core).
    help_text = subprocess.run([cli, "train", "--help"], capture_output=True, text=True).stdout
    assert "[default: 10]" in help_text and anfis.DEFAULTS["epochs"] == 10
    assert anfis.DEFAULTS["structure"] == "auto" and "[default: auto]" in help_text
    assert anfis.DEFAULTS["mfs"] is None and anfis.DEFAULTS["mf_type"] == "gbellmf"
    assert anfis.DEFAULTS["step_decrease"] == 0.9 and anfis.DEFAULTS["step_increase"] == 1.1


def test_train_evaluates_and_records_training(sinc):
    x, y = sinc
    fis = anfis.train(x, y, mfs=[3, 4], epochs=6)
    assert fis.type == "sugeno"
    assert [len(i["mfs"]) for i in fis.inputs] == [3, 4]
    assert len(fis.rules) == 12 and len(fis.outputs[0]["mfs"]) == 12
    assert fis.outputs[0]["mfs"][0]["type"] == "linear"
    assert len(fis.outputs[0]["mfs"][0]["params"]) == 3
    t = fis.training
    assert t["epochs"] == 6 and len(t["train_rmse"]) == 6 and len(t["step_size"]) == 6
    assert t["validation_rmse"] is None
    assert t["best_train_rmse"] == min(t["train_rmse"])
    assert t["train_rmse"][t["best_epoch"] - 1] == t["best_train_rmse"]
    y_hat = fis.evalfis(x)
    assert y_hat.shape == (len(y),) and y_hat.dtype == np.float64
    # The saved system is the best epoch's: its RMSE on the data is the recorded one.
    rmse = float(np.sqrt(np.mean((y_hat - y) ** 2)))
    assert abs(rmse - t["best_train_rmse"]) < 1e-12


def test_validation_selects_the_best_validation_epoch(sinc):
    x, y = sinc
    fis = anfis.train(x[:400], y[:400], mfs=3, epochs=8, validation=(x[400:], y[400:]))
    t = fis.training
    assert t["selected_by"] == "validation"
    assert t["best_validation_rmse"] == min(t["validation_rmse"])
    rmse = float(np.sqrt(np.mean((fis.evalfis(x[400:]) - y[400:]) ** 2)))
    assert abs(rmse - t["best_validation_rmse"]) < 1e-12


def test_init_continues_training(sinc):
    x, y = sinc
    a = anfis.train(x, y, mfs=3, epochs=2)
    b = anfis.train(x, y, init=a, epochs=2)
    assert b.training["best_train_rmse"] <= a.training["best_train_rmse"]
    assert len(b.rules) == len(a.rules)


def test_evalfis_shapes_for_one_and_many_outputs(repo):
    tipper = anfis.read(repo / "tests/data/tipper.fis")
    assert tipper.evalfis([1.0, 2.0]).shape == (1,)
    assert tipper.evalfis(np.zeros((5, 2), dtype=np.int32)).shape == (5,)
    three = anfis.read(repo / "tests/data/mamdani_3out.fis")
    assert len(three.outputs) == 3
    out = three.evalfis(np.full((4, len(three.inputs)), 0.5))
    assert out.shape == (4, 3)


def test_gensurf_is_matlabs_grid(repo, sinc):
    tipper = anfis.read(repo / "tests/data/tipper.fis")
    X, Y, Z = tipper.gensurf()
    assert X.shape == Y.shape == Z.shape == (15, 15)
    # meshgrid's layout: X varies along a row, Y down a column, over the inputs' ranges.
    assert np.allclose(X[3], np.linspace(0, 10, 15), rtol=0, atol=1e-12)
    assert np.allclose(Y[:, 4], np.linspace(0, 10, 15), rtol=0, atol=1e-12)
    mesh = np.column_stack([X.ravel(), Y.ravel()])
    assert np.array_equal(Z.ravel(), tipper.evalfis(mesh))
    # A third input is held at the midpoint of its range.
    mixed = anfis.read(repo / "tests/data/mixed.fis")
    X, Y, Z = mixed.gensurf(n=6)
    third = mixed.inputs[2]["range"]
    rows = np.column_stack([X.ravel(), Y.ravel(), np.full(36, (third[0] + third[1]) / 2)])
    assert np.array_equal(Z.ravel(), mixed.evalfis(rows))
    with pytest.raises(ValueError, match="n: 1 grid points"):
        tipper.gensurf(n=1)
    x, y = sinc
    one = anfis.train(x[:, :1], y, epochs=1)
    with pytest.raises(ValueError, match="two inputs or more"):
        one.gensurf()


def test_read_write_round_trip_every_format(repo, tmp_path):
    for src in ["tipper.fis", "mamdani_3out.fis", "sugeno_2out.fis", "mixed.fis", "tipper.fcl"]:
        fis = anfis.read(repo / "tests/data" / src)
        probe = np.array(
            [[(i["range"][0] + i["range"][1]) / 2 + k * 0.1 for i in fis.inputs] for k in range(5)]
        )
        for ext in ["fis", "json", "fll"]:
            path = tmp_path / f"{os.path.splitext(src)[0]}.{ext}"
            fis.write(path)
            again = anfis.read(path)
            assert np.array_equal(again.evalfis(probe), fis.evalfis(probe)), (src, ext)
    with pytest.raises(ValueError, match="FCL is read"):
        fis.write(tmp_path / "x.fcl")
    with pytest.raises(ValueError, match="unknown extension"):
        fis.write(tmp_path / "x.txt")


def test_repr_and_structure_are_readable(repo):
    fis = anfis.read(repo / "tests/data/tipper.fis")
    text = repr(fis)
    assert "tipper" in text and "mamdani" in text and "3 rules" in text
    assert fis.name == "tipper"
    assert fis.inputs[0]["name"] == "service" and fis.inputs[0]["range"] == (0.0, 10.0)
    assert fis.inputs[0]["mfs"][0] == {"name": "poor", "type": "gaussmf", "params": [1.5, 0.0]}
    assert fis.rules[0]["connective"] in ("and", "or")


def test_pickle_round_trip(sinc):
    x, y = sinc
    fis = anfis.train(x, y, mfs=2, epochs=2)
    again = pickle.loads(pickle.dumps(fis))
    assert again == fis
    assert np.array_equal(again.evalfis(x), fis.evalfis(x))
    assert again.training == fis.training


def test_models_read_with_their_provenance(repo):
    fis = anfis.read(repo / "datasets/models/altitude-imitation.json")
    t = fis.training
    assert t is not None and t["epochs"] == len(t["train_rmse"]) >= 1


def test_per_axis_models_need_an_axis(repo):
    path = repo / "datasets/models/attitude.json"
    with pytest.raises(ValueError, match="axis"):
        anfis.read(path)
    phi = anfis.read(path, axis="phi")
    assert phi.name.endswith("_phi")
    with pytest.raises(ValueError, match="axis"):
        anfis.read(path, axis="z")


def test_doctests(repo, monkeypatch):
    monkeypatch.chdir(repo)
    import anfis._sklearn

    for obj in [anfis, anfis.Fis, anfis.Fis.evalfis, anfis.Fis.gensurf, anfis._sklearn.ANFISRegressor]:
        finder = doctest.DocTestFinder(recurse=False)
        runner = doctest.DocTestRunner()
        tests = finder.find(obj, getattr(obj, "__name__", "anfis"), globs={})
        assert tests and any(t.examples for t in tests), obj
        for t in tests:
            runner.run(t)
        assert runner.failures == 0, obj


def test_stub_defaults_are_the_cores():
    # The stubs spell the defaults out for type checkers: they must stay the core's.
    import ast
    import pathlib

    stub = pathlib.Path(anfis.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text())
    seen = 0
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name in ("train", "__init__"):
            args = node.args.args[len(node.args.args) - len(node.args.defaults):] + node.args.kwonlyargs
            defaults = list(node.args.defaults) + list(node.args.kw_defaults)
            for a, d in zip(args, defaults):
                if a.arg in anfis.DEFAULTS:
                    assert ast.literal_eval(d) == anfis.DEFAULTS[a.arg], (node.name, a.arg)
                    seen += 1
    assert seen == 2 * len(anfis.DEFAULTS)
