"""Bad input raises ValueError (OSError for files) with the core's message; nothing
crashes the interpreter; a panic would be a RuntimeError."""

import numpy as np
import pytest

import anfis
from anfis import _anfis


@pytest.mark.parametrize(
    "change,match",
    [
        (dict(mfs=0), "mfs: 0: each count must be between 2 and 64"),
        (dict(mfs=-2), "mfs: -2 is negative"),
        (dict(mfs=[3, 3, 3]), "mfs: gives 3 values for 2 inputs"),
        (dict(mfs="five"), "mfs: expected an int"),
        (dict(epochs=-1), "epochs: must be between 1"),
        (dict(epochs=0), "epochs: must be between 1"),
        (dict(mf_type="cosmf"), "mf_type: unknown membership function type `cosmf`"),
        (dict(step_size=float("nan")), "step_size: must be a finite number"),
        (dict(step_decrease=0), "step_decrease: must be a finite number > 0"),
        (dict(step_increase=-1.0), "step_increase: must be a finite number > 0"),
        (dict(ridge=-1e-3), "ridge: must be a finite number >= 0"),
        (dict(order="quadratic"), "order: `quadratic`: expected linear or constant"),
        (dict(method="newton"), "method: `newton`: expected hybrid or backprop"),
    ],
)
def test_bad_options(sinc, change, match):
    x, y = sinc
    with pytest.raises(ValueError, match=match.replace("(", r"\(")):
        anfis.train(x, y, **change)


def test_bad_data(sinc):
    x, y = sinc
    with pytest.raises(ValueError, match="X: expected a 2-D array"):
        anfis.train(x[:, 0], y)
    with pytest.raises(ValueError, match="X has 600 rows, y has 599"):
        anfis.train(x, y[:-1])
    with pytest.raises(ValueError, match="y: expected shape"):
        anfis.train(x, np.zeros((600, 2)))
    with pytest.raises(ValueError, match="X: dtype"):
        anfis.train(x.astype(complex), y)
    with pytest.raises(ValueError, match="X: dtype"):
        anfis.train(np.array([["a", "b"]] * 3), [1, 2, 3])
    with pytest.raises(ValueError, match="X: not an array of numbers"):
        anfis.train([[1.0, 2.0], [3.0]], [1, 2])
    for bad in (np.nan, np.inf, -np.inf):
        xb = x.copy()
        xb[5, 1] = bad
        with pytest.raises(ValueError, match="row 5, column 1 is"):
            anfis.train(xb, y)
        yb = y.copy()
        yb[9] = bad
        with pytest.raises(ValueError, match="y: row 9 is"):
            anfis.train(x, yb)
    with pytest.raises(ValueError, match="validation: has 3 columns"):
        anfis.train(x, y, validation=(np.zeros((5, 3)), np.zeros(5)))
    with pytest.raises(ValueError, match="has no rows"):
        anfis.train(np.zeros((0, 2)), np.zeros(0))
    # A constant column: genfis1 cannot grid it (the message names the column); auto
    # leaves the grid for a structure that can.
    const = np.column_stack([x[:, 0], np.ones(600)])
    with pytest.raises(ValueError, match="input2"):
        anfis.train(const, y, structure="grid")
    assert anfis.train(const, y).training["structure"]["chosen"]["structure"] != "grid"


def test_bad_evaluation_and_codegen(repo, tmp_path):
    fis = anfis.read(repo / "tests/data/tipper.fis")
    with pytest.raises(ValueError, match="X: has 3 columns, the system has 2 inputs"):
        fis.evalfis(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="X: expected a 2-D array"):
        fis.evalfis(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="X: dtype"):
        fis.evalfis(np.array([["1", "2"]]))
    with pytest.raises(ValueError, match="lang: `go`"):
        fis.codegen(tmp_path / "g", lang="go")
    with pytest.raises(ValueError, match="lut_size: only applies when `variant` is lut"):
        fis.codegen(tmp_path / "g", lut_size=9)
    with pytest.raises(ValueError, match="precision"):
        fis.codegen(tmp_path / "g", precision="q15")
    with pytest.raises(ValueError, match="variant"):
        fis.codegen(tmp_path / "g", variant="table")
    with pytest.raises(ValueError):
        fis.codegen(tmp_path / "g", name="not an identifier")
    assert not (tmp_path / "g").exists()


def test_files(tmp_path, repo):
    with pytest.raises(FileNotFoundError):
        anfis.read(tmp_path / "missing.fis")
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\nType='sugeno'\nNumInputs=banana\n")
    with pytest.raises(ValueError, match="bad.fis:4"):
        anfis.read(bad)
    (tmp_path / "empty.json").write_text("")
    with pytest.raises(ValueError, match="empty.json"):
        anfis.read(tmp_path / "empty.json")
    fis = anfis.read(repo / "tests/data/tipper.fis")
    with pytest.raises(OSError):
        fis.write(tmp_path / "no" / "such" / "dir" / "x.fis")
    (tmp_path / "d.fis").mkdir()
    with pytest.raises((OSError, ValueError), match="d.fis"):
        fis.write(tmp_path / "d.fis")


def test_a_panic_is_a_runtime_error():
    with pytest.raises(RuntimeError, match="internal error in anfis"):
        _anfis._panic("on purpose")


def test_fuzzed_inputs_never_crash(repo):
    # Arbitrary arrays and option values: every outcome is a result or a ValueError.
    rng = np.random.default_rng(5)
    fis = anfis.read(repo / "tests/data/mixed.fis")
    d = len(fis.inputs)
    for _ in range(200):
        shape = tuple(int(s) for s in rng.integers(0, 4, size=rng.integers(1, 3)))
        x = rng.normal(0, 1e3, shape) * rng.choice([1, np.nan, np.inf], size=shape)
        try:
            out = fis.evalfis(x)
            assert out.shape[0] == (x.reshape(-1, d).shape[0] if x.ndim > 1 else 1)
        except ValueError:
            pass
    for _ in range(60):
        n = int(rng.integers(0, 30))
        x = rng.normal(0, 10, (n, 2))
        y = rng.normal(0, 10, n)
        try:
            anfis.train(x, y, mfs=int(rng.integers(-1, 5)), epochs=int(rng.integers(-1, 4)),
                        step_size=float(rng.choice([0.01, -1, np.nan])))
        except ValueError:
            pass
