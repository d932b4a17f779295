"""structure="auto": many features train, the default matches linear regression where a
line is what the data hold, the warning when a model loses to a line, and parity with
the CLI's choice."""

import subprocess
import warnings

import numpy as np
import pytest

import anfis


def test_diabetes_default_is_within_5_percent_of_linear_regression():
    sklearn = pytest.importorskip("sklearn")  # noqa: F841
    from sklearn.datasets import load_diabetes
    from sklearn.linear_model import LinearRegression
    from sklearn.model_selection import train_test_split

    X, y = load_diabetes(return_X_y=True)
    # Splits of this test's own (the figures came from others).
    for seed in (11, 23, 37):
        Xt, Xs, yt, ys = train_test_split(X, y, test_size=0.3, random_state=seed)
        fis = anfis.train(Xt, yt)
        ours = np.sqrt(np.mean((fis.evalfis(Xs) - ys) ** 2))
        line = np.sqrt(np.mean((LinearRegression().fit(Xt, yt).predict(Xs) - ys) ** 2))
        assert ours <= 1.05 * line, (seed, ours, line, fis.training["structure"]["chosen"])
        s = fis.training["structure"]
        assert s["requested"] == "auto" and s["held_out"] == "cross_validation"
        assert s["chosen"]["unknowns"] <= s["unknown_bound"]


def test_a_model_worse_than_a_line_raises_a_user_warning():
    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (60, 2))
    Xv = rng.uniform(-1.5, 1.5, (300, 2))
    line = lambda x: 2 * x[:, 0] - x[:, 1] + 0.5  # noqa: E731
    with pytest.warns(UserWarning, match="linear fit"):
        fis = anfis.train(X, line(X), structure="grid", mfs=6, validation=(Xv, line(Xv)))
    lin = fis.training["linear"]
    assert lin["on"] == "validation" and lin["rmse"] > lin["linear_rmse"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fis = anfis.train(X, line(X), validation=(Xv, line(Xv)))
    assert fis.training["linear"]["rmse"] <= fis.training["linear"]["linear_rmse"] * (1 + 1e-6)


def test_auto_chooses_as_the_cli_does(cli, tmp_path):
    rng = np.random.default_rng(9)
    X = rng.uniform(-1, 1, (400, 3))
    y = np.sin(2 * X[:, 0]) * X[:, 1] + X[:, 2]
    data = tmp_path / "d.csv"
    np.savetxt(data, np.column_stack([X, y]), delimiter=",", header="input1,input2,input3,output",
               comments="", fmt="%.17g")
    out = tmp_path / "m.json"
    subprocess.run([cli, "train", "--data", str(data), "--out", str(out), "--quiet"], check=True)
    theirs = anfis.read(out)
    ours = anfis.train(np.loadtxt(data, delimiter=",", skiprows=1)[:, :3],
                       np.loadtxt(data, delimiter=",", skiprows=1)[:, 3])
    assert ours.training["structure"] == theirs.training["structure"]
    assert np.array_equal(ours.evalfis(X), theirs.evalfis(X))


def test_structure_errors_name_the_keyword():
    X = np.random.default_rng(1).uniform(-1, 1, (50, 2))
    y = X[:, 0]
    with pytest.raises(ValueError, match="clusters"):
        anfis.train(X, y, structure="fcm")
    with pytest.raises(ValueError, match="radius"):
        anfis.train(X, y, structure="subclust", radius=1.5)
    with pytest.raises(ValueError, match="structure"):
        anfis.train(X, y, structure="tree")
