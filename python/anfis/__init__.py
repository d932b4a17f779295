"""MATLAB-compatible ANFIS in Python, on a Rust core.

Train a Sugeno system with Jang's hybrid rule exactly as MATLAB's ``anfis`` (and the
``anfis train`` command) does, evaluate any fuzzy system with MATLAB ``evalfis``
semantics, read and write MATLAB ``.fis``, anfis model JSON and fuzzylite FLL (and read
IEC 61131-7 FCL), and generate C99 or ``no_std`` Rust firmware sources.

>>> import numpy as np, anfis
>>> rng = np.random.default_rng(0)
>>> X = rng.uniform(-1, 1, (500, 2))
>>> y = np.sin(3 * X[:, 0]) * X[:, 1]
>>> fis = anfis.train(X, y, mfs=3, epochs=5)
>>> fis.type, len(fis.rules), fis.training["best_epoch"] <= 5
('sugeno', 9, True)
>>> bool(np.sqrt(np.mean((fis.evalfis(X) - y) ** 2)) < 0.1)
True

``anfis.ANFISRegressor`` is the scikit-learn estimator (needs scikit-learn);
``anfis.tune`` is ``anfis tune``'s closed-loop tuning, its flights flown here or by any
executor (``anfis.ray_executor()`` for a Ray cluster).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _anfis
from ._anfis import DEFAULTS, Fis, __version__, read
from ._tune import ray_executor, tune

__all__ = [
    "ANFISRegressor",
    "DEFAULTS",
    "Fis",
    "ray_executor",
    "read",
    "train",
    "tune",
    "__version__",
]

_D = DEFAULTS


def _names(X: Any, d: int) -> list:
    """Input names: a DataFrame's columns when they are strings, else MATLAB's
    ``input1`` … ``inputd``."""
    cols = getattr(X, "columns", None)
    if cols is not None and len(cols) == d and all(isinstance(c, str) for c in cols):
        return list(cols)
    return [f"input{i + 1}" for i in range(d)]


def _per_input(value: Any) -> list:
    if isinstance(value, str):
        return [value]
    try:
        return list(value)
    except TypeError:
        return [value]


def train(
    X: Any,
    y: Any,
    *,
    structure: str = _D["structure"],
    mfs: Optional[Union[int, Sequence[int]]] = _D["mfs"],
    mf_type: Union[str, Sequence[str]] = _D["mf_type"],
    radius: Optional[float] = _D["radius"],
    clusters: Optional[int] = _D["clusters"],
    epochs: int = _D["epochs"],
    validation: Optional[Tuple[Any, Any]] = None,
    step_size: float = _D["step_size"],
    step_decrease: float = _D["step_decrease"],
    step_increase: float = _D["step_increase"],
    ridge: float = _D["ridge"],
    init: Optional[Fis] = None,
    order: str = _D["order"],
    error_goal: float = _D["error_goal"],
    method: str = _D["method"],
    name: str = "anfis",
) -> Fis:
    """Trains a Sugeno ANFIS on ``X`` (n, d) and ``y`` (n,), as ``anfis train`` does.

    The initial structure is ``structure``'s: ``"auto"`` (the default) keeps MATLAB's
    ``genfis1`` grid of 5 MFs per input for at most two inputs with ten rows per
    consequent unknown, and otherwise picks one rule (linear regression), a grid of 2–5
    MFs or a subtractive clustering, then the ridge, by held-out error (``validation``
    when given, else 5-fold contiguous cross-validation, whose best epoch count is kept);
    ``"grid"`` is ``genfis1`` with ``mfs`` MFs of family ``mf_type`` per input (one value
    for all inputs or one per input; ``mfs`` given alone means a grid), ``"subclust"``
    ``genfis2`` with ``radius`` (0.5), ``"fcm"`` ``genfis3`` with ``clusters``; ``order``
    ``"linear"`` or ``"constant"`` consequents. Or training starts from ``init``. Each epoch solves the consequents by least squares
    (``ridge`` 1e-6 is MATLAB's RLS) and steps the premise parameters by gradient descent
    with MATLAB's step-size rule (``step_size``, ``step_decrease``, ``step_increase``).
    With ``validation=(Xv, yv)`` the epoch of least validation error is returned, as
    MATLAB does with checking data; else the epoch of least training error. Every
    default is ``anfis train``'s (``anfis.DEFAULTS``). The result's ``training`` holds
    the errors per epoch, the best epoch and the step sizes, ``structure`` (what was
    trained and why) and ``linear`` (its RMSE beside a linear fit's on the same held-out
    rows). A ``UserWarning`` says when the model does worse than that line.

    Raises ``ValueError`` for bad shapes, dtypes, non-finite values or options.
    """
    try:
        shape = np.shape(X)
    except ValueError:  # ragged: the core's reader says what is wrong
        shape = ()
    d = shape[1] if len(shape) == 2 else 0
    target = getattr(y, "name", None)
    return _anfis._train(
        X,
        y,
        names=_names(X, d),
        target=target if isinstance(target, str) and target else "output",
        name=name,
        structure=structure,
        mfs=mfs,
        mf_type=_per_input(mf_type),
        order=order,
        radius=radius,
        clusters=clusters,
        epochs=epochs,
        error_goal=error_goal,
        step_size=step_size,
        step_decrease=step_decrease,
        step_increase=step_increase,
        method=method,
        ridge=ridge,
        validation=validation,
        init=init,
    )


def __getattr__(name: str) -> Any:
    # The estimator imports scikit-learn, which `import anfis` must not need.
    if name == "ANFISRegressor":
        from ._sklearn import ANFISRegressor

        return ANFISRegressor
    raise AttributeError(f"module 'anfis' has no attribute {name!r}")
